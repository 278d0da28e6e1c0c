// The torque-free asymmetric body: conservation, observed order and SO(3) drift for every
// integrator. The reference is the closed-form motion (Jacobi elliptic functions, Landau and
// Lifshitz, Mechanics §37; torque_free_solution.hpp) in long double, whose error (~1e-18) is
// eight orders below the smallest error measured here, itself checked against the two
// conserved quantities (energy and world L). It used to be a long double Lie-RK4 run of 16 000
// steps, which every test process of this program recomputed: 5 s each under ASan.
#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>

#include "integrator_list.hpp"

using namespace rigid;
using namespace rigid::testing;

namespace {

// A 1 x 2 x 3 box spun mostly about its largest axis with some of the other two: far from the
// intermediate-axis separatrix, so errors grow smoothly and the asymptotic order shows.
template <typename T>
MassProperties<T> free_body() {
  return MassProperties<T>::solid_box(T(1), Vec3<T>(T(1), T(2), T(3)));
}
template <typename O>
State<O> free_state(const MassProperties<typename O::Scalar>& m) {
  using T = typename O::Scalar;
  return make_state<O>(m, Vec3<T>::Zero(), O::identity(), Vec3<T>::Zero(), Vec3<T>(T(1), T(0.5), T(3)));
}

constexpr double t_end = 2.0;

struct Reference {
  Mat3<long double> R;
  Vec3<long double> w_body;
};

const Reference& reference() {
  static const Reference ref = [] {
    using L = long double;
    using O = MatrixOrientation<L>;
    const auto m = free_body<L>();
    const State<O> s0 = free_state<O>(m);
    const TorqueFreeSolution<L> exact(m.I_body().diagonal(), angular_velocity_body(m, s0), s0.R_wb());
    const Mat3<L> R = exact.orientation(L(t_end));
    const Vec3<L> w = exact.angular_velocity_body(L(t_end));
    // The reference must itself be trustworthy: its conserved quantities to ~1e-16 relative.
    const L E0 = kinetic_energy(m, s0);
    REQUIRE(std::abs(L(0.5) * w.dot(m.I_body() * w) - E0) / E0 <= 1e-15L);
    REQUIRE((R * (m.I_body() * w) - s0.L_world).norm() / s0.L_world.norm() <= 1e-15L);
    return Reference{R, w};
  }();
  return ref;
}

template <typename Setup>
struct RunResult {
  long double error;         // orientation angle error + relative body-w error
  long double energy_drift;  // |E(T) - E0| / E0
  long double L_drift;       // |L(T) - L0| / |L0|
};

template <typename Setup>
RunResult<Setup> run(int n) {
  using T = typename Setup::T;
  using O = typename Setup::Orientation;
  const auto m = free_body<T>();
  State<O> s = free_state<O>(m);
  const T E0 = kinetic_energy(m, s);
  const Vec3<T> L0 = s.L_world;
  integrate_steps(typename Setup::Integrator{}, s, m, T(0), T(t_end) / T(n), n, NoForces{});
  const Reference& ref = reference();
  const Mat3<long double> R = s.R_wb().template cast<long double>();
  const Vec3<long double> w = angular_velocity_body(m, s).template cast<long double>();
  return {so3_angle_between(R, ref.R) + (w - ref.w_body).norm() / ref.w_body.norm(),
          std::abs((long double)(kinetic_energy(m, s) - E0)) / E0,
          (long double)((s.L_world - L0).norm() / L0.norm())};
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("torque-free asymmetric body: observed order within 0.3 of the scheme's order",
                        "[integrate][battery]", PreciseSetups) {
  INFO(setup_name<TestType>());
  using I = typename TestType::Integrator;
  // Steps chosen per order so that the truncation error stays well above round-off
  // (in double, RK4 at 2 s / 400 steps errs by ~1e-9) and in the asymptotic range.
  const int n = I::order >= 4 ? 200 : (I::order >= 2 ? 1000 : 4000);
  const auto coarse = run<TestType>(n), fine = run<TestType>(2 * n);
  const double observed = std::log2(double(coarse.error / fine.error));
  INFO(I::name << " errors " << double(coarse.error) << " -> " << double(fine.error) << ", observed order "
               << observed);
  CHECK(std::abs(observed - I::order) <= 0.3);
  // Energy: an order-p scheme's relative drift falls at least as fast as h^p (some schemes do
  // better). It is the sum of a secular part and a part that oscillates with the phase of the
  // motion, so its ratio is noisier than the solution error's: 0.5 of slack instead of 0.3.
  if (fine.energy_drift > 1e3 * eps<typename TestType::T>()) {
    const double energy_order = std::log2(double(coarse.energy_drift / fine.energy_drift));
    INFO("energy drift " << double(coarse.energy_drift) << " -> " << double(fine.energy_drift));
    CHECK(energy_order >= I::order - 0.5);
  }
}

TEMPLATE_LIST_TEST_CASE("torque-free asymmetric body: world L exact, energy bounded, in every scalar",
                        "[integrate][battery]", AllSetups) {
  INFO(setup_name<TestType>());
  using T = typename TestType::T;
  using I = typename TestType::Integrator;
  const auto result = run<TestType>(2000);
  if constexpr (std::is_same_v<I, GyroscopicImplicitEuler>) {
    // Implicit Euler on the gyroscopic term dissipates: energy decreases, never increases,
    // and L_world is rebuilt from R J w each step, so it moves by O(h) too.
    CHECK(result.L_drift <= 0.05);
  } else {
    CHECK(result.L_drift == 0);  // no torque: L_world is never touched
  }
  // Energy error of an order-p scheme: about (h |w|)^p per radian turned, |w| ~ 3.2 rad/s, so
  // (1e-3 * 3.2)^p * 6.4 rad, times a safety factor 20, plus round-off per step.
  const double h_w = t_end / 2000 * 3.2;
  const double bound = 20 * 6.4 * std::pow(h_w, I::order) + 2000 * 16 * double(eps<T>());
  INFO("energy drift " << double(result.energy_drift) << " bound " << bound);
  CHECK(double(result.energy_drift) <= bound);
}

TEMPLATE_LIST_TEST_CASE("re-orthonormalisation keeps R on SO(3) to 1e-12, and without it the drift grows",
                        "[integrate][battery]", DoubleSetups) {
  INFO(setup_name<TestType>());
  using T = typename TestType::T;
  using O = typename TestType::Orientation;
  using I = typename TestType::Integrator;
  const auto m = free_body<T>();
  const T h = T(1e-2);
  // Explicit Euler multiplies the energy by about 1 + (h |w|)^2 a step (|w| ~ 3.2 rad/s here), so
  // over 5 000 steps w grows until the state overflows (non-finite by t = 10 s without
  // projection, measured); 500 steps (e^0.5 in energy) keep it finite and still show the drift.
  const int n = std::is_same_v<I, ExplicitEuler> ? 500 : 5000;

  State<O> projected = free_state<O>(m), drifting = projected;
  I with_projection, without_projection;
  without_projection.projection = Projection::none;
  T max_projected = 0;
  for (int i = 0; i < n; ++i) {
    with_projection.step(projected, m, T(i) * h, h, NoForces{});
    without_projection.step(drifting, m, T(i) * h, h, NoForces{});
    max_projected = std::max(max_projected, O::drift(projected.orientation));
  }
  CHECK(max_projected <= T(1e-12));
  const T drift = O::drift(drifting.orientation);
  INFO(I::name << " " << O::name << ": drift without projection after " << n << " steps: " << drift);
  if constexpr (moves_on_group<I>) {
    // On the group by construction: only round-off accumulates, a random walk of ~sqrt(n) ulps.
    CHECK(drift <= T(1e-12));
  } else {
    // Additive: each step leaves SO(3) by O(h^(p+1)) and the departures add up. That it is
    // measurably above round-off is what makes projection necessary.
    CHECK(drift > T(1e3) * eps<T>());
  }
}

TEST_CASE("the implicit gyroscopic term keeps an intermediate-axis body stable at a large step", "[integrate]") {
  // A 1 x 2 x 3 box spun at 10 rad/s near its intermediate axis, stepped at h = 0.05 s
  // (h |w| = 0.5 rad a step). Semi-implicit Euler treats w x I w explicitly and pumps energy
  // in; one Newton step of implicit Euler (Catto 2015) must never let the energy rise.
  using O = MatrixOrientation<double>;
  const auto m = free_body<double>();
  const State<O> s0 = make_state<O>(m, Vec3<double>::Zero(), O::identity(), Vec3<double>::Zero(),
                                    Vec3<double>(0.1, 10, 0.1));
  const double E0 = kinetic_energy(m, s0), h = 0.05;
  State<O> implicit_state = s0, explicit_state = s0;
  double previous = E0, worst_rise = 0;
  for (int i = 0; i < 400; ++i) {
    GyroscopicImplicitEuler{}.step(implicit_state, m, i * h, h, NoForces{});
    SemiImplicitEuler{}.step(explicit_state, m, i * h, h, NoForces{});
    const double E = kinetic_energy(m, implicit_state);
    worst_rise = std::max(worst_rise, E - previous);
    previous = E;
  }
  CHECK(worst_rise <= 16 * eps<double>() * E0);  // round-off only
  CHECK(kinetic_energy(m, implicit_state) <= E0);
  const double explicit_gain = kinetic_energy(m, explicit_state) / E0 - 1;
  INFO("semi-implicit Euler energy gain after 20 s: " << explicit_gain);
  CHECK(explicit_gain > 0.1);  // what the implicit treatment is for
}
