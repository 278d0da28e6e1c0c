#pragma once
/// @file
/// Semi-implicit (symplectic) Euler: momenta first from the loads at the old state, then
/// positions from the new momenta,
///   p1 = p0 + h f(s0),  L1 = L0 + h tau(s0),  x1 = x0 + h p1/m,  R1 = cay(h w1) R0,
/// with w1 = R0 I0^-1 R0^T L1. For translation under a position-dependent force this is the
/// symplectic Euler map (Hairer, Lubich, Wanner, Geometric Numerical Integration, §VI.3),
/// which keeps energy errors bounded instead of drifting. The rotation moves by the Cayley map,
/// which is on SO(3) to round-off, costs no trigonometry and differs from exp(h [w1]x) only at
/// O(h^3), below the scheme's O(h^2) local error; explicit Euler is the additive R += h [w]x R.

#include "rigid/integrate/step_common.hpp"

namespace rigid {

/// Semi-implicit (symplectic) Euler: momenta first, then positions with the new velocities,
/// the rotation by the Cayley map. First order.
class SemiImplicitEuler {
 public:
  /// The name the examples accept (--integrator).
  static constexpr std::string_view name = "semi-implicit-euler";
  /// The order of accuracy (observed and checked by the tests).
  static constexpr int order = 1;

  /// Whether R (or q) is projected back onto the rotations after each step (the default).
  /// The Cayley update is on the group; projection removes only the round-off random walk.
  Projection projection = Projection::after_step;

  /// Advances s by one step of h seconds from time t (s) under the loads `forces`; on a throw
  /// (InvalidArgument for bad input, NumericalError for a non-finite result) s is unchanged.
  template <OrientationRepresentation O, ForceField<O> F>
  void step(State<O>& s, const MassProperties<typename O::Scalar>& m, typename O::Scalar t,
            typename O::Scalar h, const F& forces) const {
    using T = typename O::Scalar;
    detail::check_step_size(t, h);
    State<O> next = s;
    if constexpr (!exerts_no_load<F>) {
      const Wrench<T> load = forces(t, s, m);
      next.p_world.noalias() += h * load.force;
      next.L_world.noalias() += h * load.torque;
    }
    next.x_world.noalias() += (h * m.inverse_mass()) * next.p_world;
    // w1 = R0 I0^-1 R0^T L1. For an isotropic body it is L1 / I; otherwise the move is taken in
    // the body frame, cay(h w1) R0 = R0 cay(h I0^-1 R0^T L1), which skips mapping w1 back to
    // the world (a third of the rotation's arithmetic).
    if (m.isotropic()) {
      next.orientation = O::cayley_update(s.orientation, (h * m.I_body_inverse()(0, 0)) * next.L_world);
    } else {
      // h folded into I0^-1 before L1 arrives: one product fewer between R0 and R1.
      const Vec3<T> L1_body = O::to_body(s.orientation, next.L_world);
      const Vec3<T> phi_body = m.principal() ? Vec3<T>((h * m.I_body_inverse_diagonal()).cwiseProduct(L1_body))
                                             : Vec3<T>((h * m.I_body_inverse()) * L1_body);
      next.orientation = O::cayley_update_body(s.orientation, phi_body);
    }
    if (projection == Projection::after_step) O::project(next.orientation);
    detail::commit(s, next, t);
  }
};

}  // namespace rigid
