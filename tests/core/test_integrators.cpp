// The property battery: one definition of each physical check, run over every integrator,
// both orientation representations and float, double and long double. Each check compares
// with a closed-form answer (or, for the asymmetric free body, with an independent
// reference integration cross-checked by its conserved quantities).
#include <catch2/catch.hpp>

#include <cmath>

#include "integrator_list.hpp"

using namespace rigid;
using namespace rigid::testing;

namespace {

// Closed form of the projectile's position error x_n - x(t_n) after n steps of h under
// constant g: explicit Euler sums positions with the old velocity, x_n = v0 t + g h^2 n(n-1)/2,
// an error of -g t h / 2; schemes that move with the new velocity (semi-implicit Euler and
// its gyroscopic variant) sum h^2 n(n+1)/2, +g t h / 2. Every scheme of order >= 2
// integrates the quadratic exactly.
template <typename I> constexpr double projectile_error_coefficient = 0.0;
template <> constexpr double projectile_error_coefficient<ExplicitEuler> = -0.5;
template <> constexpr double projectile_error_coefficient<LieEuler> = -0.5;
template <> constexpr double projectile_error_coefficient<SemiImplicitEuler> = 0.5;
template <> constexpr double projectile_error_coefficient<GyroscopicImplicitEuler> = 0.5;

}  // namespace

TEMPLATE_LIST_TEST_CASE("projectile under gravity: exact for order >= 2, Euler's analytic O(h) error",
                        "[integrate][battery]", AllSetups) {
  INFO(setup_name<TestType>());
  using T = typename TestType::T;
  using O = typename TestType::Orientation;
  const auto m = MassProperties<T>::solid_box(T(2), Vec3<T>(T(1), T(2), T(3)));
  const Vec3<T> x0(T(1), T(-2), T(3)), v0(T(4), T(-1), T(12));
  State<O> s = make_state<O>(m, x0, O::identity(), v0, Vec3<T>::Zero());
  ForceSet<O> gravity;  // default g = (0, 0, -9.81)
  const Vec3<T> g = gravity.gravity();

  const T h = T(1) / T(128);  // a power of two: t_n = n h exactly
  const int n = 256;
  typename TestType::Integrator integrator;
  const T t = integrate_steps(integrator, s, m, T(0), h, n, gravity);

  const Vec3<T> exact = x0 + v0 * t + T(0.5) * g * t * t;
  const Vec3<T> expected = exact + T(projectile_error_coefficient<typename TestType::Integrator>) * g * t * h;
  // Round-off: each of the n steps adds a few ulps of |x| ~ |v0| t.
  const T tolerance = T(8) * T(n) * eps<T>() * (exact.norm() + v0.norm() * t);
  CHECK((s.x_world - expected).norm() <= tolerance);
  CHECK((velocity(m, s) - (v0 + g * t)).norm() <= tolerance);
}

TEMPLATE_LIST_TEST_CASE("constant torque about a principal axis from rest turns by tau t^2 / (2 I)",
                        "[integrate][battery]", PreciseSetups) {
  INFO(setup_name<TestType>());
  using T = typename TestType::T;
  using O = typename TestType::Orientation;
  using I = typename TestType::Integrator;
  const auto m = MassProperties<T>::solid_box(T(3), Vec3<T>(T(1), T(2), T(3)));
  const T I_axis = m.I_body()(1, 1);
  const T tau = T(0.7);
  ForceSet<O> load;
  load.set_gravity(Vec3<T>::Zero()).add_torque(Vec3<T>(T(0), tau, T(0)));
  const T t_end = T(2);

  auto angle_error = [&](int n) {
    State<O> s = make_state<O>(m, Vec3<T>::Zero(), O::identity(), Vec3<T>::Zero(), Vec3<T>::Zero());
    const T h = t_end / T(n);
    integrate_steps(I{}, s, m, T(0), h, n, load);
    const T exact = tau * t_end * t_end / (T(2) * I_axis);
    // The rotation stays about body y = world y; the angle is read from R's x column.
    const Mat3<T> R = s.R_wb();
    REQUIRE(std::abs(R(1, 1) - T(1)) <= T(64) * eps<T>());
    return std::atan2(-R(2, 0), R(0, 0)) - exact;
  };

  const int n = 64;
  const T e1 = angle_error(n), e2 = angle_error(2 * n);
  const T h = t_end / T(n);
  if constexpr (std::is_same_v<I, LieEuler>) {
    // Angle increments h w_k with w_k = tau k h / I: the angle is tau h^2 n(n-1) / (2 I).
    CHECK(std::abs(e1 - (-tau * t_end * h / (T(2) * I_axis))) <= T(1e3) * eps<T>());
  } else if constexpr (std::is_same_v<I, GyroscopicImplicitEuler>) {
    // The torque first updates w, then the body turns by h w_{k+1}: tau h^2 n(n+1) / (2 I).
    CHECK(std::abs(e1 - (tau * t_end * h / (T(2) * I_axis))) <= T(1e3) * eps<T>());
  } else if constexpr (std::is_same_v<I, LieRungeKutta4> || std::is_same_v<I, Split2> ||
                       std::is_same_v<I, Split4>) {
    // On the group the angle obeys theta' = tau t / I, which RK4 integrates exactly; the
    // splittings kick L along the axis by h tau / 2 around an exact free turn at the mid-step
    // rate, the midpoint rule, exact for a rate linear in t.
    CHECK(std::abs(e1) <= T(1e3) * eps<T>());
  } else {
    // Additive schemes: the error falls at least as h^p, p the scheme's order. On this linear
    // problem, R' = (tau t / I) [e_y]x R with commuting coefficients, Kutta's rk3 is observed at
    // order 4, so a higher order is no failure here; the asymmetric free-body test pins the
    // orders exactly.
    const T observed = std::log2(std::abs(e1 / e2));
    INFO("errors " << e1 << " " << e2 << " observed order " << observed);
    CHECK(observed >= T(I::order) - T(0.3));
    // And the error itself is small: (h |w|)^p per radian turned, constant 10, with
    // |w| = tau t / I <= 0.56 rad/s and 0.56 rad turned in all.
    CHECK(std::abs(e1) <= T(10) * std::pow(h * T(0.56), T(I::order)) * T(0.56) + T(1e3) * eps<T>());
  }
}

TEMPLATE_LIST_TEST_CASE("torque-free symmetric body: body-frame w precesses at (I3 - I1) w3 / I1",
                        "[integrate][battery]", PreciseSetups) {
  INFO(setup_name<TestType>());
  using T = typename TestType::T;
  using O = typename TestType::Orientation;
  using I = typename TestType::Integrator;
  // Cylinder: I1 = I2 != I3. Euler's equations give w1' = -Omega w2, w2' = Omega w1, w3
  // constant, Omega = (I3 - I1) w3 / I1, so from w(0) = (a, 0, w3): w = (a cos Ot, a sin Ot, w3).
  const auto m = MassProperties<T>::solid_cylinder(T(2), T(0.5), T(0.3));
  const T I1 = m.I_body()(0, 0), I3 = m.I_body()(2, 2);
  const T a = T(1.5), w3 = T(4);
  const T Omega = (I3 - I1) * w3 / I1;
  const T t_end = T(1);
  const int n = 4000;
  State<O> s = make_state<O>(m, Vec3<T>::Zero(), O::from_matrix(so3_exp<T>(Vec3<T>(T(0.2), T(-0.4), T(0.1)))),
                             Vec3<T>::Zero(), Vec3<T>(a, T(0), w3));
  const Vec3<T> L0 = s.L_world;
  integrate_steps(I{}, s, m, T(0), t_end / T(n), n, NoForces{});
  const Vec3<T> w_exact(a * std::cos(Omega * t_end), a * std::sin(Omega * t_end), w3);
  const T error = (angular_velocity_body(m, s) - w_exact).norm() / w_exact.norm();
  // A global error of order (h |w|)^p per radian turned, with a constant below 10 for this
  // smooth problem (h |w| ~ 1e-3), plus round-off.
  const T h = t_end / T(n);
  const T radians = w_exact.norm() * t_end;
  const T bound = T(10) * radians * std::pow(h * w_exact.norm(), T(I::order)) + T(1e4) * eps<T>();
  INFO("relative error of body w: " << error << " bound " << bound);
  CHECK(error <= bound);
  if constexpr (!std::is_same_v<I, GyroscopicImplicitEuler>) {
    // No torque: every scheme but the gyroscopic one leaves L_world untouched bit for bit.
    CHECK(s.L_world == L0);
  }
}

TEMPLATE_LIST_TEST_CASE("every integrator satisfies the Integrator concept", "[integrate]", AllSetups) {
  INFO(setup_name<TestType>());
  STATIC_REQUIRE(Integrator<typename TestType::Integrator, typename TestType::Orientation>);
}
