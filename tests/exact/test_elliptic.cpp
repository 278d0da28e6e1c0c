// Jacobi elliptic functions and Carlson integrals against identities, derivatives by finite
// differences, published values and asymptotic expansions: nothing here reuses the algorithm
// under test as its own reference.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "rigid/math/elliptic.hpp"

using namespace rigid;

namespace {

template <typename T>
T eps() {
  return std::numeric_limits<T>::epsilon();
}

// Parameters from the circle (m = 0) to within 1e-30 of the separatrix, each with its
// complement given exactly (the pair is what a caller near the separatrix has).
template <typename T>
std::vector<std::pair<T, T>> parameters() {
  std::vector<std::pair<T, T>> out;
  for (long double m : {0.0L, 1e-20L, 1e-3L, 0.3L, 0.5L, 0.9L, 0.999L})
    out.emplace_back(T(m), T(1) - T(m));
  for (long double mc : {1e-6L, 1e-12L, 1e-30L})
    out.emplace_back(T(1) - T(mc), T(mc));  // m rounds to 1 in float/double: that is the point
  return out;
}

// The same parameter in long double: the smaller of m, mc carried over exactly and the
// other one re-formed, so that m + mc == 1 holds in long double too.
template <typename T>
EllipticParameter<long double> in_long_double(T m, T mc) {
  using L = long double;
  return (m <= mc) ? EllipticParameter<L>(L(m), L(1) - L(m)) : EllipticParameter<L>(L(1) - L(mc), L(mc));
}

}  // namespace

TEMPLATE_TEST_CASE("sn^2 + cn^2 = 1 and dn^2 + m sn^2 = 1 everywhere, including near m = 1",
                   "[elliptic]", float, double, long double) {
  using T = TestType;
  for (const auto& [m, mc] : parameters<T>()) {
    const EllipticParameter<T> P(m, mc);
    for (T u : {T(-37.5), T(-3), T(-0.7), T(0), T(0.2), T(1.1), T(2.9), T(8), T(50)}) {
      const JacobiElliptic<T> e = P(u);
      CAPTURE(m, mc, u, e.sn, e.cn, e.dn);
      // Each function is a few ulps off; the sums of squares then are too.
      CHECK(std::abs(e.sn * e.sn + e.cn * e.cn - T(1)) <= 32 * eps<T>());
      // dn^2 + m sn^2 - 1 = dn^2 - (cn^2 + mc sn^2): the form that does not cancel near m = 1,
      // checked relative to dn^2 (which is as small as mc there).
      CHECK(std::abs(e.dn * e.dn - (e.cn * e.cn + mc * e.sn * e.sn)) <= 32 * eps<T>() * e.dn * e.dn);
      CHECK(e.dn > T(0));
    }
  }
}

TEMPLATE_TEST_CASE("known values: K(0) = pi/2, K(1/2), sn(K) = 1, cn(K) = 0, dn(K) = sqrt(mc)",
                   "[elliptic]", float, double, long double) {
  using T = TestType;
  const T pi = std::numbers::pi_v<T>;
  CHECK(std::abs(elliptic_K(T(0), T(1)) - pi / 2) <= 4 * eps<T>());
  // K(1/2) = Gamma(1/4)^2 / (4 sqrt(pi)) (DLMF 19.6.2 with the lemniscate constant).
  const T K_half = T(1.854074677301371918433850347195260046217598823521766905586L);
  CHECK(std::abs(elliptic_K(T(0.5), T(0.5)) - K_half) <= 8 * eps<T>() * K_half);
  // K = R_F(0, mc, 1) (DLMF 19.25.1): Carlson's duplication, an independent algorithm.
  for (const auto& [m, mc] : parameters<T>()) {
    if (mc == T(0)) continue;
    const EllipticParameter<T> P(m, mc);
    CAPTURE(m, mc);
    CHECK(std::abs(P.K() - carlson_rf(T(0), mc, T(1))) <= 16 * eps<T>() * P.K());
    const JacobiElliptic<T> e = P(P.K());
    CHECK(std::abs(e.sn - T(1)) <= 8 * eps<T>());
    CHECK(std::abs(e.cn) <= 8 * eps<T>() * std::sqrt(mc));  // relative to the slope sqrt(mc) at K
    CHECK(std::abs(e.dn - std::sqrt(mc)) <= 16 * eps<T>() * std::sqrt(mc));
    const JacobiElliptic<T> f = P(T(3) * P.K());  // quarter periods: sn(3K) = -1
    CHECK(std::abs(f.sn + T(1)) <= 16 * eps<T>());
  }
  // K near the separatrix: K = ln(4/sqrt(mc)) + O(mc ln mc) (DLMF 19.12.1).
  const T mc = T(1e-30L);
  CHECK(std::abs(elliptic_K(T(1) - mc, mc) - std::log(T(4) / std::sqrt(mc))) <= T(1e-25L) + 8 * eps<T>() * T(36));
}

TEMPLATE_TEST_CASE("m = 0 gives sin, cos, 1 and m = 1 gives tanh, sech, sech", "[elliptic]", float,
                   double, long double) {
  using T = TestType;
  for (T u : {T(-4), T(-0.5), T(0.1), T(1.5), T(3), T(10)}) {
    const JacobiElliptic<T> a = jacobi_sn_cn_dn(u, T(0), T(1));
    CHECK(std::abs(a.sn - std::sin(u)) <= 16 * eps<T>() * std::max(T(1), std::abs(u)));
    CHECK(std::abs(a.cn - std::cos(u)) <= 16 * eps<T>() * std::max(T(1), std::abs(u)));
    CHECK(a.dn == T(1));
    const JacobiElliptic<T> b = jacobi_sn_cn_dn(u, T(1), T(0));
    CHECK(std::abs(b.sn - std::tanh(u)) <= 4 * eps<T>());
    CHECK(std::abs(b.cn - T(1) / std::cosh(u)) <= 4 * eps<T>() / std::cosh(u));
  }
}

TEMPLATE_TEST_CASE("asymptotic expansions near m = 0 and m = 1 (DLMF 22.10)", "[elliptic]", double,
                   long double) {
  using T = TestType;
  // Near m = 1, with mc = k'^2 (DLMF 22.10.4-22.10.6):
  //   sn = tanh z + mc/4 (sinh z cosh z - z) sech^2 z
  //   cn = sech z - mc/4 (sinh z cosh z - z) tanh z sech z
  //   dn = sech z + mc/4 (sinh z cosh z + z) tanh z sech z,   all + O(mc^2).
  const T mc = T(1e-13L);
  for (T z : {T(0.3), T(2), T(6)}) {
    const T sech = T(1) / std::cosh(z), th = std::tanh(z), sc = std::sinh(z) * std::cosh(z);
    const JacobiElliptic<T> e = jacobi_sn_cn_dn(z, T(1) - mc, mc);
    // O(mc^2 sinh^2 z) ~ 1e-26 e^{2z} / 16 bounds the truncation.
    const T trunc = mc * mc * std::exp(T(2) * z);
    CAPTURE(z);
    CHECK(std::abs(e.sn - (th + mc / 4 * (sc - z) * sech * sech)) <= 16 * eps<T>() + trunc);
    // sech z has relative condition number z tanh z in its argument: its relative error is
    // allowed to grow with z like that.
    CHECK(std::abs(e.cn - (sech - mc / 4 * (sc - z) * th * sech)) <= 16 * eps<T>() * sech * (1 + z) + trunc);
    CHECK(std::abs(e.dn - (sech + mc / 4 * (sc + z) * th * sech)) <= 16 * eps<T>() * sech * (1 + z) + trunc);
  }
  // Near m = 0 (DLMF 22.10.1-22.10.3): sn = sin z - m/4 (z - sin z cos z) cos z + O(m^2),
  // cn = cos z + m/4 (z - sin z cos z) sin z, dn = 1 - m/2 sin^2 z.
  const T m = T(1e-9L);
  for (T z : {T(0.3), T(1.2), T(2.5)}) {
    const T s = std::sin(z), c = std::cos(z);
    const JacobiElliptic<T> e = jacobi_sn_cn_dn(z, m, T(1) - m);
    CHECK(std::abs(e.sn - (s - m / 4 * (z - s * c) * c)) <= 16 * eps<T>() + 10 * m * m);
    CHECK(std::abs(e.cn - (c + m / 4 * (z - s * c) * s)) <= 16 * eps<T>() + 10 * m * m);
    CHECK(std::abs(e.dn - (T(1) - m / 2 * s * s)) <= 16 * eps<T>() + 10 * m * m);
  }
}

TEMPLATE_TEST_CASE("the derivatives are sn' = cn dn, cn' = -sn dn, dn' = -m sn cn (finite differences)",
                   "[elliptic]", float, double, long double) {
  using T = TestType;
  using L = long double;
  // The derivatives are taken in long double by central differences with step 1e-5 (error
  // h^2/6 |f'''| ~ 1e-11 for these bounded functions, round-off eps/h ~ 1e-14), and
  // compared with the identities evaluated in T: a wrong Landen step fails by O(1).
  for (const auto& [m, mc] : parameters<T>()) {
    const EllipticParameter<L> P = in_long_double(m, mc);
    const EllipticParameter<T> Q(m, mc);
    for (L u : {-2.3L, 0.4L, 1.7L, 9.1L}) {
      const L h = 1e-5L;
      const JacobiElliptic<L> p = P(u + h), q = P(u - h);
      const JacobiElliptic<T> e = Q(T(u));
      const T tol = T(1e-9L) + T(64) * eps<T>() * T(std::max(L(1), std::abs(u)));
      CAPTURE(m, mc, u);
      CHECK(std::abs(T((p.sn - q.sn) / (2 * h)) - e.cn * e.dn) <= tol);
      CHECK(std::abs(T((p.cn - q.cn) / (2 * h)) + e.sn * e.dn) <= tol);
      CHECK(std::abs(T((p.dn - q.dn) / (2 * h)) + m * e.sn * e.cn) <= tol);
    }
  }
}

TEMPLATE_TEST_CASE("Carlson integrals: published values and symmetric cases", "[elliptic]", float,
                   double, long double) {
  using T = TestType;
  // Carlson 1995, Numer. Algorithms 10, the test values of §3.
  const auto rel = [](T a, long double b) { return std::abs(a - T(b)) / T(std::abs(b)); };
  CHECK(rel(carlson_rf(T(1), T(2), T(0)), 1.3110287771460599052L) <= 8 * eps<T>());
  CHECK(rel(carlson_rf(T(2), T(3), T(4)), 0.58408284167715170669L) <= 8 * eps<T>());
  CHECK(rel(carlson_rc(T(0), T(0.25)), std::numbers::pi_v<long double>) <= 4 * eps<T>());
  CHECK(rel(carlson_rc(T(2.25), T(2)), std::numbers::ln2_v<long double>) <= 8 * eps<T>());
  CHECK(rel(carlson_rj(T(0), T(1), T(2), T(3)), 0.77688623778582332014L) <= 16 * eps<T>());
  CHECK(rel(carlson_rj(T(2), T(3), T(4), T(5)), 0.14297579667156753833L) <= 16 * eps<T>());
  // Homogeneity and the diagonal: R_F(x,x,x) = x^{-1/2}, R_J(x,x,x,x) = x^{-3/2}.
  CHECK(rel(carlson_rf(T(3), T(3), T(3)), 1.0L / std::sqrt(3.0L)) <= 4 * eps<T>());
  CHECK(rel(carlson_rj(T(3), T(3), T(3), T(3)), 1.0L / (3.0L * std::sqrt(3.0L))) <= 8 * eps<T>());
  CHECK(rel(carlson_rf(T(4), T(8), T(12)), 0.5L * (long double)carlson_rf(T(1), T(2), T(3))) <= 8 * eps<T>());
  CHECK_THROWS_AS(carlson_rf(T(0), T(0), T(1)), InvalidArgument);
  CHECK_THROWS_AS(carlson_rj(T(1), T(1), T(1), T(0)), InvalidArgument);
  CHECK_THROWS_AS(carlson_rc(T(-1), T(1)), InvalidArgument);
}

TEMPLATE_TEST_CASE("s^3 R_J(c^2, d^2, 1, 1 + n s^2) / 3 integrates sn^2 / (1 + n sn^2) (quadrature)",
                   "[elliptic]", double, long double) {
  using T = TestType;
  using L = long double;
  // The torque-free orientation needs Psi(u) = integral_0^u sn^2/(1 + n sn^2) for |u| <= K
  // (DLMF 19.25.14 with c = csc^2 am u, scaled by sn^2). Reference: composite Simpson in
  // long double over 4000 panels of sn from the Landen ladder (whose derivative identities
  // are checked above), error ~ (u/4000)^4 |f''''| / 180 < 1e-16.
  for (const auto& [m, mc] : parameters<T>()) {
    if (mc == T(0)) continue;
    const EllipticParameter<L> P = in_long_double(m, mc);
    for (T n : {T(0.5), T(3), T(40)}) {
      const L u = 0.9L * P.K();
      const int panels = 4000;
      const L du = u / panels;
      L sum = 0;
      for (int i = 0; i <= panels; ++i) {
        const L s = P(i * du).sn;
        const L f = s * s / (1 + L(n) * s * s);
        sum += f * ((i == 0 || i == panels) ? 1 : (i % 2 ? 4 : 2));
      }
      const L reference = sum * du / 3;
      const JacobiElliptic<T> e = EllipticParameter<T>(m, mc)(T(u));
      const T value = e.sn * e.sn * e.sn * carlson_rj(e.cn * e.cn, e.dn * e.dn, T(1), T(1) + n * e.sn * e.sn) / 3;
      CAPTURE(m, mc, n, reference);
      CHECK(std::abs(value - T(reference)) <= T(1e-14L) * std::max(L(1), reference) + 64 * eps<T>());
    }
  }
}

TEMPLATE_TEST_CASE("elliptic_F inverts the amplitude, also near the separatrix", "[elliptic]", float,
                   double, long double) {
  using T = TestType;
  for (const auto& [m, mc] : parameters<T>()) {
    if (mc == T(0)) continue;
    const EllipticParameter<T> P(m, mc);
    for (T u : {T(-1.3), T(0.25), T(0.9) * P.K(), T(1.7) * P.K(), T(4.4) * P.K()}) {
      const JacobiElliptic<T> e = P(u);
      // am(u) = atan2(sn, cn) + 2 pi j: continuous, with am(2K j) = j pi.
      const T pi = std::numbers::pi_v<T>;
      const T j = std::round(u / (T(4) * P.K()));
      const T am = std::atan2(e.sn, e.cn) + T(2) * pi * j;
      CAPTURE(m, mc, u);
      // dF/dphi = 1/dn is at most 1/sqrt(mc): the error in am from sn, cn is amplified by it.
      CHECK(std::abs(elliptic_F(am, m, mc) - u) <= 64 * eps<T>() * std::max(T(1), std::abs(u)) / e.dn);
    }
  }
  CHECK_THROWS_AS(elliptic_F(T(1), T(-0.1), T(1.1)), InvalidArgument);
  CHECK_THROWS_AS(EllipticParameter<T>(T(0.5), T(0.6)), InvalidArgument);
  CHECK_THROWS_AS(jacobi_sn_cn_dn(std::numeric_limits<T>::quiet_NaN(), T(0.5), T(0.5)), InvalidArgument);
  CHECK_THROWS_AS(jacobi_sn_cn_dn(std::numeric_limits<T>::max(), T(0.5), T(0.5)), InvalidArgument);
}
