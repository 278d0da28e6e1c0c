#pragma once
/// @file
/// Semi-implicit Euler with the gyroscopic term treated implicitly (Catto, "Numerical Methods",
/// GDC 2015). Euler's equations in the body frame, J w' + w x J w = tau, are stiff for a fast,
/// thin or intermediate-axis body: explicitly, w x J w pumps energy in at large steps. Here
/// the torque is applied explicitly, w1 = w0 + h J^-1 tau_b, and then Newton steps of
/// implicit Euler solve
///   f(w) = J (w - w1) + h w x J w = 0,   df/dw = J + h ([w]x J - [J w]x),
/// from w = w1. Solved exactly, implicit Euler cannot raise the energy (dot the equation with
/// w: w.J w = w.J w1 <= |w|_J |w1|_J), so it damps the gyroscopic exchange a little instead of
/// amplifying it, at any step size. The orientation then turns by h w about the body axis,
/// R1 = R0 exp(h [w]x) (exactly on SO(3)), and L1 = R1 J w.
///
/// Catto takes one Newton step (newton_iterations = 1, the default): at h |w| below about 1
/// that is the solution to round-off. Beyond it one step is not the solution: a 1:100 plate at
/// h |w| = 1.7 gains energy threefold in 600 steps (tests/stress/test_rotation_stress.cpp);
/// more iterations (they stop once the update is at round-off) keep the exact scheme's bound.

#include <Eigen/LU>

#include "rigid/integrate/step_common.hpp"

namespace rigid {

/// Semi-implicit Euler with the gyroscopic term w x I w taken implicitly (Newton on implicit
/// Euler in the body frame): stable for fast thin bodies. First order.
class GyroscopicImplicitEuler {
 public:
  /// The name the examples accept (--integrator).
  static constexpr std::string_view name = "gyroscopic-implicit-euler";
  /// The order of accuracy (observed and checked by the tests).
  static constexpr int order = 1;

  /// Whether R (or q) is projected back onto the rotations after each step (the default).
  Projection projection = Projection::after_step;
  /// At most this many Newton steps; they stop early once the update is at round-off.
  int newton_iterations = 1;

  /// Advances s by one step of h seconds from time t (s) under the loads `forces`; on a throw
  /// (InvalidArgument for bad input, NumericalError for a non-finite result) s is unchanged.
  template <OrientationRepresentation O, ForceField<O> F>
  void step(State<O>& s, const MassProperties<typename O::Scalar>& m, typename O::Scalar t,
            typename O::Scalar h, const F& forces) const {
    using T = typename O::Scalar;
    detail::check_step_size(t, h);
    if (newton_iterations < 1) [[unlikely]]
      throw InvalidArgument(detail::concat("gyroscopic-implicit-euler: newton_iterations must be >= 1, got ",
                                           newton_iterations));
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
      const Vec3<T> w_explicit = w_body;
      for (int k = 0; k < newton_iterations; ++k) {
        const Vec3<T> Jw = J * w_body;
        Vec3<T> residual = h * w_body.cross(Jw);
        if (k > 0) residual.noalias() += J * (w_body - w_explicit);
        const Mat3<T> jacobian = J + h * (skew(w_body) * J - skew(Jw));
        const Vec3<T> update = jacobian.partialPivLu().solve(residual);
        w_body -= update;
        if (update.norm() <= T(4) * std::numeric_limits<T>::epsilon() * w_body.norm()) break;
      }
    }
    const Vec3<T> w_world = O::to_world(s.orientation, w_body);
    next.orientation = O::exp_update(s.orientation, h * w_world);
    if (projection == Projection::after_step) O::project(next.orientation);
    next.L_world = O::to_world(next.orientation, J * w_body);
    detail::commit(s, next, t);
  }
};

}  // namespace rigid
