// The closed-form torque-free motion, checked independently of itself: it must satisfy
// Euler's equations and the kinematics (finite-difference residuals in long double), conserve
// |M|, the energy and world L, agree with a long double Runge-Kutta 4 integration at a tiny
// step (written out here, not the library's), and reduce to the elementary motions in the
// special cases.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "rigid/integrate/torque_free_solution.hpp"

using namespace rigid;
using L = long double;

namespace {

template <typename T>
T eps() {
  return std::numeric_limits<T>::epsilon();
}

struct Case {
  const char* name;
  Vec3<L> moments;
  Vec3<L> w_body;
};

// Bodies and spins covering every branch of torque_free_flow.
std::vector<Case> cases() {
  return {
      {"circulating about the largest moment", {1, 2, 3}, {0.2L, 0.4L, 1.5L}},
      {"circulating about the smallest moment", {1, 2, 3}, {3, 0.5L, 0.4L}},
      {"axes in a permuted order", {3, 1, 2}, {0.1L, 0.5L, -1.3L}},
      // 1 x 2 x 3 m box, 1 kg, 10 rad/s about the middle axis, slightly off it.
      {"tennis racket", {13 / 12.L, 10 / 12.L, 5 / 12.L}, {0.01L, 10, 0.01L}},
      {"near the separatrix, other side", {13 / 12.L, 10 / 12.L, 5 / 12.L}, {-0.02L, -10, 0.005L}},
      {"symmetric top", {1, 1, 3}, {1, 0.5L, -0.3L}},
      {"prolate symmetric", {2, 2, 0.5L}, {0.7L, -0.2L, 2}},
      {"nearly symmetric", {1, 1 + 1e-9L, 3}, {1, 0.5L, -0.3L}},
      {"isotropic", {2, 2, 2}, {1, -2, 0.5L}},
      // I = (1, 2.5, 4): r = s = 1/2, and M3 = 2 M1 puts M exactly (in floating point too)
      // on the separatrix, mc = 0: sn = tanh, cn = dn = sech, both signs of M1.
      {"exactly on the separatrix", {1, 2.5L, 4}, {1, 0.3L, 0.5L}},
      {"exactly on the separatrix, cn < 0", {1, 2.5L, 4}, {-1, 0.3L, 0.5L}},
      {"spin about the middle axis", {1, 2, 3}, {0, 2, 0}},
      {"spin about an extreme axis", {1, 2, 3}, {0, 0, -2}},
      {"nearly an axis spin", {1, 2, 3}, {1e-9L, 0, 2}},
  };
}

const Mat3<L> R0 = so3_exp<L>(Vec3<L>(0.3L, -0.2L, 0.5L));

}  // namespace

TEST_CASE("the closed form satisfies Euler's equations and dR/dt = R [Omega]x", "[torque-free]") {
  // Five-point central differences in long double, step 1e-4 s: truncation h^4/30 |f^(5)|
  // ~ 3e-18 |Omega|^5 |M|, round-off ~ eps/h ~ 1e-15 |M|. Residuals are relative to the
  // size of the derivative, |M| |Omega|, and must be below 1e-11: a wrong amplitude, rate or
  // precession sign fails by O(1).
  for (const Case& c : cases()) {
    const TorqueFreeSolution<L> sol(c.moments, c.w_body, R0);
    const L h = 1e-4L;
    for (L t : {0.0L, 0.37L, 1.3L, 4.1L, 9.7L, 20.0L}) {
      // Returns a concrete matrix: an Eigen expression would outlive its temporaries.
      const auto d = [&](auto f) -> decltype(f(t)) {
        return (8 * (f(t + h) - f(t - h)) - (f(t + 2 * h) - f(t - 2 * h))) / (12 * h);
      };
      const Vec3<L> M = sol.angular_momentum_body(t);
      const Vec3<L> Omega = sol.angular_velocity_body(t);
      const Vec3<L> dM = d([&](L tt) -> Vec3<L> { return sol.angular_momentum_body(tt); });
      const Mat3<L> dR = d([&](L tt) -> Mat3<L> { return sol.orientation(tt); });
      const L scale = M.norm() * std::max(L(1e-3), Omega.norm());
      CAPTURE(c.name, t);
      CHECK((dM - M.cross(Omega)).norm() <= 1e-11L * scale);
      CHECK((dR - sol.orientation(t) * skew(Omega)).norm() <= 1e-11L * std::max(L(1e-3), Omega.norm()));
    }
  }
}

TEMPLATE_TEST_CASE("the closed form conserves |M|, energy and world L, and stays on SO(3)",
                   "[torque-free]", float, double, long double) {
  using T = TestType;
  for (const Case& c : cases()) {
    const TorqueFreeSolution<T> sol(c.moments.cast<T>(), c.w_body.cast<T>(), R0.cast<T>());
    const Vec3<T> Lw = sol.angular_momentum_world();
    for (T t : {T(0.5), T(3), T(20), T(1000)}) {
      const TorqueFreeFlow<T> f = sol.flow(t);
      const Mat3<T> R = sol.orientation(t);
      const T w = sol.angular_velocity_body(T(0)).norm();
      CAPTURE(c.name, t);
      // A handful of roundings in amplitudes, Landen ladder and rotations: 64 ulps.
      CHECK(std::abs(f.M.norm() - Lw.norm()) <= 64 * eps<T>() * Lw.norm());
      CHECK(std::abs(T(0.5) * f.M.dot(f.M.cwiseQuotient(sol.principal_moments())) - sol.energy()) <=
            64 * eps<T>() * sol.energy());
      CHECK(orthonormality_error(R) <= 64 * eps<T>());
      // R M = L: the phase of R and of M carry independent round-off ~ eps |Omega| t.
      CHECK((R * f.M - Lw).norm() <= 64 * eps<T>() * Lw.norm() * (1 + w * t));
    }
  }
}

TEMPLATE_TEST_CASE("the closed form in each scalar agrees with the long double one", "[torque-free]",
                   float, double, long double) {
  using T = TestType;
  // Far from the separatrix the evaluation is well conditioned: the orientation at time t
  // carries a phase error ~ eps |Omega| t, allowed 256 eps (1 + |Omega| t). Near it the
  // inputs themselves (rounded to T) sit at a different distance from the separatrix, a
  // relative change of eps / mc in mc; that is the conditioning of the problem, not of the
  // formula, so those cases are left to the long double checks above.
  for (const Case& c : cases()) {
    if (std::string_view(c.name).find("racket") != std::string_view::npos ||
        std::string_view(c.name).find("separatrix") != std::string_view::npos ||
        std::string_view(c.name).find("middle") != std::string_view::npos)
      continue;
    const Vec3<T> J = c.moments.cast<T>(), w = c.w_body.cast<T>();
    const TorqueFreeSolution<T> sol(J, w, R0.cast<T>());
    // R0 rounded to T is a rotation only to T's precision: re-orthonormalised in long double
    // it moves by ~ eps_T, within the tolerance below.
    Mat3<L> R0_T = R0.cast<T>().template cast<L>();
    orthonormalize(R0_T);
    const TorqueFreeSolution<L> ref(J.template cast<L>(), w.template cast<L>(), R0_T);
    for (T t : {T(0.5), T(3), T(20)}) {
      const L angle = so3_angle_between<L>(sol.orientation(t).template cast<L>(), ref.orientation(L(t)));
      const L dw = (sol.angular_velocity_body(t).template cast<L>() - ref.angular_velocity_body(L(t))).norm();
      const L scale = L(256 * eps<T>()) * (1 + L(w.norm()) * L(t));
      CAPTURE(c.name, t);
      CHECK(angle <= scale);
      CHECK(dw <= scale * L(w.norm()));
    }
  }
}

namespace {

// Long double RK4 on the body-frame equations M' = M x J^-1 M, R' = R [J^-1 M]x: a reference
// that shares no code with the closed form.
struct RigidRk4 {
  Vec3<L> J;
  Vec3<L> M;
  Mat3<L> R;
  void step(L h) {
    const auto f = [&](const Vec3<L>& m, const Mat3<L>& r, Vec3<L>& dm, Mat3<L>& dr) {
      const Vec3<L> w = m.cwiseQuotient(J);
      dm = m.cross(w);
      dr = r * skew(w);
    };
    Vec3<L> k1m, k2m, k3m, k4m;
    Mat3<L> k1r, k2r, k3r, k4r;
    f(M, R, k1m, k1r);
    f(M + h / 2 * k1m, R + h / 2 * k1r, k2m, k2r);
    f(M + h / 2 * k2m, R + h / 2 * k2r, k3m, k3r);
    f(M + h * k3m, R + h * k3r, k4m, k4r);
    M += h / 6 * (k1m + 2 * k2m + 2 * k3m + k4m);
    R += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
  }
};

}  // namespace

TEST_CASE("the closed form agrees with a long double RK4 at a tiny step", "[torque-free]") {
  // RK4's global error is ~ t (|Omega| h)^4 / 100 (times the flip's amplification on the
  // racket); the steps below keep it below 1e-11 far from the separatrix and 1e-9 on the
  // racket, far below any error the closed form could have and hide.
  struct Run {
    Case c;
    L h, t_end, tolerance;
  };
  const std::vector<Run> runs{
      {cases()[0], 1e-3L, 10, 1e-11L},
      {cases()[1], 5e-4L, 10, 1e-11L},  // |Omega| = 3: a smaller step for the same RK4 error
      {cases()[3], 2e-4L, 20, 1e-9L},
  };
  for (const Run& run : runs) {
    const TorqueFreeSolution<L> sol(run.c.moments, run.c.w_body, R0);
    RigidRk4 rk{run.c.moments, run.c.moments.cwiseProduct(run.c.w_body), R0};
    const long long n = std::llround(run.t_end / run.h);
    L worst = 0;
    for (long long i = 1; i <= n; ++i) {
      rk.step(run.h);
      if (i % std::llround(1 / run.h) == 0) {  // every second
        const L t = L(i) * run.h;
        worst = std::max(worst, (rk.R - sol.orientation(t)).norm());
        worst = std::max(worst, (rk.M - sol.angular_momentum_body(t)).norm() / rk.M.norm());
      }
    }
    CAPTURE(run.c.name, worst);
    CHECK(worst <= run.tolerance);
  }
}

TEMPLATE_TEST_CASE("special cases are the elementary motions", "[torque-free]", float, double, long double) {
  using T = TestType;
  const T tol = 64 * eps<T>();
  // Steady spin about a principal axis, the unstable middle one included: R(t) = R0 Rot(axis, w t).
  for (int axis = 0; axis < 3; ++axis) {
    Vec3<T> w = Vec3<T>::Zero();
    w[axis] = T(-3);
    const TorqueFreeSolution<T> sol(Vec3<T>(1, 2, 3), w);
    const T t = T(2.5);
    Vec3<T> e = Vec3<T>::Zero();
    e[axis] = T(1);
    const Mat3<T> expected = Eigen::AngleAxis<T>(T(-3) * t, e).toRotationMatrix();
    CHECK((sol.orientation(t) - expected).norm() <= tol * T(10));
    CHECK(sol.angular_velocity_body(t) == w);
  }
  // Symmetric top (LL §33): with I1 = I2 = I_t, Euler's equations read
  // I_t Omega1' = (I_t - I_c) Omega2 Omega3, I_t Omega2' = (I_c - I_t) Omega3 Omega1, Omega3
  // constant: the transverse part turns about e3 at nu = (I_c - I_t) Omega3 / I_t.
  const T It = T(1), Ic = T(3);
  const Vec3<T> w0(T(1), T(0.5), T(-0.3));
  const TorqueFreeSolution<T> sol(Vec3<T>(It, It, Ic), w0);
  const T nu = (Ic - It) * w0.z() / It;
  for (T t : {T(0.4), T(7)}) {
    const Vec3<T> expected = Eigen::AngleAxis<T>(nu * t, Vec3<T>::UnitZ()) * w0;
    CHECK((sol.angular_velocity_body(t) - expected).norm() <= tol * (1 + std::abs(nu) * t) * w0.norm());
  }
  // Isotropic: rotation about the fixed axis w at |w|.
  const TorqueFreeSolution<T> ball(Vec3<T>(2, 2, 2), w0);
  const Mat3<T> expected = Eigen::AngleAxis<T>(w0.norm() * T(3), w0.normalized()).toRotationMatrix();
  CHECK((ball.orientation(T(3)) - expected).norm() <= tol * 4);
  // Bad input.
  CHECK_THROWS_AS(TorqueFreeSolution<T>(Vec3<T>(1, -2, 3), w0), InvalidArgument);
  CHECK_THROWS_AS(TorqueFreeSolution<T>(Vec3<T>(1, 2, 3), Vec3<T>(1, std::numeric_limits<T>::quiet_NaN(), 0)),
                  InvalidArgument);
}

TEMPLATE_TEST_CASE("a body with non-principal axes moves like its principal twin", "[torque-free]",
                   float, double, long double) {
  using T = TestType;
  // I_body = Q diag(J) Q^T: the same body described in axes turned by Q. Its orientation
  // is the twin's times Q^T (R_b = R_p Q^T), with the same world L.
  const Vec3<T> J(1, 2, 3);
  const Mat3<T> Q = so3_exp<T>(Vec3<T>(T(0.4), T(0.1), T(-0.7)));
  const MassProperties<T> turned(T(1), Q * Mat3<T>(J.asDiagonal()) * Q.transpose());
  const MassProperties<T> principal = MassProperties<T>::from_principal(T(1), J);
  MatrixState<T> s_p;
  s_p.orientation = R0.cast<T>();
  s_p.L_world = Vec3<T>(T(0.3), T(-1.1), T(2));
  MatrixState<T> s_b = s_p;
  s_b.orientation = s_p.orientation * Q.transpose();
  const auto a = TorqueFreeSolution<T>::from_state(principal, s_p);
  const auto b = TorqueFreeSolution<T>::from_state(turned, s_b);
  for (T t : {T(0.3), T(5)}) {
    // The eigen-decomposition of the turned I is accurate to ~ 16 eps; its axes may come out
    // in another order or sign, which the flow must not care about.
    CHECK(so3_angle_between<T>(a.orientation(t) * Q.transpose(), b.orientation(t)) <= 512 * eps<T>() * (1 + 3 * t));
  }
}
