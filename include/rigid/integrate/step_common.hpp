#pragma once
/// @file
/// What every integrator shares: the state rate ds/dt, the input checks that run before a step
/// touches anything, and the commit that refuses a non-finite result.

#include <cmath>
#include <utility>

#include "rigid/body/forces.hpp"

namespace rigid {

/// After each step an additive integrator leaves R (or q) slightly off SO(3) (the unit
/// sphere); after_step projects it back, none leaves the drift in place so it can be measured.
enum class Projection { after_step, none };

/// ds/dt = (v, [w]x R or 1/2 (0, w) q, f, tau)
template <OrientationRepresentation O>
struct StateRate {
  using T = typename O::Scalar;      ///< the scalar
  Vec3<T> dx;                         ///< dx/dt = v (m/s, world)
  typename O::Tangent dorientation;   ///< dR/dt or dq/dt
  Vec3<T> dp;                         ///< dp/dt = f (N, world)
  Vec3<T> dL;                         ///< dL/dt = tau (N m, world)
};

/// The state derivative of s at time t (s) under the loads `forces`.
template <OrientationRepresentation O, ForceField<O> F>
[[nodiscard]] StateRate<O> state_rate(const MassProperties<typename O::Scalar>& m, const State<O>& s,
                                      typename O::Scalar t, const F& forces) {
  const Wrench<typename O::Scalar> load = forces(t, s, m);
  return {velocity(m, s), O::rate(s.orientation, angular_velocity(m, s)), load.force, load.torque};
}

/// s += h k, component by component (the orientation additively).
template <OrientationRepresentation O>
void add_scaled(State<O>& s, const StateRate<O>& k, typename O::Scalar h) {
  s.x_world.noalias() += h * k.dx;
  O::add_scaled(s.orientation, k.dorientation, h);
  s.p_world.noalias() += h * k.dp;
  s.L_world.noalias() += h * k.dL;
}

namespace detail {

/// h and t are checked before anything is computed. The state is checked once, on the way out
/// (commit): every component of the old state is carried into the new one, so a non-finite
/// input always shows in the result, and only then is the input examined to tell the caller's
/// bad state (InvalidArgument) from a step that blew up (NumericalError). A valid step thus pays
/// for one finiteness check, not two.
template <Scalar T>
[[noreturn]] RIGID_COLD void throw_bad_step(T t, T h) {
  if (!(h > 0) || !std::isfinite(h))
    throw InvalidArgument(concat("step size h must be finite and > 0, got ", h));
  throw InvalidArgument(concat("time t must be finite, got ", t));
}

template <Scalar T>
void check_step_size(T t, T h) {
  if (!(h > 0) || !std::isfinite(h) || !std::isfinite(t)) [[unlikely]]
    throw_bad_step(t, h);
}

/// For a scheme that could not survive a non-finite input (an iteration that would never
/// converge on NaN): the state checked up front as well.
template <OrientationRepresentation O>
void check_step_input(const State<O>& s, typename O::Scalar t, typename O::Scalar h) {
  check_step_size(t, h);
  require_finite(s, "state before the step");
}

/// The state is replaced only by a finite result, so a step that blows up (a NaN force, an
/// overflowing spin) leaves the caller's state as it was.
template <OrientationRepresentation O>
[[noreturn]] RIGID_COLD void throw_non_finite_step(const State<O>& s, typename O::Scalar t) {
  require_finite(s, "state before the step");
  throw NumericalError(concat("step from t = ", t, " produced a non-finite state; the state was left unchanged"));
}

template <OrientationRepresentation O>
void commit(State<O>& s, const State<O>& next, typename O::Scalar t) {
  if (!next.all_finite()) [[unlikely]]
    throw_non_finite_step(s, t);
  s = next;
}

/// Calls f.template operator()<I>() for I = 0 .. N-1, unrolled at compile time so that the
/// Butcher coefficients are constants and the zero ones vanish.
template <int N, typename F>
constexpr void static_for(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) {
    (f.template operator()<I>(), ...);
  }(std::make_integer_sequence<int, N>{});
}

}  // namespace detail
}  // namespace rigid
