// The exact-free and exact-free-kick integrators: they satisfy the Integrator concept, step
// after step they reproduce the closed-form motion evaluated once at the final time, and
// with loads they are the Strang splitting they claim to be.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "rigid/integrate/exact_free.hpp"
#include "rigid/integrate/runge_kutta.hpp"
#include "rigid/integrate/splitting.hpp"

using namespace rigid;
using L = long double;

namespace {

template <typename T>
T eps() {
  return std::numeric_limits<T>::epsilon();
}

template <typename I>
constexpr bool is_integrator_everywhere() {
  return Integrator<I, MatrixOrientation<float>> && Integrator<I, MatrixOrientation<double>> &&
         Integrator<I, MatrixOrientation<long double>> && Integrator<I, QuaternionOrientation<float>> &&
         Integrator<I, QuaternionOrientation<double>> && Integrator<I, QuaternionOrientation<long double>>;
}
static_assert(is_integrator_everywhere<ExactFree>());
static_assert(is_integrator_everywhere<ExactFreeKick>());
static_assert(is_integrator_everywhere<Split2>());
static_assert(is_integrator_everywhere<Split4>());
static_assert(ExactFree::name == "exact-free" && ExactFreeKick::name == "exact-free-kick");
static_assert(Split2::name == "split2" && Split4::name == "split4");
static_assert(Split2::order == 2 && Split4::order == 4);

// The 1 x 2 x 3 m, 1 kg box: the tennis racket when spun about its middle (y) axis.
template <typename T>
MassProperties<T> racket() {
  return MassProperties<T>::solid_box(T(1), Vec3<T>(1, 2, 3));
}

// The largest angle between the integrated and the closed-form orientation at every whole
// second up to t_end, stepping with h (which divides 1 s).
template <typename I, typename O>
L worst_angle(const MassProperties<typename O::Scalar>& m, const Vec3<typename O::Scalar>& w_body, typename O::Scalar h,
              int seconds) {
  using T = typename O::Scalar;
  const typename O::Value o0 = O::from_matrix(so3_exp<T>(Vec3<T>(T(0.3), T(-0.2), T(0.5))));
  State<O> s = make_state<O>(m, Vec3<T>(1, 2, 3), o0, Vec3<T>(T(0.5), T(0), T(-1)), w_body);
  const auto exact = TorqueFreeSolution<T>::from_state(m, s);
  const long long per_second = std::llround(T(1) / h);
  const I integrator;
  L worst = 0;
  for (int k = 1; k <= seconds; ++k) {
    integrate_steps(integrator, s, m, T(k - 1), h, per_second, NoForces{});
    // At the time actually integrated to (h is rounded to T).
    worst = std::max(worst, L(so3_angle_between<T>(s.R_wb(), exact.orientation(T(k * per_second) * h))));
  }
  return worst;
}

}  // namespace

TEMPLATE_TEST_CASE("exact-free matches the closed form at every step size far from the separatrix",
                   "[exact-free]", float, double, long double) {
  using T = TestType;
  // The bound is 1e-11 rad in double over 20 s of a body far from the separatrix; in
  // other scalars the same number of ulps: 1e-11 eps_T / eps_double.
  const L tolerance = 1e-11L * L(eps<T>()) / L(eps<double>());
  const Vec3<T> w(T(3), T(0.5), T(0.4));  // circulates about the smallest moment, mc ~ 0.8
  for (T h : {T(1) / T(1000), T(1) / T(100), T(1) / T(10), T(1) / T(2), T(1)}) {
    CAPTURE(h);
    CHECK(worst_angle<ExactFree, MatrixOrientation<T>>(racket<T>(), w, h, 20) <= tolerance);
    CHECK(worst_angle<ExactFree, QuaternionOrientation<T>>(racket<T>(), w, h, 20) <= tolerance);
  }
}

TEMPLATE_TEST_CASE("exact-free matches the closed form on the tennis racket", "[exact-free]", double, long double) {
  using T = TestType;
  // 10 rad/s about the middle axis, 0.02 rad/s about each of the others: mc ~ 1e-5, a flip
  // every ~4 s. Each step's round-off moves the state's distance to the separatrix by a
  // relative ~ eps/mc, which becomes a phase error: the measured worst over the 20 checkpoints
  // is 3e-8 rad in double and 2e-11 in long double (4e-8 in double ulps). The bound
  // is 1e-7 rad in double, scaled by eps for long double. (At 0.01 rad/s the round-off alone
  // reaches 2e-7; float has too few digits for this body to mean anything.)
  const L tolerance = 1e-7L * L(eps<T>()) / L(eps<double>());
  const Vec3<T> w(T(0.02), T(10), T(0.02));
  for (T h : {T(1) / T(1000), T(1) / T(100), T(1) / T(10), T(1)}) {
    CAPTURE(h);
    CHECK(worst_angle<ExactFree, MatrixOrientation<T>>(racket<T>(), w, h, 20) <= tolerance);
    CHECK(worst_angle<ExactFree, QuaternionOrientation<T>>(racket<T>(), w, h, 20) <= tolerance);
  }
}

TEMPLATE_TEST_CASE("exact-free conserves world L exactly and handles the special bodies",
                   "[exact-free]", float, double, long double) {
  using T = TestType;
  // L_world is never written by the free flow: bit-identical after any number of steps.
  const MassProperties<T> m = racket<T>();
  MatrixState<T> s = make_state<MatrixOrientation<T>>(m, Vec3<T>::Zero(), Mat3<T>::Identity(), Vec3<T>::Zero(),
                                                      Vec3<T>(T(0.01), T(10), T(0.01)));
  const Vec3<T> L0 = s.L_world;
  integrate_steps(ExactFree{}, s, m, T(0), T(0.01), 1000, NoForces{});
  CHECK(s.L_world == L0);
  CHECK(orthonormality_error(s.R_wb()) <= 64 * eps<T>());  // projected each step to a few ulps
  // Symmetric, isotropic and non-principal bodies, and a steady middle-axis spin, against
  // the closed form (whose special cases are tested on their own).
  const Mat3<T> Q = so3_exp<T>(Vec3<T>(T(0.4), T(0.1), T(-0.7)));
  const std::vector<MassProperties<T>> bodies{
      MassProperties<T>::solid_cylinder(T(2), T(0.5), T(3)),
      MassProperties<T>::solid_sphere(T(1), T(0.3)),
      MassProperties<T>(T(1), Q * racket<T>().I_body() * Q.transpose()),
  };
  for (const auto& body : bodies) {
    // 200 steps, each composing R (or q) with up to three rotations (V, the flow, V^T; for q
    // each converted from a matrix) and a projection: allowed 32 ulps a step.
    CHECK(worst_angle<ExactFree, MatrixOrientation<T>>(body, Vec3<T>(T(1), T(-2), T(0.5)), T(1) / T(20), 10) <=
          200 * 32 * eps<T>());
    CHECK(worst_angle<ExactFreeKick, QuaternionOrientation<T>>(body, Vec3<T>(T(1), T(-2), T(0.5)), T(1) / T(20), 10) <=
          200 * 32 * eps<T>());
  }
  // A steady spin about the unstable middle axis stays one when it is exact (R = E, so M has
  // exactly two zero components): R(t) = Rot(y, 10 t).
  MatrixState<T> spin = make_state<MatrixOrientation<T>>(m, Vec3<T>::Zero(), Mat3<T>::Identity(), Vec3<T>::Zero(),
                                                         Vec3<T>(0, 10, 0));
  integrate_steps(ExactFree{}, spin, m, T(0), T(1) / T(10), 50, NoForces{});
  const Mat3<T> expected = Eigen::AngleAxis<T>(T(50), Vec3<T>::UnitY()).toRotationMatrix();
  CHECK(so3_angle_between<T>(spin.R_wb(), expected) <= 50 * 16 * eps<T>() * T(50));
}

TEMPLATE_TEST_CASE("exact-free-kick: exact translation under a constant force, torque kicks summed",
                   "[exact-free]", float, double, long double) {
  using T = TestType;
  const MassProperties<T> m = racket<T>();
  ForceSet<MatrixOrientation<T>> loads;
  loads.set_gravity(Vec3<T>(0, 0, T(-9.81))).add_torque(Vec3<T>(T(0.2), T(-0.1), T(0.3)));
  MatrixState<T> s = make_state<MatrixOrientation<T>>(m, Vec3<T>(0, 0, 10), Mat3<T>::Identity(), Vec3<T>(1, 2, 3),
                                                      Vec3<T>(T(0.5), T(1), T(-0.2)));
  const MatrixState<T> s0 = s;
  const T h = T(0.01);
  const int n = 300;
  integrate_steps(ExactFreeKick{}, s, m, T(0), h, n, loads);
  const T t = T(n) * h;
  const Vec3<T> g(0, 0, T(-9.81));
  // x = x0 + v0 t + g t^2 / 2 and L = L0 + tau t: sums of n equal increments, ~ n ulps.
  const Vec3<T> x = s0.x_world + s0.p_world * t + g * (t * t / 2);
  CHECK((s.x_world - x).norm() <= 4 * n * eps<T>() * x.norm());
  CHECK((s.p_world - (s0.p_world + g * t)).norm() <= 4 * n * eps<T>() * (s0.p_world.norm() + 9.81 * t));
  const Vec3<T> Lw = s0.L_world + Vec3<T>(T(0.2), T(-0.1), T(0.3)) * t;
  CHECK((s.L_world - Lw).norm() <= 4 * n * eps<T>() * Lw.norm());
}

TEST_CASE("exact-free-kick is second order with a torque that depends on the orientation", "[exact-free]") {
  using T = double;
  // A constant world force at a body-fixed point: tau = (R r) x f turns with the body.
  // Reference: the library's RK4 in long double at h = 1e-4 (error ~ 1e-16 here).
  const MassProperties<T> m = racket<T>();
  const auto run = [&](auto integrator, auto scalar, auto h, int n) {
    using S = decltype(scalar);
    const MassProperties<S> ms = m.template cast<S>();
    ForceSet<MatrixOrientation<S>> loads;
    loads.set_gravity(Vec3<S>::Zero()).add_force_at_body_point(Vec3<S>(S(0.3), S(0), S(-1)), Vec3<S>(S(0.5), S(0.2), S(0)));
    MatrixState<S> s = make_state<MatrixOrientation<S>>(ms, Vec3<S>::Zero(), Mat3<S>::Identity(), Vec3<S>::Zero(),
                                                        Vec3<S>(S(1), S(2), S(0.5)));
    integrate_steps(integrator, s, ms, S(0), S(h), n, loads);
    return s;
  };
  const MatrixState<L> reference = run(RungeKutta4{}, L(0), 1e-4L, 20000);
  const auto error = [&](T h) {
    const MatrixState<T> s = run(ExactFreeKick{}, T(0), h, int(std::lround(2 / h)));
    return L(so3_angle_between<L>(s.R_wb().cast<L>(), reference.R_wb()));
  };
  const L e1 = error(0.02), e2 = error(0.01);
  CAPTURE(e1, e2);
  CHECK(std::abs(std::log2(e1 / e2) - 2) <= 0.3L);
}

TEMPLATE_TEST_CASE("bad input throws before any change, and a torque is refused by exact-free",
                   "[exact-free]", float, double, long double) {
  using T = TestType;
  const MassProperties<T> m = racket<T>();
  QuaternionState<T> s = make_state<QuaternionOrientation<T>>(m, Vec3<T>::Zero(), Quat<T>::Identity(), Vec3<T>::Zero(),
                                                              Vec3<T>(T(0.5), T(1), T(-0.2)));
  const QuaternionState<T> before = s;
  CHECK_THROWS_AS(ExactFree{}.step(s, m, T(0), T(0), NoForces{}), InvalidArgument);
  CHECK_THROWS_AS(Split2{}.step(s, m, T(0), T(-1), NoForces{}), InvalidArgument);
  CHECK_THROWS_AS(Split4{}.step(s, m, std::numeric_limits<T>::infinity(), T(0.1), NoForces{}), InvalidArgument);
  ForceSet<QuaternionOrientation<T>> torque;
  torque.add_torque(Vec3<T>(0, 0, 1));
  CHECK_THROWS_WITH(ExactFree{}.step(s, m, T(0), T(0.1), torque), Catch::Contains("exact-free-kick"));
  // A force that turns non-finite leaves the state as it was.
  ForceSet<QuaternionOrientation<T>> bad;
  bad.add_callback([](T, const QuaternionState<T>&, ForceAccumulator<T>& acc) {
    acc.add_force(Vec3<T>(std::numeric_limits<T>::quiet_NaN(), 0, 0));
  });
  CHECK_THROWS_AS(ExactFreeKick{}.step(s, m, T(0), T(0.1), bad), NumericalError);
  CHECK_THROWS_AS(Split2{}.step(s, m, T(0), T(0.1), bad), NumericalError);
  CHECK(s == before);
  s.L_world.x() = std::numeric_limits<T>::quiet_NaN();
  CHECK_THROWS_AS(ExactFree{}.step(s, m, T(0), T(0.1), NoForces{}), InvalidArgument);
}
