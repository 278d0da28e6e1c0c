#pragma once
/// @file
/// Splitting integrators for the free rigid body (McLachlan 1993, Phys. Rev. Lett. 71;
/// Reich 1994, Fields Inst. Commun. 1; Touma and Wisdom 1994, Astron. J. 107; Hairer, Lubich,
/// Wanner, Geometric Numerical Integration, §VII.5).
///
/// The kinetic energy in the principal frame is a sum of three terms,
///     T = T1 + T2 + T3,   Ti = M_i^2 / (2 I_i),   M = R^T L (body angular momentum),
/// and the flow of each one alone is exact and elementary: under Ti, M_i is constant, so the
/// body turns about its own axis e_i at the constant rate M_i / I_i:
///     R <- R exp(tau (M_i / I_i) [e_i]x),   L_world unchanged,
/// i.e. M <- exp(-tau (M_i / I_i) [e_i]x) M. Each sub-flow is a rotation, so R stays on SO(3)
/// and L_world is never modified at all: world L and |L| are conserved exactly, and each
/// sub-flow is a symplectic (Poisson) map, so energy errors stay bounded without drift.
///
///   Split2 "split2": Strang, T1(h/2) T2(h/2) T3(h) T2(h/2) T1(h/2) with the axes taken in
///                    order of increasing moment (1 smallest, 3 largest): symmetric, order 2.
///   Split4 "split4": Yoshida's triple jump of split2 (load_splitting.hpp), order 4.
///
/// Loads: the Strang kick-free-kick splitting of load_splitting.hpp around each free step
/// (split2: two load evaluations per step; split4: four, the inner kicks merged). Translation
/// is exact for constant forces. A non-diagonal I_body is diagonalised once per step.

#include <algorithm>

#include "rigid/integrate/load_splitting.hpp"

namespace rigid {

namespace detail {

/// The Strang splitting of the free rotation over dt, on the principal-frame orientation.
template <OrientationRepresentation O>
void strang_free_rotation(State<O>& s, const BodyPrincipalFrame<typename O::Scalar>& axes, typename O::Scalar dt) {
  using T = typename O::Scalar;
  std::array<int, 3> ix{0, 1, 2};
  std::sort(ix.begin(), ix.end(), [&](int a, int b) { return axes.moments[a] < axes.moments[b]; });
  typename O::Value op = to_principal<O>(s.orientation, axes);
  Vec3<T> M = O::to_body(op, s.L_world);
  const auto rotate_about = [&](int i, T tau) {
    const T theta = tau * M[i] / axes.moments[i];
    const T c = std::cos(theta), sn = std::sin(theta);
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    // M <- Rx(-theta) M (body momentum seen from the turned body): exact rotation in the j-k plane.
    const T Mj = c * M[j] + sn * M[k];
    const T Mk = -sn * M[j] + c * M[k];
    M[j] = Mj;
    M[k] = Mk;
    if constexpr (std::same_as<typename O::Value, Mat3<T>>) {
      // R <- R exp(theta [e_i]x): columns j and k turn in their plane, column i stays.
      const Vec3<T> cj = op.col(j), ck = op.col(k);
      op.col(j) = c * cj + sn * ck;
      op.col(k) = -sn * cj + c * ck;
    } else if constexpr (std::same_as<typename O::Value, Quat<T>>) {
      Vec3<T> axis = Vec3<T>::Zero();
      axis[i] = std::sin(theta / T(2));
      op = op * Quat<T>(std::cos(theta / T(2)), axis.x(), axis.y(), axis.z());
    } else {
      rotate_in_body<O>(op, rotation_about_axis<T>(i, theta));
    }
  };
  const T half = dt / T(2);
  rotate_about(ix[0], half);
  rotate_about(ix[1], half);
  rotate_about(ix[2], dt);
  rotate_about(ix[1], half);
  rotate_about(ix[0], half);
  s.orientation = from_principal<O>(op, axes);
}

template <int Order>
class RotationSplitting {
  static_assert(Order == 2 || Order == 4);

 public:
  /// The name the examples accept (--integrator).
  static constexpr std::string_view name = Order == 2 ? "split2" : "split4";
  /// The order of accuracy (observed and checked by the tests).
  static constexpr int order = Order;

  // Every sub-flow is a rotation; projection only stops the round-off random walk of R (q).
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
    const auto free = [&](State<O>& st, T dt) { strang_free_rotation(st, axes, dt); };
    if constexpr (Order == 2) {
      compose_kick_free_kick<1>(next, m, t, h, forces, std::array<T, 1>{T(1)}, false, name, free);
    } else {
      compose_kick_free_kick<3>(next, m, t, h, forces, yoshida_weights<T>(), false, name, free);
    }
    if (projection == Projection::after_step) O::project(next.orientation);
    detail::commit(s, next, t);
  }
};

}  // namespace detail

/// Strang splitting of the kinetic energy into exact rotations about the principal axes
/// (`split2`). Second order.
using Split2 = detail::RotationSplitting<2>;
/// Yoshida's composition of Split2 (`split4`). Fourth order.
using Split4 = detail::RotationSplitting<4>;

}  // namespace rigid
