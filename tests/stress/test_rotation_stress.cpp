// Rotation stress: one torque-free body for 10^6 steps, the tennis-racket flip against its
// elliptic-function period, and a fast thin body at a game step. Needs rigid::core only.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rigid/core.hpp"
#include "rigid/integrate/all.hpp"
#include "stress_support.hpp"

using namespace rigid;
using rigid::stress::fmt;
using rigid::stress::summary;
using O = MatrixOrientation<double>;
using L = long double;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

// ---- 10^6 steps -------------------------------------------------------------------------

struct LongRun {
  double energy_first = 0;  // max |E - E0| / E0 over the first tenth of the steps
  double energy_last = 0;   // ... over the last tenth
  double momentum = 0;      // max | |L| - |L0| | / |L0|
  double drift = 0;         // max ||R^T R - E||_F
  long long steps = 0;
};

// A 1 x 2 x 3 m, 1 kg box (moments 13/12, 10/12, 5/12) spun mostly about its smallest axis,
// far from the intermediate-axis separatrix: 2.1 rad/s, h |w| = 0.02 at h = 0.01 s. Sampled
// every 10 steps (the motion's period is ~300 steps, so the maxima are seen).
template <typename I>
LongRun long_run(long long n) {
  const auto m = MassProperties<double>::solid_box(1.0, Vec3<double>(1, 2, 3));
  State<O> s = make_state<O>(m, Vec3<double>::Zero(), O::identity(), Vec3<double>::Zero(),
                             Vec3<double>(0.4, 0.2, 2.0));
  const double E0 = kinetic_energy(m, s), L0 = s.L_world.norm(), h = 0.01;
  const I integrator;
  const long long tenth = n / 10;
  LongRun out;
  out.steps = n;
  for (long long i = 0; i < n; ++i) {
    integrator.step(s, m, h * double(i), h, NoForces{});
    if (i % 10 != 9) continue;
    const double e = std::abs(kinetic_energy(m, s) - E0) / E0;
    if (i < tenth) out.energy_first = std::max(out.energy_first, e);
    if (i >= n - tenth) out.energy_last = std::max(out.energy_last, e);
    out.momentum = std::max(out.momentum, std::abs(s.L_world.norm() - L0) / L0);
    out.drift = std::max(out.drift, O::drift(s.orientation));
  }
  return out;
}

// The criteria every scheme here meets: R on SO(3) to 1e-12 (projection after each step, or
// on the group by construction), and |L| to round-off: with no torque none of these schemes
// writes L_world at all (free sub-flows and free-flight paths leave it alone), so 4 ulps is
// generous.
void check_group_and_momentum(const std::string& name, const LongRun& r) {
  summary("10^6 steps " + name, "max ||R^T R - E|| = " + fmt(r.drift) + ", max ||L|-|L0||/|L0| = " + fmt(r.momentum),
          "<= 1e-12 and <= 4 eps");
  CHECK(r.drift <= 1e-12);
  CHECK(r.momentum <= 4 * eps);
}

// Bounded, not growing: for a structure-preserving scheme the energy error oscillates (a
// modified energy is conserved; Hairer, Lubich, Wanner, Geometric Numerical Integration,
// §IX.8), so its maximum over the last tenth of the run is the maximum over the first tenth,
// up to the quasi-periodic beat. A secular drift linear in t would make the last tenth 10 to
// 19 times the first; the bound allows a factor 2.
void check_no_secular_growth(const std::string& name, const LongRun& r) {
  summary("10^6 steps " + name,
          "max |dE|/E0 first tenth = " + fmt(r.energy_first) + ", last tenth = " + fmt(r.energy_last),
          "last <= 2 first + 64 eps");
  CHECK(r.energy_last <= 2 * r.energy_first + 64 * eps);
}

}  // namespace

TEST_CASE("10^6 steps: split2 conserves |L| to round-off, energy error bounded, R on SO(3)", "[stress][long-run]") {
  const LongRun r = long_run<Split2>(stress::scaled(1'000'000LL, 100'000LL));
  check_group_and_momentum("split2", r);
  check_no_secular_growth("split2", r);
  // Second order: the bounded error is O((h w)^2) = 4e-4 times a constant of order one.
  CHECK(r.energy_first <= 4e-4);
}

TEST_CASE("10^6 steps: split4 conserves |L| to round-off, energy error bounded, R on SO(3)", "[stress][long-run]") {
  const LongRun r = long_run<Split4>(stress::scaled(1'000'000LL, 50'000LL));
  check_group_and_momentum("split4", r);
  check_no_secular_growth("split4", r);
  CHECK(r.energy_first <= 1.6e-7);  // fourth order: O((h w)^4) = 1.6e-7
}

TEST_CASE("10^6 steps: exact-free keeps energy and |L| to round-off, R on SO(3)", "[stress][long-run]") {
  const LongRun r = long_run<ExactFree>(stress::scaled(1'000'000LL, 20'000LL));
  check_group_and_momentum("exact-free", r);
  // The flow is exact, so the energy error is round-off only: each step re-reads (R, L) and
  // rounds R by a few ulps, a random walk of ~sqrt(n) steps; 64 sqrt(n) eps bounds it.
  const double bound = 64 * std::sqrt(double(r.steps)) * eps;
  summary("10^6 steps exact-free", "max |dE|/E0 = " + fmt(std::max(r.energy_first, r.energy_last)),
          "<= 64 sqrt(n) eps = " + fmt(bound));
  CHECK(std::max(r.energy_first, r.energy_last) <= bound);
}

TEST_CASE("10^6 steps: semi-implicit Euler's energy error is bounded, not growing", "[stress][long-run]") {
  const LongRun r = long_run<SemiImplicitEuler>(stress::scaled(1'000'000LL, 100'000LL));
  check_group_and_momentum("semi-implicit-euler", r);
  check_no_secular_growth("semi-implicit-euler", r);
}

// ---- the tennis-racket flip ------------------------------------------------------------------

namespace {

// The same 1 x 2 x 3 m box spun at 10 rad/s about its middle (y) axis with 0.02 rad/s about
// each of the others.
const MassProperties<double>& racket() {
  static const auto m = MassProperties<double>::solid_box(1.0, Vec3<double>(1, 2, 3));
  return m;
}
const Vec3<double> racket_w0(0.02, 10, 0.02);

// The time between flips, from Landau and Lifshitz, Mechanics §37. With I1 < I2 < I3 and
// M^2 > 2 E I2 (eqs. 37.10-37.11),
//   Omega1 = sqrt((2 E I3 - M^2) / (I1 (I3 - I1))) cn tau,
//   Omega2 = sqrt((2 E I3 - M^2) / (I2 (I3 - I2))) sn tau,
//   Omega3 = sqrt((M^2 - 2 E I1) / (I3 (I3 - I1))) dn tau,
//   tau = t sqrt((I3 - I2)(M^2 - 2 E I1) / (I1 I2 I3)),
//   k^2 = (I2 - I1)(2 E I3 - M^2) / ((I3 - I2)(M^2 - 2 E I1));
// for M^2 < 2 E I2 the suffixes 1 and 3 are interchanged. sn has period 4K(k^2) in tau
// (eq. 37.12: T = 4K sqrt(I1 I2 I3 / ((I3 - I2)(M^2 - 2 E I1)))), and the middle-axis
// component Omega2 changes sign at tau = 2jK: the body flips every T/2 =
//   2K sqrt(I1 I2 I3 / ((I3 - I2)(M^2 - 2 E I1))).
// Near the separatrix k^2 -> 1, where 1 - k^2 formed as a difference has no digit left, so
// it is formed from the identity
//   (I3 - I2)(M^2 - 2 E I1) - (I2 - I1)(2 E I3 - M^2) = (I3 - I1)(M^2 - 2 E I2),
// with M^2 - 2 E Ij = sum_i I_i Omega_i^2 (I_i - Ij), in which the j term vanishes exactly.
struct FlipPeriod {
  L half_period;  // T/2
  L K;            // K(k^2)
  L gap_mid;      // M^2 - 2 E I2
};
FlipPeriod flip_period(const Vec3<L>& J, const Vec3<L>& w) {
  auto gap = [&](int j) {  // M^2 - 2 E I_j
    L g = 0;
    for (int i = 0; i < 3; ++i)
      if (i != j) g += J[i] * w[i] * w[i] * (J[i] - J[j]);
    return g;
  };
  int lo = 0, mid = 0, hi = 0;  // indices of the smallest, middle, largest moment
  for (int i = 0; i < 3; ++i) {
    if (J[i] < J[lo]) lo = i;
    if (J[i] > J[hi]) hi = i;
  }
  mid = 3 - lo - hi;
  if (gap(mid) < 0) std::swap(lo, hi);  // M^2 < 2 E I2: suffixes 1 and 3 interchanged
  const L I1 = J[lo], I2 = J[mid], I3 = J[hi];
  const L denominator = (I3 - I2) * gap(lo);
  const L mc = (I3 - I1) * gap(mid) / denominator;
  const L m = (I2 - I1) * -gap(hi) / denominator;
  const L K = elliptic_K(m, mc);
  return {2 * K * std::sqrt(I1 * I2 * I3 / denominator), K, gap(mid)};
}

// Sign changes of Omega2 (body y) along the integrated motion, each located by linear
// interpolation between the two steps around it (Omega2 has an inflection at its zero,
// sn'' = 0 where sn = 0, so the interpolation error is O(h^3)).
template <typename I>
std::vector<double> integrated_flips(double h, int count, double& energy_error) {
  const auto& m = racket();
  State<O> s = make_state<O>(m, Vec3<double>::Zero(), O::identity(), Vec3<double>::Zero(), racket_w0);
  const double E0 = kinetic_energy(m, s);
  const I integrator;
  std::vector<double> flips;
  double previous = angular_velocity_body(m, s)[1];
  energy_error = 0;
  // 10^7 steps is ~80 flip periods at these h: a run that has not flipped `count` times by
  // then is broken, and the size check below says so.
  for (long long i = 0; int(flips.size()) < count && i < 10'000'000; ++i) {
    integrator.step(s, m, h * double(i), h, NoForces{});
    const double now = angular_velocity_body(m, s)[1];
    if ((now < 0) != (previous < 0)) flips.push_back(h * (double(i) + previous / (previous - now)));
    previous = now;
    if (i % 16 == 0) energy_error = std::max(energy_error, std::abs(kinetic_energy(m, s) - E0) / E0);
  }
  return flips;
}

// The closed form's own sign changes of Omega2, by bisection in long double.
std::vector<L> exact_flips(L half_period, int count) {
  const TorqueFreeSolution<L> exact(racket().I_body().diagonal().cast<L>(), racket_w0.cast<L>());
  const auto omega2 = [&](L t) { return exact.angular_velocity_body(t)[1]; };
  std::vector<L> flips;
  L a = 0;
  for (int j = 0; j < count; ++j) {
    // Omega2 starts near its maximum and changes sign once in every half period.
    L lo = a, hi = a + half_period;
    const bool lo_negative = omega2(lo) < 0;
    REQUIRE(lo_negative != (omega2(hi) < 0));
    for (int it = 0; it < 80; ++it) {
      const L c = (lo + hi) / 2;
      ((omega2(c) < 0) == lo_negative ? lo : hi) = c;
    }
    flips.push_back((lo + hi) / 2);
    a = flips.back() + half_period / 2;
  }
  return flips;
}

}  // namespace

TEST_CASE("tennis racket: 20+ flips at the period of Landau-Lifshitz §37", "[stress][racket]") {
  constexpr int flips = 24;
  const Vec3<L> J = racket().I_body().diagonal().cast<L>(), w0 = racket_w0.cast<L>();
  const FlipPeriod period = flip_period(J, w0);
  const L T_half = period.half_period;
  const std::vector<L> exact = exact_flips(T_half, flips);
  // The closed form (an independent formulation: Celledoni et al.'s rewriting, integrated
  // phase by phase) must flip exactly every T/2 of the textbook formula: the bisection
  // resolves the times to ~1e-18 s, and the closed form's own round-off in long double at
  // this distance to the separatrix (mc ~ 1e-5) is ~eps_ld / mc relative, so 1e-12 T/2.
  L worst_exact = 0;
  for (int j = 1; j < flips; ++j) worst_exact = std::max(worst_exact, std::abs((exact[j] - exact[j - 1]) - T_half));
  summary("racket closed form", "T/2 = " + fmt(double(T_half)) + " s, worst |interval - T/2| = " +
          fmt(double(worst_exact)) + " s over " + std::to_string(flips) + " flips", "<= 1e-12 T/2");
  CHECK(worst_exact <= 1e-12L * T_half);

  // Integrated flip times against the exact ones. Near the separatrix the flip time is
  // sensitive to the energy: K ~ ln(4 / sqrt(mc)) and mc is proportional to M^2 - 2 E I2 (a
  // ~1e-6 fraction of M^2 here), so a relative energy error d changes 2 E I2 by 2 I2 E d and
  // each half period by dK / K = I2 E d / ((M^2 - 2 E I2) K) = S d; M^2 is exact for all
  // three schemes (no torque: L_world is not written). The j-th flip therefore moves by at
  // most j S d_max T/2. Each scheme's energy error is bounded on its own first (its order at
  // this h), so the flip criterion cannot loosen with a bad run.
  const L E = 0.5L * w0.dot(J.cwiseProduct(w0));
  const L S = J[1] * E / (period.gap_mid * period.K);
  struct Case {
    std::string name;
    double h, energy_bound;
    std::vector<double> times;
    double energy_error;
  };
  std::vector<Case> cases;
  const auto run = [&]<typename I>(const std::string& name, double h, double energy_bound) {
    Case c{name, h, energy_bound, {}, 0};
    c.times = integrated_flips<I>(h, flips, c.energy_error);
    REQUIRE(c.times.size() == std::size_t(flips));
    cases.push_back(c);
  };
  // exact-free at h = 0.01: the exact flow, energy to round-off.
  run.operator()<ExactFree>("exact-free", 0.01, 1e-12);
  // rk4 at h = 1e-3 (h |w| = 0.01): energy drifts, ~1e-12 per 1000 steps at this h.
  run.operator()<RungeKutta4>("rk4", 1e-3, 1e-9);
  // split4 at h = 1e-3: |L| exact, a bounded O((h w)^4) energy error.
  run.operator()<Split4>("split4", 1e-3, 1e-9);
  for (const Case& c : cases) {
    // The energy-induced bound, plus a round-off floor for the exact flow: the closed form's
    // phase near the separatrix is only as good as eps / mc per step (test_exact_free's racket
    // case measures 3e-8 rad over 20 s in double), 1e-6 T/2 over these ~80 s.
    const L tolerance = L(flips) * S * L(c.energy_error) + 1e-6L;
    L worst = 0;
    for (int j = 0; j < flips; ++j) worst = std::max(worst, std::abs(L(c.times[j]) - exact[j]));
    summary("racket " + c.name + " h = " + fmt(c.h),
            std::to_string(flips) + " flips, worst |t_j - t_j exact| = " + fmt(double(worst / T_half)) +
                " T/2; max |dE|/E0 = " + fmt(c.energy_error),
            "|dE|/E0 <= " + fmt(c.energy_bound) + ", flips <= 24 S |dE|/E0 + 1e-6 = " + fmt(double(tolerance)) +
                " T/2 (S = " + fmt(double(S)) + ")");
    CHECK(c.energy_error <= c.energy_bound);
    CHECK(worst <= tolerance * T_half);
  }
}

// ---- a fast thin body at a game step ------------------------------------------------------

namespace {

struct ThinRun {
  double energy_max_ratio = 0;   // max E / E0
  double worst_rise = 0;         // max (E_{k+1} - E_k) / E0
  double energy_final_ratio = 0; // E / E0 at the end
  bool threw = false;            // a step threw NumericalError (the state was kept)
  int steps_done = 0;
  bool finite = true;
};

// Moments 1 : 100, 100 rad/s about the body diagonal (so the gyroscopic term w x J w is
// large), h = 1/60 s: h |w| = 1.7 rad a step, 600 steps (10 s).
//   rod   (0.01, 1, 1) kg m^2: a thin rod, the symmetric 1:100 body;
//   plate (0.01, 0.99, 1) kg m^2: the asymmetric 1:100 body at the thin-plate limit
//         I1 + I2 = I3 of the triangle inequality.
const Vec3<double> rod(0.01, 1, 1), plate(0.01, 0.99, 1);

template <typename I>
ThinRun thin_run(const Vec3<double>& moments, const I integrator = {}) {
  const auto m = MassProperties<double>::from_principal(1.0, moments);
  State<O> s = make_state<O>(m, Vec3<double>::Zero(), O::identity(), Vec3<double>::Zero(),
                             Vec3<double>(Vec3<double>::Ones().normalized() * 100.0));
  const double E0 = kinetic_energy(m, s), h = 1.0 / 60.0;
  ThinRun out;
  double previous = E0;
  for (int i = 0; i < 600; ++i) {
    try {
      integrator.step(s, m, h * i, h, NoForces{});
    } catch (const NumericalError&) {
      out.threw = true;
      break;
    }
    ++out.steps_done;
    const double E = kinetic_energy(m, s);
    out.finite = out.finite && std::isfinite(E) && s.all_finite();
    out.energy_max_ratio = std::max(out.energy_max_ratio, E / E0);
    out.worst_rise = std::max(out.worst_rise, (E - previous) / E0);
    previous = E;
  }
  out.energy_final_ratio = previous / E0;
  return out;
}

// Implicit Euler on J w' + w x J w = 0, solved exactly, cannot raise the energy: dotting
// J (w1 - w0) = -h w1 x J w1 with w1 gives w1.J w1 = w1.J w0 <= |w1|_J |w0|_J (Cauchy-Schwarz
// in the J inner product), so E1 <= E0. The integrator takes one Newton step of it (Catto
// 2015); the criterion is the exact scheme's property: E never above E0 and no step raising
// it by more than round-off (16 eps E0).
void check_thin_stable(const std::string& name, const ThinRun& r) {
  summary("thin body " + name + " gyroscopic-implicit-euler",
          "max E/E0 = " + fmt(r.energy_max_ratio) + ", worst one-step rise = " + fmt(r.worst_rise) +
              " E0, final E/E0 = " + fmt(r.energy_final_ratio) + ", steps = " + std::to_string(r.steps_done),
          "600 finite steps, max E/E0 <= 1 + 16 eps, rise <= 16 eps E0");
  CHECK_FALSE(r.threw);
  CHECK(r.finite);
  CHECK(r.energy_max_ratio <= 1 + 16 * eps);
  CHECK(r.worst_rise <= 16 * eps);
}

}  // namespace

TEST_CASE("fast thin rod, 1:100, 100 rad/s, h = 1/60: gyroscopic-implicit-euler stable, energy never rises",
          "[stress][thin-body]") {
  check_thin_stable("rod", thin_run<GyroscopicImplicitEuler>(rod));
}

// The asymmetric plate needs the implicit solution, not one Newton step of it: at h |w| = 1.7
// Catto's single step (the integrator's default) lets the energy rise threefold, which the
// second test pins down so the documentation (gyroscopic_implicit_euler.hpp) stays true.
// Iterated (at most 8 steps; they stop at round-off, 3 here), the scheme meets the bound.
TEST_CASE("fast thin plate, 1:100, 100 rad/s, h = 1/60: gyroscopic-implicit-euler stable, energy never rises",
          "[stress][thin-body]") {
  GyroscopicImplicitEuler iterated;
  iterated.newton_iterations = 8;
  check_thin_stable("plate, Newton iterated", thin_run(plate, iterated));
}

TEST_CASE("fast thin plate with one Newton step (the default): the energy rise, measured", "[stress][thin-body]") {
  const ThinRun one = thin_run<GyroscopicImplicitEuler>(plate);
  summary("thin body plate, gyroscopic-implicit-euler with one Newton step",
          "max E/E0 = " + fmt(one.energy_max_ratio) + ", worst one-step rise = " + fmt(one.worst_rise) + " E0",
          "documented failure: max E/E0 > 1.5");
  CHECK(one.energy_max_ratio > 1.5);
}

TEST_CASE("fast thin body without the implicit gyroscopic term: the failure, measured", "[stress][thin-body]") {
  // The failure the implicit option exists for, on the rod that gyroscopic-implicit-euler
  // keeps stable. Semi-implicit Euler keeps |L| (no torque: L_world is untouched) and R on
  // SO(3) (Cayley map), so its energy 1/2 L.I^-1 L stays finite but is pumped towards the
  // bound |L|^2 / (2 I_min) = 67 E0 (L moves onto the thin axis). Explicit Euler adds
  // h [w]x R to R: at h |w| = 1.7 the result is so far from a rotation that the projection
  // diverges and the first step throws NumericalError (the state kept). Criterion, the
  // failure as measured: semi-implicit Euler reaches >= 10 E0; explicit Euler throws.
  const ThinRun sie = thin_run<SemiImplicitEuler>(rod);
  const ThinRun euler = thin_run<ExplicitEuler>(rod);
  summary("thin body rod semi-implicit-euler (failure)",
          "max E/E0 = " + fmt(sie.energy_max_ratio) + ", final E/E0 = " + fmt(sie.energy_final_ratio) +
              (sie.threw ? ", threw NumericalError" : ""),
          "fails: max E/E0 >= 10");
  summary("thin body rod euler (failure)",
          std::string(euler.threw ? "threw NumericalError" : "did not throw") + " after " +
              std::to_string(euler.steps_done) + " steps, max E/E0 = " + fmt(euler.energy_max_ratio),
          "fails: NumericalError");
  CHECK(sie.energy_max_ratio >= 10);
  CHECK(euler.threw);
}
