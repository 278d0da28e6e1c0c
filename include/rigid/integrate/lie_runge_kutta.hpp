#pragma once
/// @file
/// Runge-Kutta-Munthe-Kaas: the same Butcher tableau, with the orientation advanced on the
/// group instead of in the embedding (Munthe-Kaas 1998, BIT 38; Iserles et al. 2000, Acta
/// Numerica §3). The orientation of stage i is exp([theta_i]x) o0 with
///   theta_i = h sum_j a_ij k_j,   k_j = dexp^{-1}_{theta_j}(w_j),
/// where w_j is the world angular velocity at stage j; then o1 = exp([theta]x) o0 with
/// theta = h sum b_i k_i. x, p and L are advanced as in the explicit scheme. Every
/// orientation the scheme forms is on SO(3) to round-off, and with the exact dexp^{-1}
/// the classical order carries over.
///
/// LieRungeKutta<tableau::Euler> is R <- exp(h [w]x) R with the other components as in
/// explicit Euler.

#include <array>

#include "rigid/integrate/butcher_tableau.hpp"
#include "rigid/integrate/step_common.hpp"

namespace rigid {

/// Runge-Kutta-Munthe-Kaas on the rotation group for the explicit tableau Tableau: every stage
/// stays on SO(3) by the exponential map.
template <ButcherTableau Tableau>
class LieRungeKutta {
 public:
  /// The name the examples accept (--integrator).
  static constexpr std::string_view name = Tableau::lie_name;
  /// The order of accuracy (observed and checked by the tests).
  static constexpr int order = Tableau::order;

  /// Whether R (or q) is projected back onto the rotations after each step (the default).
  /// Every value is on the group already; projection removes only the round-off random walk.
  Projection projection = Projection::after_step;

  /// Advances s by one step of h seconds from time t (s) under the loads `forces`; on a throw
  /// (InvalidArgument for bad input, NumericalError for a non-finite result) s is unchanged.
  template <OrientationRepresentation O, ForceField<O> F>
  void step(State<O>& s, const MassProperties<typename O::Scalar>& m, typename O::Scalar t,
            typename O::Scalar h, const F& forces) const {
    using T = typename O::Scalar;
    detail::check_step_size(t, h);
    constexpr int S = Tableau::stages;
    // Without loads p and L are constant and x moves by h v: only the rotation has stages.
    constexpr bool free_flight = exerts_no_load<F>;
    std::array<Vec3<T>, S> k_dx, k_theta, k_dp, k_dL;
    detail::static_for<S>([&]<int i>() {
      State<O> stage = s;
      Vec3<T> theta = Vec3<T>::Zero();
      detail::static_for<i>([&]<int j>() {
        if constexpr (!Tableau::a[i][j].is_zero()) {
          const T ha = h * Tableau::a[i][j].template as<T>();
          theta.noalias() += ha * k_theta[j];
          if constexpr (!free_flight) {
            stage.x_world.noalias() += ha * k_dx[j];
            stage.p_world.noalias() += ha * k_dp[j];
            stage.L_world.noalias() += ha * k_dL[j];
          }
        }
      });
      if constexpr (i > 0) stage.orientation = O::exp_update(s.orientation, theta);
      const Vec3<T> w = angular_velocity(m, stage);
      k_theta[i] = (i > 0) ? so3_dexp_inv(theta, w) : w;
      if constexpr (!free_flight) {
        const Wrench<T> load = forces(t + Tableau::c[i].template as<T>() * h, stage, m);
        k_dx[i] = velocity(m, stage);
        k_dp[i] = load.force;
        k_dL[i] = load.torque;
      }
    });
    State<O> next = s;
    Vec3<T> theta = Vec3<T>::Zero();
    detail::static_for<S>([&]<int i>() {
      if constexpr (!Tableau::b[i].is_zero()) {
        const T hb = h * Tableau::b[i].template as<T>();
        theta.noalias() += hb * k_theta[i];
        if constexpr (!free_flight) {
          next.x_world.noalias() += hb * k_dx[i];
          next.p_world.noalias() += hb * k_dp[i];
          next.L_world.noalias() += hb * k_dL[i];
        }
      }
    });
    if constexpr (free_flight) next.x_world.noalias() += (h * m.inverse_mass()) * s.p_world;
    next.orientation = O::exp_update(s.orientation, theta);
    if (projection == Projection::after_step) O::project(next.orientation);
    detail::commit(s, next, t);
  }
};

/// Euler on the group (`lie-euler`): R <- exp(h [w]x) R. First order.
using LieEuler = LieRungeKutta<tableau::Euler>;
/// Runge-Kutta-Munthe-Kaas with the classic tableau (`lie-rk4`). Fourth order.
using LieRungeKutta4 = LieRungeKutta<tableau::ClassicRk4>;

}  // namespace rigid
