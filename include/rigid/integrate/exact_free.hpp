#pragma once
/// @file
/// Integrators built on the exact torque-free flow (torque_free_solution.hpp):
///
///   ExactFree      "exact-free"       the free rotation exactly, for any step: the state after
///                                     h is the closed-form solution from the state before, to
///                                     round-off. L_world is not touched by the rotation, so it
///                                     is conserved exactly. Forces (no torque) are applied by
///                                     the Strang splitting of load_splitting.hpp, which is the
///                                     exact translation for a constant force (gravity). A
///                                     torque makes the rotation inexact, so exact-free refuses
///                                     one: InvalidArgument, naming it, before any change.
///   ExactFreeKick  "exact-free-kick"  the same with torques too: half kick of p and L, the
///                                     exact free flow, half kick (Strang). Second order for
///                                     loads that depend on (t, x, R); exact for zero loads.
///
/// The flow works in the principal frame. A diagonal I_body (body axes principal: what
/// MassProperties::solid_box etc. produce) is the fast path; otherwise each step diagonalises
/// I_body once (a 3x3 symmetric eigen-decomposition, a few hundred ns), since there is no
/// per-body cache to keep it in.

#include "rigid/integrate/load_splitting.hpp"

namespace rigid {

namespace detail {

/// The exact free rotation over dt, from the current (R, L): R <- R V D V^T, L unchanged.
template <OrientationRepresentation O>
void exact_free_rotation(State<O>& s, const BodyPrincipalFrame<typename O::Scalar>& axes, typename O::Scalar dt) {
  using T = typename O::Scalar;
  typename O::Value op = to_principal<O>(s.orientation, axes);
  const Vec3<T> M = O::to_body(op, s.L_world);
  const TorqueFreeFlow<T> flow = torque_free_flow<T>(axes.moments, M, dt);
  rotate_in_body<O>(op, flow.rotation);
  s.orientation = from_principal<O>(op, axes);
}

template <bool AllowTorque>
class ExactFreeFlowIntegrator {
 public:
  /// The name the examples accept (--integrator).
  static constexpr std::string_view name = AllowTorque ? "exact-free-kick" : "exact-free";
  /// Exact for torque-free rotation at any step; second order with loads (Strang splitting).
  static constexpr int order = 2;

  // The flow keeps R on SO(3) to round-off; projection only stops the round-off random walk.
  /// Whether R (or q) is projected back onto the rotations after each step (the default).
  Projection projection = Projection::after_step;

  /// Advances s by one step of h seconds from time t (s) under the loads `forces`; on a throw
  /// (InvalidArgument for bad input, NumericalError for a non-finite result) s is unchanged.
  template <OrientationRepresentation O, ForceField<O> F>
  void step(State<O>& s, const MassProperties<typename O::Scalar>& m, typename O::Scalar t,
            typename O::Scalar h, const F& forces) const {
    using T = typename O::Scalar;
    detail::check_step_input(s, t, h);
    const BodyPrincipalFrame<T> axes = body_principal_frame(m.I_body());
    State<O> next = s;
    detail::compose_kick_free_kick<1>(next, m, t, h, forces, std::array<T, 1>{T(1)}, !AllowTorque, name,
                                      [&](State<O>& st, T dt) { exact_free_rotation(st, axes, dt); });
    if (projection == Projection::after_step) O::project(next.orientation);
    detail::commit(s, next, t);
  }
};

}  // namespace detail

/// The exact torque-free flow (`exact-free`); refuses a torque (InvalidArgument).
using ExactFree = detail::ExactFreeFlowIntegrator<false>;
/// Half torque kick, exact free flow, half kick (`exact-free-kick`): second order with torques.
using ExactFreeKick = detail::ExactFreeFlowIntegrator<true>;

}  // namespace rigid
