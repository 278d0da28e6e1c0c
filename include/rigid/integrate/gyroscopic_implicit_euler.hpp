#pragma once
// Semi-implicit Euler with the gyroscopic term treated implicitly (Catto, "Numerical Methods",
// GDC 2015). Euler's equations in the body frame, J w' + w x J w = tau, are stiff for a fast,
// thin or intermediate-axis body: explicitly, w x J w pumps energy in at large steps. Here
// the torque is applied explicitly, w1 = w0 + h J^-1 tau_b, and then one Newton step of
// implicit Euler solves
//   f(w) = J (w - w1) + h w x J w = 0,   df/dw = J + h ([w]x J - [J w]x),
// from w = w1. Implicit Euler damps the gyroscopic exchange a little instead of amplifying
// it, so energy does not grow at any step size. The orientation then turns by h w about the
// body axis, R1 = R0 exp(h [w]x) (exactly on SO(3)), and L1 = R1 J w.

#include <Eigen/LU>

#include "rigid/integrate/step_common.hpp"

namespace rigid {

class GyroscopicImplicitEuler {
 public:
  static constexpr std::string_view name = "gyroscopic-implicit-euler";
  static constexpr int order = 1;

  Projection projection = Projection::after_step;

  template <OrientationRepresentation O, ForceField<O> F>
  void step(State<O>& s, const MassProperties<typename O::Scalar>& m, typename O::Scalar t,
            typename O::Scalar h, const F& forces) const {
    using T = typename O::Scalar;
    detail::check_step_size(t, h);
    State<O> next = s;
    Vec3<T> w_body = angular_velocity_body(m, s);
    if constexpr (!exerts_no_load<F>) {
      const Wrench<T> load = forces(t, s, m);
      next.p_world.noalias() += h * load.force;
      w_body += h * m.apply_inverse_inertia(O::to_body(s.orientation, load.torque));
    }
    next.x_world.noalias() += (h * m.inverse_mass()) * next.p_world;

    const Mat3<T>& J = m.I_body();
    if (!m.isotropic()) {  // for J = c E the gyroscopic term w x J w is identically zero
      const Vec3<T> Jw = J * w_body;
      const Vec3<T> residual = h * w_body.cross(Jw);
      const Mat3<T> jacobian = J + h * (skew(w_body) * J - skew(Jw));
      w_body -= jacobian.partialPivLu().solve(residual);
    }
    const Vec3<T> w_world = O::to_world(s.orientation, w_body);
    next.orientation = O::exp_update(s.orientation, h * w_world);
    if (projection == Projection::after_step) O::project(next.orientation);
    next.L_world = O::to_world(next.orientation, J * w_body);
    detail::commit(s, next, t);
  }
};

}  // namespace rigid
