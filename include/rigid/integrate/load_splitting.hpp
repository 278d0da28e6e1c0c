#pragma once
/// @file
/// What the exact-flow and splitting integrators share: turning an orientation by a rotation
/// given in the principal body frame, and the Strang splitting of the loads from the free
/// motion.
///
/// Loads by splitting. The equations of motion are the sum of two vector fields: the free
/// motion (x' = p/m, R' = [w]x R, p' = 0, L' = 0) and the loads (p' = f, L' = tau, x and R
/// frozen). If f and tau depend on (t, x, R) only, the load flow is solved exactly by a kick
/// p += h f, L += h tau. Strang splitting (Strang 1968; Hairer, Lubich, Wanner, Geometric
/// Numerical Integration, §II.5 and §VI.4 for the rigid body)
///     kick(h/2) at (t, s0),  free(h),  kick(h/2) at (t + h, s after the free step)
/// is symmetric and second order; with an exact free flow it is exact when the loads vanish.
/// For translation the free flow is x += h p / m, so the composition gives
///     x1 = x0 + v0 h + f0 h^2 / (2 m),   p1 = p0 + h (f0 + f1) / 2,
/// the exact solution under a constant force (gravity). A symmetric composition of such
/// steps with Yoshida's weights is fourth order (Yoshida 1990, Phys. Lett. A 150); adjacent
/// half kicks at the same state merge, so a composition of k steps evaluates the loads k + 1
/// times. For loads that depend on the velocities (damping) the kick is explicit Euler of the
/// load flow and the splitting is first order in the damping coefficient.

#include <array>
#include <concepts>

#include "rigid/integrate/integrator.hpp"
#include "rigid/integrate/step_common.hpp"
#include "rigid/integrate/torque_free_solution.hpp"

namespace rigid::detail {

/// o <- o D, with D a rotation of the body frame (R <- R D, q <- q d).
template <OrientationRepresentation O>
void rotate_in_body(typename O::Value& o, const Mat3<typename O::Scalar>& D) {
  using T = typename O::Scalar;
  if constexpr (std::same_as<typename O::Value, Mat3<T>>) {
    o = o * D;
  } else if constexpr (std::same_as<typename O::Value, Quat<T>>) {
    o = o * Quat<T>(D);
  } else {
    o = O::from_matrix(O::to_matrix(o) * D);
  }
}

/// The body-frame orientation in the principal frame and back: R_p = R V, R = R_p V^T.
template <OrientationRepresentation O>
[[nodiscard]] typename O::Value to_principal(const typename O::Value& o, const BodyPrincipalFrame<typename O::Scalar>& axes) {
  if (axes.body_axes_are_principal) return o;
  typename O::Value out = o;
  rotate_in_body<O>(out, axes.V);
  return out;
}
template <OrientationRepresentation O>
[[nodiscard]] typename O::Value from_principal(const typename O::Value& o, const BodyPrincipalFrame<typename O::Scalar>& axes) {
  if (axes.body_axes_are_principal) return o;
  typename O::Value out = o;
  // V^T element by element: GCC 12 at -O1 reports a false "maybe uninitialized" inside
  // Eigen's aliasing check when a Matrix is built from a Transpose expression.
  Mat3<typename O::Scalar> V_transpose;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) V_transpose(i, j) = axes.V(j, i);
  rotate_in_body<O>(out, V_transpose);
  return out;
}

/// Whether the loads need evaluating at all: NoForces is known at compile time to be zero.
template <typename F>
inline constexpr bool has_loads = !std::same_as<F, NoForces>;

/// A symmetric composition of kick-free-kick steps with weights c_0 .. c_{k-1} (sum 1):
/// free(c_i h) is free_motion(state, tau) (which must leave p and L alone and turn only the
/// orientation; translation is done here), and the kicks between consecutive free steps
/// are merged. If reject_torque, a nonzero torque throws InvalidArgument (before any change
/// to the caller's state, which the caller commits only afterwards).
template <std::size_t K, OrientationRepresentation O, ForceField<O> F, typename FreeMotion>
void compose_kick_free_kick(State<O>& s, const MassProperties<typename O::Scalar>& m,
                            typename O::Scalar t, typename O::Scalar h, const F& forces,
                            const std::array<typename O::Scalar, K>& weights, bool reject_torque,
                            std::string_view integrator_name, FreeMotion&& free_motion) {
  using T = typename O::Scalar;
  const auto kick = [&](T time, T dt) {
    const Wrench<T> load = forces(time, s, m);
    if (reject_torque && load.torque != Vec3<T>::Zero())
      throw InvalidArgument(concat(integrator_name,
                                   " integrates torque-free rotation only, but the loads give torque ",
                                   load.torque.transpose(), " at t = ", time,
                                   "; use exact-free-kick for torques"));
    s.p_world.noalias() += dt * load.force;
    s.L_world.noalias() += dt * load.torque;
  };
  T elapsed = T(0);
  for (std::size_t i = 0; i < K; ++i) {
    const T dt = weights[i] * h;
    if constexpr (has_loads<F>) kick(t + elapsed, (i == 0 ? dt : (weights[i - 1] * h + dt)) / T(2));
    s.x_world.noalias() += (dt * m.inverse_mass()) * s.p_world;
    free_motion(s, dt);
    elapsed += dt;
  }
  if constexpr (has_loads<F>) kick(t + h, weights[K - 1] * h / T(2));
}

/// Yoshida's triple jump: S(g1 h) S(g0 h) S(g1 h) with g1 = 1/(2 - 2^(1/3)),
/// g0 = 1 - 2 g1 = -2^(1/3)/(2 - 2^(1/3)), fourth order for a symmetric second-order S
/// (Yoshida 1990, eq. 5.19; also Forest and Ruth 1990).
template <Scalar T>
[[nodiscard]] std::array<T, 3> yoshida_weights() {
  const T cbrt2 = std::cbrt(T(2));
  const T g1 = T(1) / (T(2) - cbrt2);
  return {g1, T(1) - T(2) * g1, g1};
}

}  // namespace rigid::detail
