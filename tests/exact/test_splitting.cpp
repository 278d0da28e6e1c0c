// The splitting integrators split2 and split4: world L conserved to round-off, energy
// without drift, observed orders 2 and 4 against the closed form, and the same orders with
// an orientation-dependent torque.
#include <catch2/catch.hpp>

#include <cmath>

#include "rigid/integrate/runge_kutta.hpp"
#include "run_size.hpp"
#include "rigid/integrate/splitting.hpp"

using namespace rigid;
using L = long double;

namespace {

template <typename T>
T eps() {
  return std::numeric_limits<T>::epsilon();
}

template <typename T>
MassProperties<T> racket() {
  return MassProperties<T>::solid_box(T(1), Vec3<T>(1, 2, 3));
}

template <typename O>
State<O> initial(const MassProperties<typename O::Scalar>& m, const Vec3<typename O::Scalar>& w_body) {
  using T = typename O::Scalar;
  return make_state<O>(m, Vec3<T>(1, 2, 3), O::from_matrix(so3_exp<T>(Vec3<T>(T(0.3), T(-0.2), T(0.5)))),
                       Vec3<T>(T(0.5), T(0), T(-1)), w_body);
}

// Orientation error against the closed form after t_end with step h.
template <typename I, typename O>
L orientation_error(typename O::Scalar h, typename O::Scalar t_end) {
  using T = typename O::Scalar;
  const MassProperties<T> m = racket<T>();
  State<O> s = initial<O>(m, Vec3<T>(T(3), T(0.5), T(0.4)));
  const auto exact = TorqueFreeSolution<T>::from_state(m, s);
  const long long n = std::llround(t_end / h);
  integrate_steps(I{}, s, m, T(0), h, n, NoForces{});
  return L(so3_angle_between<T>(s.R_wb(), exact.orientation(T(n) * h)));
}

}  // namespace

TEMPLATE_TEST_CASE("split2 and split4 conserve world L and |L| and keep energy without drift",
                   "[splitting]", float, double, long double) {
  using T = TestType;
  // The issue: L and |L| to 1e-13 relative over 1e5 steps (double). L_world is never
  // written by the free sub-flows, so it is in fact bit-identical; the other scalars run
  // 1e4 steps, and so does double in an unoptimised build (run_size.hpp). Energy: each sub-flow is a Poisson map, so the energy error oscillates
  // (bounded by ~ h^p) instead of growing: its worst over the second half of the run is
  // no larger than 1.5 times its worst over the first half (plus round-off).
  const long long n = std::is_same_v<T, double> ? testing::scaled(100000LL, 10000LL) : 10000LL;
  CAPTURE(n);
  const T h = T(1) / T(1000);
  const MassProperties<T> m = racket<T>();
  const auto run = [&](auto integrator, auto orientation) {
    using O = decltype(orientation);
    State<O> s = initial<O>(m, Vec3<T>(T(0.02), T(10), T(0.02)));  // the tennis racket
    const Vec3<T> L0 = s.L_world;
    const T E0 = rotational_kinetic_energy(m, s);
    T first = 0, second = 0;
    for (long long i = 0; i < n; ++i) {
      integrator.step(s, m, T(i) * h, h, NoForces{});
      const T dE = std::abs(rotational_kinetic_energy(m, s) - E0) / E0;
      (i < n / 2 ? first : second) = std::max(i < n / 2 ? first : second, dE);
    }
    CAPTURE(decltype(integrator)::name, O::name, first, second);
    CHECK((s.L_world - L0).norm() <= T(1e-13) * L0.norm());
    CHECK(std::abs(s.L_world.norm() - L0.norm()) <= T(1e-13) * L0.norm());
    CHECK(s.L_world == L0);
    CHECK(second <= T(1.5) * first + 64 * eps<T>());
    // The projection keeps R to a few ulps (q: |q|^2 within 8 ulps of 1, i.e. a matrix
    // drift up to 2 sqrt(3) 8 eps): allowed 64 ulps.
    const T drift = O::drift(s.orientation);
    CAPTURE(drift);
    CHECK(drift <= 64 * eps<T>());
  };
  run(Split2{}, MatrixOrientation<T>{});
  run(Split2{}, QuaternionOrientation<T>{});
  run(Split4{}, MatrixOrientation<T>{});
  run(Split4{}, QuaternionOrientation<T>{});
}

TEMPLATE_TEST_CASE("split2 and split4 converge at orders 2 and 4 against the closed form", "[splitting]",
                   double, long double) {
  using T = TestType;
  // Steps chosen so that the errors (1e-6 .. 1e-9 rad over 5 s) are far above round-off
  // and in the asymptotic regime; the observed order log2(e(h)/e(h/2)) must be within 0.3
  // of the design order.
  const auto order = [](L coarse, L fine) { return std::log2(coarse / fine); };
  const T t = T(5);
  {
    const L a = orientation_error<Split2, MatrixOrientation<T>>(T(1) / T(100), t);
    const L b = orientation_error<Split2, MatrixOrientation<T>>(T(1) / T(200), t);
    CAPTURE(a, b);
    CHECK(std::abs(order(a, b) - 2) <= 0.3L);
  }
  {
    const L a = orientation_error<Split4, QuaternionOrientation<T>>(T(1) / T(50), t);
    const L b = orientation_error<Split4, QuaternionOrientation<T>>(T(1) / T(100), t);
    CAPTURE(a, b);
    CHECK(std::abs(order(a, b) - 4) <= 0.3L);
  }
  {
    const L a = orientation_error<Split2, QuaternionOrientation<T>>(T(1) / T(100), t);
    const L b = orientation_error<Split4, MatrixOrientation<T>>(T(1) / T(100), t);
    CHECK(b < a);  // at the same step the fourth-order scheme is the more accurate
  }
}

TEST_CASE("with an orientation-dependent torque the splittings keep their orders", "[splitting]") {
  // A constant world force at a body-fixed point (torque (R r) x f) plus gravity. Reference:
  // the library's RK4 in long double at h = 1e-4 (global error ~ 1e-15 here).
  const auto run = [](auto integrator, auto scalar, auto h, int n) {
    using S = decltype(scalar);
    const MassProperties<S> m = racket<S>();
    ForceSet<QuaternionOrientation<S>> loads;
    loads.add_force_at_body_point(Vec3<S>(S(0.3), S(0), S(-1)), Vec3<S>(S(0.5), S(0.2), S(0)));
    QuaternionState<S> s = initial<QuaternionOrientation<S>>(m, Vec3<S>(S(1), S(2), S(0.5)));
    integrate_steps(integrator, s, m, S(0), S(h), n, loads);
    return s;
  };
  const QuaternionState<L> reference = run(RungeKutta4{}, L(0), 1e-4L, 20000);
  const auto error = [&](auto integrator, double h) {
    const QuaternionState<double> s = run(integrator, 0.0, h, int(std::lround(2 / h)));
    const L angle = so3_angle_between<L>(s.R_wb().cast<L>(), reference.R_wb());
    const L dx = (s.x_world.cast<L>() - reference.x_world).norm();
    return std::max(angle, dx);
  };
  const L a2 = error(Split2{}, 0.02), b2 = error(Split2{}, 0.01);
  const L a4 = error(Split4{}, 0.04), b4 = error(Split4{}, 0.02);
  CAPTURE(a2, b2, a4, b4);
  CHECK(std::abs(std::log2(a2 / b2) - 2) <= 0.3L);
  CHECK(std::abs(std::log2(a4 / b4) - 4) <= 0.3L);
}

TEMPLATE_TEST_CASE("a body with non-principal axes splits like its principal twin", "[splitting]", float,
                   double, long double) {
  using T = TestType;
  // The sub-flows are rotations about the principal axes, so the same body described in axes
  // turned by Q (I_b = Q J Q^T, R_b = R_p Q^T) follows the same motion to round-off.
  const Vec3<T> J(1, 2, 3);
  const Mat3<T> Q = so3_exp<T>(Vec3<T>(T(0.4), T(0.1), T(-0.7)));
  const MassProperties<T> principal = MassProperties<T>::from_principal(T(1), J);
  const MassProperties<T> turned(T(1), Q * Mat3<T>(J.asDiagonal()) * Q.transpose());
  MatrixState<T> p = initial<MatrixOrientation<T>>(principal, Vec3<T>(T(0.4), T(-1), T(0.8)));
  MatrixState<T> b = p;
  b.orientation = p.orientation * Q.transpose();
  const T h = T(1) / T(50);
  integrate_steps(Split4{}, p, principal, T(0), h, 100, NoForces{});
  integrate_steps(Split4{}, b, turned, T(0), h, 100, NoForces{});
  // 100 steps of 15 sub-rotations, and an eigen-decomposition accurate to ~ 16 ulps.
  CHECK(so3_angle_between<T>(p.R_wb() * Q.transpose(), b.R_wb()) <= 100 * 64 * eps<T>());
}
