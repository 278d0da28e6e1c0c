#pragma once
/// @file
/// Explicit Runge-Kutta on the embedded state: every component, R (or q) included, is
/// advanced additively, s1 = s0 + h sum b_i k_i. R leaves SO(3) by O(h^(p+1)) a step; with
/// Projection::after_step it is projected back once per step (not per stage: the stages
/// are part of the scheme's consistency and must see the unprojected combination).
///
/// ExplicitRungeKutta<tableau::Euler> is explicit Euler exactly as the formulation writes it
/// (docs/conventions.md, "The state derivative"):
/// x += h p/m, R += h [w]x R, p += h f, L += h tau, all rates taken at the old state.

#include <array>

#include "rigid/integrate/butcher_tableau.hpp"
#include "rigid/integrate/step_common.hpp"

namespace rigid {

/// The explicit Runge-Kutta scheme of the tableau Tableau on the whole state, with an
/// additive orientation update projected once per step.
template <ButcherTableau Tableau>
class ExplicitRungeKutta {
 public:
  /// The name the examples accept (--integrator).
  static constexpr std::string_view name = Tableau::name;
  /// The order of accuracy (observed and checked by the tests).
  static constexpr int order = Tableau::order;

  /// Whether R (or q) is projected back onto the rotations after each step (the default).
  Projection projection = Projection::after_step;

  /// Advances s by one step of h seconds from time t (s) under the loads `forces`; on a throw
  /// (InvalidArgument for bad input, NumericalError for a non-finite result) s is unchanged.
  template <OrientationRepresentation O, ForceField<O> F>
  void step(State<O>& s, const MassProperties<typename O::Scalar>& m, typename O::Scalar t,
            typename O::Scalar h, const F& forces) const {
    using T = typename O::Scalar;
    detail::check_step_size(t, h);
    State<O> next = s;
    if constexpr (exerts_no_load<F>) {
      // p and L are constant, so v is, and x advances by h v exactly; only the orientation
      // needs the stages.
      std::array<typename O::Tangent, Tableau::stages> k;
      detail::static_for<Tableau::stages>([&]<int i>() {
        typename O::Value stage = s.orientation;
        detail::static_for<i>([&]<int j>() {
          if constexpr (!Tableau::a[i][j].is_zero())
            O::add_scaled(stage, k[j], h * Tableau::a[i][j].template as<T>());
        });
        k[i] = O::rate(stage, angular_velocity(m, stage, s.L_world));
      });
      detail::static_for<Tableau::stages>([&]<int i>() {
        if constexpr (!Tableau::b[i].is_zero())
          O::add_scaled(next.orientation, k[i], h * Tableau::b[i].template as<T>());
      });
      next.x_world.noalias() += (h * m.inverse_mass()) * s.p_world;
    } else {
      std::array<StateRate<O>, Tableau::stages> k;
      detail::static_for<Tableau::stages>([&]<int i>() {
        State<O> stage = s;
        detail::static_for<i>([&]<int j>() {
          if constexpr (!Tableau::a[i][j].is_zero())
            add_scaled(stage, k[j], h * Tableau::a[i][j].template as<T>());
        });
        k[i] = state_rate(m, stage, t + Tableau::c[i].template as<T>() * h, forces);
      });
      detail::static_for<Tableau::stages>([&]<int i>() {
        if constexpr (!Tableau::b[i].is_zero())
          add_scaled(next, k[i], h * Tableau::b[i].template as<T>());
      });
    }
    if (projection == Projection::after_step) O::project(next.orientation);
    detail::commit(s, next, t);
  }
};

/// Explicit Euler (`euler`), exactly as the formulation writes it.
using ExplicitEuler = ExplicitRungeKutta<tableau::Euler>;
/// The explicit midpoint rule (`midpoint`), second order.
using ExplicitMidpoint = ExplicitRungeKutta<tableau::Midpoint>;
/// Heun's method (`heun`), second order.
using Heun = ExplicitRungeKutta<tableau::Heun>;
/// Kutta's third-order method (`rk3`).
using Kutta3 = ExplicitRungeKutta<tableau::Kutta3>;
/// The classic fourth-order Runge-Kutta method (`rk4`).
using RungeKutta4 = ExplicitRungeKutta<tableau::ClassicRk4>;

}  // namespace rigid
