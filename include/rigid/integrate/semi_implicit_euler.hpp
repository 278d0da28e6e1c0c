#pragma once
// Semi-implicit (symplectic) Euler: momenta first from the loads at the old state, then
// positions from the new momenta,
//   p1 = p0 + h f(s0),  L1 = L0 + h tau(s0),  x1 = x0 + h p1/m,  R1 = R0 + h [w1]x R0,
// with w1 = R0 I0^-1 R0^T L1. For translation under a position-dependent force this is the
// symplectic Euler map (Hairer, Lubich, Wanner, Geometric Numerical Integration, §VI.3),
// which keeps energy errors bounded instead of drifting.

#include "rigid/integrate/step_common.hpp"

namespace rigid {

class SemiImplicitEuler {
 public:
  static constexpr std::string_view name = "semi-implicit-euler";
  static constexpr int order = 1;

  Projection projection = Projection::after_step;

  template <OrientationRepresentation O, ForceField<O> F>
  void step(State<O>& s, const MassProperties<typename O::Scalar>& m, typename O::Scalar t,
            typename O::Scalar h, const F& forces) const {
    using T = typename O::Scalar;
    detail::check_step_input(s, t, h);
    const Wrench<T> load = forces(t, s, m);
    State<O> next = s;
    next.p_world.noalias() += h * load.force;
    next.L_world.noalias() += h * load.torque;
    next.x_world.noalias() += (h * m.inverse_mass()) * next.p_world;
    const Vec3<T> w1 = angular_velocity(m, next);  // orientation still R0
    O::add_scaled(next.orientation, O::rate(s.orientation, w1), h);
    if (projection == Projection::after_step) O::project(next.orientation);
    detail::commit(s, next, t);
  }
};

}  // namespace rigid
