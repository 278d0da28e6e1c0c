#pragma once
/// @file
/// Jacobi elliptic functions sn, cn, dn, the complete integral K, the incomplete integral F,
/// and Carlson's symmetric integrals R_F, R_J, R_C, for real parameter 0 <= m <= 1.
///
/// Near the separatrix of a free rigid body the parameter m approaches 1, where 1 - m formed
/// in floating point has lost every digit it had. So every entry point takes both m and its
/// complement mc = 1 - m, computed by the caller from quantities that do not cancel, and the
/// algorithms below only ever use mc where 1 - m would appear.
///
/// Jacobi functions: the descending Landen (Gauss) transformation, i.e. the arithmetic-
/// geometric mean of 1 and sqrt(mc) (DLMF 22.7(i), 22.20(ii); Abramowitz and Stegun 16.4,
/// 16.12), with the back substitution written as ratios of sums of positive terms so that
/// nothing cancels as m -> 1 (see sncndn_reduced). Carlson's integrals by the duplication
/// theorem (Carlson 1995, "Numerical computation of real or complex elliptic integrals",
/// Numer. Algorithms 10; DLMF 19.36(i)).

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "rigid/error.hpp"
#include "rigid/math/types.hpp"

namespace rigid {

/// The three Jacobi elliptic functions at one argument u, for one parameter m.
template <Scalar T>
struct JacobiElliptic {
  T sn{};  ///< sn(u | m)
  T cn{};  ///< cn(u | m)
  T dn{};  ///< dn(u | m)
};

namespace detail {

template <Scalar T>
void require_parameter(T m, T mc) {
  const T eps = std::numeric_limits<T>::epsilon();
  if (!std::isfinite(m) || !std::isfinite(mc) || m < T(0) || mc < T(0) ||
      std::abs((m + mc) - T(1)) > T(8) * eps)
    throw InvalidArgument(concat("elliptic parameter needs 0 <= m <= 1 and mc = 1 - m, got m = ",
                                 m, ", mc = ", mc));
}

}  // namespace detail

/// The parameter m (= k^2) with its complement, and the AGM ladder of the descending Landen
/// transformation computed once, so that many evaluations at the same m (a trajectory) share it.
template <Scalar T>
class EllipticParameter {
 public:
  /// Throws InvalidArgument unless m, mc are finite, in [0, 1], and m + mc == 1 to 8 ulps.
  EllipticParameter(T m, T mc) : m_(m), mc_(mc) {
    detail::require_parameter(m, mc);
    if (mc == T(0)) {  // K = infinity: sn = tanh, cn = dn = sech (DLMF 22.5.5)
      K_ = std::numeric_limits<T>::infinity();
      return;
    }
    // AGM of a0 = 1, b0 = sqrt(mc), with c0 = sqrt(m); c_j = (a_{j-1} - b_{j-1}) / 2 is
    // formed as c_{j-1}^2 / (4 a_j) (from a^2 - b^2 = c^2), which does not cancel once a ~ b.
    // Level j is the Landen-transformed modulus k_j = c_j / a_j, and 1 - k_j = b_{j-1} / a_j
    // is kept separately: near m = 1 the first few k_j are all close to 1.
    T a = T(1), b = std::sqrt(mc), c = std::sqrt(m);
    static const T stop = std::sqrt(std::numeric_limits<T>::epsilon()) / T(4);
    levels_ = 0;
    while (c / a > stop) {  // sn at the bottom level is sin with an error of order k_N^2 / 4
      RIGID_CHECK(levels_ < max_levels, "AGM did not converge for m = ", m, ", mc = ", mc);
      const T a1 = (a + b) / T(2);
      const T c1 = c * c / (T(4) * a1);
      const T b1 = std::sqrt(a * b);
      k_[levels_] = c1 / a1;
      one_minus_k_[levels_] = b / a1;
      ++levels_;
      a = a1;
      b = b1;
      c = c1;
    }
    a_final_ = a;
    // K = pi / (2 AGM(1, sqrt(mc))) (DLMF 19.8.5); the AGM has converged to within c_N^2/a_N.
    K_ = std::numbers::pi_v<T> / (T(2) * a);
  }

  /// The parameter m in [0, 1].
  [[nodiscard]] T m() const { return m_; }
  /// The complementary parameter 1 - m, kept separately for its precision near m = 1.
  [[nodiscard]] T mc() const { return mc_; }
  /// The complete elliptic integral of the first kind, K(m); infinity for m = 1.
  [[nodiscard]] T K() const { return K_; }

  /// sn, cn, dn at any real u. The functions have period 4K (sn, cn) and 2K (dn), and
  /// sn(u + 2K) = -sn(u), cn(u + 2K) = -cn(u) (DLMF 22.4.3), so u is reduced to r in [-K, K].
  [[nodiscard]] JacobiElliptic<T> operator()(T u) const {
    if (mc_ == T(0)) return separatrix(u);
    const long long j = half_periods(u);
    JacobiElliptic<T> e = reduced(u - T(2) * T(j) * K_);
    if (j % 2 != 0) {
      e.sn = -e.sn;
      e.cn = -e.cn;
    }
    return e;
  }

  /// The number j of whole half periods 2K nearest to u, so that u - 2 K j lies in [-K, K].
  [[nodiscard]] long long half_periods(T u) const {
    if (mc_ == T(0)) return 0;
    const T j = std::round(u / (T(2) * K_));
    // Beyond 2^62 half periods the reduced argument has no correct digit left anyway.
    if (!(std::abs(j) < T(4.6e18)))
      throw InvalidArgument(detail::concat("Jacobi elliptic functions: argument u = ", u,
                                           " is too large to reduce modulo 2K = ", T(2) * K_));
    return static_cast<long long>(j);
  }

  /// sn, cn, dn for |r| <= K (r slightly beyond K by round-off is fine).
  [[nodiscard]] JacobiElliptic<T> reduced(T r) const {
    if (mc_ == T(0)) return separatrix(r);
    // Bottom of the ladder: k_N is negligible, sn = sin w, cn = cos w with w = r a_N
    // (the product of the Landen factors 1 + k_j is 1 / a_N). Near |w| = pi/2, where cn is
    // small, cos w would have only an absolute accuracy; cos w = sin(pi/2 - |w|) and
    // pi/2 - |w| = (K - |r|) a_N keeps cn relatively accurate right down to its zero at K.
    const T w = r * a_final_;
    T sn = std::sin(w);
    T cn = (std::abs(w) > std::numbers::pi_v<T> / T(4)) ? std::sin((K_ - std::abs(r)) * a_final_)
                                                         : std::cos(w);
    // dn at the bottom: sqrt(1 - k_N^2 sn^2), with k_N^2 = m itself when the ladder is empty.
    const T kk = (levels_ > 0) ? k_[levels_ - 1] * k_[levels_ - 1] : m_;
    T dn = std::sqrt(T(1) - kk * sn * sn);
    // Up the ladder, from modulus k_j to k_{j-1} (DLMF 22.7.1-22.7.3, descending Landen):
    //   sn = (1 + k) sn_j / (1 + k sn_j^2)
    //   cn = cn_j dn_j / (1 + k sn_j^2)
    //   dn = (dn_j^2 - (1 - k)) / ((1 + k) - dn_j^2)
    // with k = k_j. The dn formula cancels as m -> 1; with dn_j^2 = 1 - k^2 sn_j^2 its
    // numerator is k (1 - k + k cn_j^2) and its denominator k (1 + k sn_j^2), so
    //   dn = (1 - k sn_j^2) / (1 + k sn_j^2) = ((1 - k) + k cn_j^2) / (1 + k sn_j^2).
    // The first form is used while k sn_j^2 <= k/2 (no cancellation, and it keeps dn(0) = 1
    // exactly); past that the second, a ratio of positive sums with 1 - k taken from the AGM
    // (b_{j-1} / a_j), which does not cancel as m -> 1 and sn -> 1. The sn recursion is
    // stable (it damps relative errors); cn and dn inherit the argument's own conditioning.
    for (int j = levels_ - 1; j >= 0; --j) {
      const T k = k_[j];
      const T s2 = sn * sn, c2 = cn * cn;
      const T inv = T(1) / (T(1) + k * s2);
      const T sn_up = (T(1) + k) * sn * inv;
      const T cn_up = cn * dn * inv;
      const T dn_up = ((s2 <= c2) ? T(1) - k * s2 : one_minus_k_[j] + k * c2) * inv;
      sn = sn_up;
      cn = cn_up;
      dn = dn_up;
    }
    return {sn, cn, dn};
  }

 private:
  static constexpr int max_levels = 40;

  static JacobiElliptic<T> separatrix(T u) {
    const T sech = T(1) / std::cosh(u);
    return {std::tanh(u), sech, sech};
  }

  T m_, mc_;
  T K_{};
  T a_final_ = T(1);
  int levels_ = 0;
  std::array<T, max_levels> k_{};
  std::array<T, max_levels> one_minus_k_{};
};

/// sn(u|m), cn(u|m), dn(u|m) with mc = 1 - m supplied by the caller.
template <Scalar T>
[[nodiscard]] JacobiElliptic<T> jacobi_sn_cn_dn(T u, T m, T mc) {
  if (!std::isfinite(u)) throw InvalidArgument(detail::concat("jacobi_sn_cn_dn: u must be finite, got ", u));
  return EllipticParameter<T>(m, mc)(u);
}

/// K(m) = integral_0^{pi/2} (1 - m sin^2 t)^{-1/2} dt, by the AGM.
template <Scalar T>
[[nodiscard]] T elliptic_K(T m, T mc) {
  return EllipticParameter<T>(m, mc).K();
}

/// Carlson's R_C(x, y) = 1/2 integral_0^inf (t + x)^{-1/2} (t + y)^{-1} dt, x >= 0, y > 0,
/// in closed form (DLMF 19.2.17-19.2.19), and by its Taylor series in (y - x)/x where the
/// closed forms divide two small numbers.
template <Scalar T>
[[nodiscard]] T carlson_rc(T x, T y) {
  if (!(x >= T(0)) || !(y > T(0)) || !std::isfinite(x) || !std::isfinite(y))
    throw InvalidArgument(detail::concat("carlson_rc needs x >= 0, y > 0, got x = ", x, ", y = ", y));
  if (x == T(0)) return std::numbers::pi_v<T> / (T(2) * std::sqrt(y));
  // R_C(x, y) = x^{-1/2} R_C(1, 1 + e), e = (y - x) / x, and
  // R_C(1, 1 + e) = atan(sqrt e)/sqrt e (e > 0), atanh(sqrt -e)/sqrt -e (e < 0)
  //              = sum_k (-e)^k / (2k + 1)                    (|e| < 1).
  const T e = (y - x) / x;
  static const T series_limit = std::pow(std::numeric_limits<T>::epsilon(), T(1) / T(8));
  T f;
  if (std::abs(e) < series_limit) {
    // Eight terms: the first omitted one is e^8 / 17 < eps / 17.
    f = T(1) + e * (-T(1) / T(3) + e * (T(1) / T(5) + e * (-T(1) / T(7) + e * (T(1) / T(9) +
        e * (-T(1) / T(11) + e * (T(1) / T(13) + e * (-T(1) / T(15))))))));
  } else if (e > T(0)) {
    const T r = std::sqrt(e);
    f = std::atan(r) / r;
  } else {
    const T r = std::sqrt(-e);
    f = std::atanh(r) / r;
  }
  return f / std::sqrt(x);
}

/// Carlson's R_F(x, y, z) = 1/2 integral_0^inf ((t + x)(t + y)(t + z))^{-1/2} dt; x, y, z >= 0,
/// at most one of them zero. Duplication (DLMF 19.26.18) until the arguments agree to
/// eps^(1/8), then the Taylor series about their mean through seventh order (DLMF 19.36.1),
/// whose first omitted term is of order (spread)^8 < eps.
template <Scalar T>
[[nodiscard]] T carlson_rf(T x, T y, T z) {
  if (!(x >= T(0)) || !(y >= T(0)) || !(z >= T(0)) || !std::isfinite(x + y + z) ||
      (x == T(0)) + (y == T(0)) + (z == T(0)) > 1)
    throw InvalidArgument(detail::concat("carlson_rf needs x, y, z >= 0 with at most one zero, got ",
                                         x, ", ", y, ", ", z));
  static const T tolerance = std::pow(std::numeric_limits<T>::epsilon(), T(1) / T(8)) / T(2);
  const T A0 = (x + y + z) / T(3);
  T A = A0;
  T spread = std::max({std::abs(A0 - x), std::abs(A0 - y), std::abs(A0 - z)});
  T scale = T(1);  // 4^{-n}
  for (int n = 0; n < 64 && spread * scale > tolerance * A; ++n) {
    const T sx = std::sqrt(x), sy = std::sqrt(y), sz = std::sqrt(z);
    const T lambda = sx * sy + sy * sz + sz * sx;
    x = (x + lambda) / T(4);
    y = (y + lambda) / T(4);
    z = (z + lambda) / T(4);
    A = (A + lambda) / T(4);
    scale /= T(4);
  }
  // X, Y, Z: the relative deviations of the (duplicated) arguments from their mean.
  const T X = (A - x) / A, Y = (A - y) / A, Z = -(X + Y);
  const T E2 = X * Y - Z * Z, E3 = X * Y * Z;
  const T series = T(1) - E2 / T(10) + E3 / T(14) + E2 * E2 / T(24) - T(3) * E2 * E3 / T(44) -
                   T(5) * E2 * E2 * E2 / T(208) + T(3) * E3 * E3 / T(104) + E2 * E2 * E3 / T(16);
  return series / std::sqrt(A);
}

/// Carlson's R_J(x, y, z, p) = 3/2 integral_0^inf ((t+x)(t+y)(t+z))^{-1/2} (t + p)^{-1} dt,
/// x, y, z >= 0 (at most one zero), p > 0. Carlson 1995 (Numer. Algorithms 10), §2, and
/// DLMF 19.36.2: with A the mean (x + y + z + 2p)/5, delta = (p-x)(p-y)(p-z),
///   d_n = (sp + sx)(sp + sy)(sp + sz),  e_n = 4^{-3n} delta / d_n^2  (square roots of the
///   n-th duplicated arguments),
///   R_J = 4^{-N} A_N^{-3/2} (1 - 3E2/14 + E3/6 + 9E2^2/88 - 3E4/22 - 9E2E3/52 + 3E5/26)
///         + 6 sum_{n<N} 4^{-n} R_C(1, 1 + e_n) / d_n,
/// iterated until the spread of the arguments is below (eps/4)^(1/6) of their mean, where the
/// fifth-order series is exact to round-off.
template <Scalar T>
[[nodiscard]] T carlson_rj(T x, T y, T z, T p) {
  if (!(x >= T(0)) || !(y >= T(0)) || !(z >= T(0)) || !(p > T(0)) || !std::isfinite(x + y + z + p) ||
      (x == T(0)) + (y == T(0)) + (z == T(0)) > 1)
    throw InvalidArgument(detail::concat("carlson_rj needs x, y, z >= 0 (at most one zero) and p > 0, got ",
                                         x, ", ", y, ", ", z, ", ", p));
  static const T tolerance = std::pow(std::numeric_limits<T>::epsilon() / T(4), T(1) / T(6)) / T(2);
  const T A0 = (x + y + z + T(2) * p) / T(5);
  const T delta = (p - x) * (p - y) * (p - z);
  T A = A0;
  T spread = std::max({std::abs(A0 - x), std::abs(A0 - y), std::abs(A0 - z), std::abs(A0 - p)});
  T scale = T(1);  // 4^{-n}
  T sum = T(0);
  for (int n = 0; n < 64 && spread * scale > tolerance * A; ++n) {
    const T sx = std::sqrt(x), sy = std::sqrt(y), sz = std::sqrt(z), sp = std::sqrt(p);
    const T lambda = sx * sy + sy * sz + sz * sx;
    const T d = (sp + sx) * (sp + sy) * (sp + sz);
    const T e = scale * scale * scale * delta / (d * d);
    sum += scale * carlson_rc(T(1), T(1) + e) / d;
    x = (x + lambda) / T(4);
    y = (y + lambda) / T(4);
    z = (z + lambda) / T(4);
    p = (p + lambda) / T(4);
    A = (A + lambda) / T(4);
    scale /= T(4);
  }
  const T X = (A - x) / A, Y = (A - y) / A, Z = (A - z) / A;
  const T P = -(X + Y + Z) / T(2);
  const T E2 = X * Y + X * Z + Y * Z - T(3) * P * P;
  const T E3 = X * Y * Z + T(2) * E2 * P + T(4) * P * P * P;
  const T E4 = (T(2) * X * Y * Z + E2 * P + T(3) * P * P * P) * P;
  const T E5 = X * Y * Z * P * P;
  const T series = T(1) - T(3) * E2 / T(14) + E3 / T(6) + T(9) * E2 * E2 / T(88) - T(3) * E4 / T(22) -
                   T(9) * E2 * E3 / T(52) + T(3) * E5 / T(26);
  // scale = 4^{-N}; here x etc. are the N-th duplicated arguments, A = A_N.
  return scale * series / (A * std::sqrt(A)) + T(6) * sum;
}

/// The incomplete integral of the first kind F(phi|m) = integral_0^phi (1 - m sin^2 t)^{-1/2} dt
/// for any real phi: F(phi) = sin(phi) R_F(cos^2 phi, 1 - m sin^2 phi, 1) on |phi| <= pi/2
/// (DLMF 19.25.5), where 1 - m sin^2 = cos^2 + mc sin^2 does not cancel, and
/// F(phi + j pi) = F(phi) + 2 j K (DLMF 19.2.10).
template <Scalar T>
[[nodiscard]] T elliptic_F(T phi, T m, T mc) {
  detail::require_parameter(m, mc);
  if (!std::isfinite(phi)) throw InvalidArgument(detail::concat("elliptic_F: phi must be finite, got ", phi));
  const T pi = std::numbers::pi_v<T>;
  const T j = std::round(phi / pi);
  const T r = phi - j * pi;
  const T s = std::sin(r), c = std::cos(r);
  const T F = (s == T(0)) ? T(0) : s * carlson_rf(c * c, c * c + mc * s * s, T(1));
  if (j == T(0)) return F;
  if (mc == T(0)) throw InvalidArgument(detail::concat("elliptic_F(phi, m = 1) diverges at |phi| >= pi/2, got phi = ", phi));
  return F + T(2) * j * elliptic_K(m, mc);
}

}  // namespace rigid
