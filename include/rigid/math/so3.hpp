#pragma once
/// @file
/// The rotation group SO(3): exponential and logarithm, the inverse of the exponential's
/// differential (for Runge-Kutta-Munthe-Kaas), and projection back onto the group.

#include <cmath>

#include "rigid/error.hpp"
#include "rigid/math/skew.hpp"

namespace rigid {

namespace detail {
/// Taylor thresholds: below these the closed forms lose digits to cancellation, and the
/// truncated series (error of order theta^6) is exact to round-off in the scalar type.
template <typename T>
T small_angle_squared() {
  return std::sqrt(std::numeric_limits<T>::epsilon());
}
}  // namespace detail

/// Rodrigues: exp([phi]x) = E + sin(t)/t [phi]x + (1 - cos t)/t^2 [phi]x^2, t = |phi|.
template <typename T>
[[nodiscard]] Mat3<T> so3_exp(const Vec3<T>& phi) {
  const T t2 = phi.squaredNorm();
  T a, b;  // sin(t)/t and (1 - cos t)/t^2
  if (t2 < detail::small_angle_squared<T>()) {
    a = T(1) - t2 / T(6) + t2 * t2 / T(120);
    b = T(0.5) - t2 / T(24) + t2 * t2 / T(720);
  } else {
    const T t = std::sqrt(t2);
    a = std::sin(t) / t;
    const T half_sin = std::sin(t / T(2));
    b = T(2) * half_sin * half_sin / t2;  // 1 - cos t = 2 sin^2(t/2), no cancellation
  }
  const Mat3<T> K = skew(phi);
  return Mat3<T>::Identity() + a * K + b * (K * K);
}

/// The rotation vector phi with so3_exp(phi) == R, |phi| in [0, pi].
template <typename T>
[[nodiscard]] Vec3<T> so3_log(const Mat3<T>& R) {
  // Through the quaternion: it is well conditioned at every angle, including near pi where
  // the trace formula loses all digits.
  Quat<T> q(R);
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();
  const Vec3<T> v = q.vec();
  const T s = v.norm();
  if (s < std::numeric_limits<T>::epsilon()) return T(2) * v;  // 2 asin(s)/s -> 2
  const T angle = T(2) * std::atan2(s, q.w());
  return (angle / s) * v;
}

/// The geodesic distance between two rotations, in radians: |log(A^T B)|.
template <typename T>
[[nodiscard]] T so3_angle_between(const Mat3<T>& A, const Mat3<T>& B) {
  return so3_log<T>(A.transpose() * B).norm();
}

/// dexp^{-1}_phi(u): if R(t) = exp([phi(t)]x) R0 then phi' = dexp^{-1}_phi(w) with w the
/// world angular velocity (Iserles, Munthe-Kaas, Norsett, Zanna 2000, Acta Numerica, §2.3;
/// the closed form on so(3) sums the Bernoulli series).
///   dexp^{-1}_phi(u) = u - 1/2 phi x u + (1 - (t/2) cot(t/2)) / t^2 * phi x (phi x u)
template <typename T>
[[nodiscard]] Vec3<T> so3_dexp_inv(const Vec3<T>& phi, const Vec3<T>& u) {
  const T t2 = phi.squaredNorm();
  T c;
  if (t2 < detail::small_angle_squared<T>()) {
    c = T(1) / T(12) + t2 / T(720) + t2 * t2 / T(30240);
  } else {
    const T t = std::sqrt(t2);
    const T half = t / T(2);
    c = (T(1) - half * std::cos(half) / std::sin(half)) / t2;
  }
  const Vec3<T> pxu = phi.cross(u);
  return u - T(0.5) * pxu + c * phi.cross(pxu);
}

/// The Cayley map cay(a) = (E - [b]x)^-1 (E + [b]x) = E + 2/(1 + |b|^2) ([b]x + [b]x^2), b = a/2:
/// a rotation by 2 atan(|a|/2) about a, which agrees with exp([a]x) to O(|a|^3) and is
/// orthogonal to round-off without any trigonometric call (Iserles et al. 2000, §8.3).
/// Scaled by 4 to spare the halving, cay(a) = E + s G with G = 4 ([b]x + [b]x^2) =
/// [2a]x + a a^T - |a|^2 E and s = 2 / (4 + |a|^2). G is kept apart from s so that a rotation
/// moves as R + s (R G): the increment keeps its own precision (E + s G rounded first would
/// lose it to the ulp of 1), and R G is formed while s is being divided, which shortens the
/// chain from one step's R to the next (a single body's step is bound by that latency).
template <typename T>
struct CayleyFactors {
  Mat3<T> G;  ///< 4 ([a/2]x + [a/2]x^2)
  T s;        ///< 2 / (4 + |a|^2)
  /// The factors of cay(a) for the rotation vector a (radians, any frame).
  explicit CayleyFactors(const Vec3<T>& a) {
    const T ax = a.x(), ay = a.y(), az = a.z();
    const T xx = ax * ax, yy = ay * ay, zz = az * az;
    const T xy = ax * ay, xz = ax * az, yz = ay * az;
    const T x2 = ax + ax, y2 = ay + ay, z2 = az + az;
    // Written out: Eigen's comma initialiser and packet reductions cost more than the
    // arithmetic at this size.
    G(0, 0) = -(yy + zz), G(0, 1) = xy - z2, G(0, 2) = xz + y2;
    G(1, 0) = xy + z2, G(1, 1) = -(xx + zz), G(1, 2) = yz - x2;
    G(2, 0) = xz - y2, G(2, 1) = yz + x2, G(2, 2) = -(xx + yy);
    s = T(2) / (T(4) + (xx + yy + zz));
  }
};

/// cay(a) = E + s G, the Cayley rotation of the rotation vector a.
template <typename T>
[[nodiscard]] Mat3<T> so3_cayley(const Vec3<T>& a) {
  const CayleyFactors<T> f(a);
  return Mat3<T>::Identity() + f.s * f.G;
}

namespace detail {
/// R + s (A B), entry by entry. At 3x3 Eigen's packet code for the product (shuffles and
/// horizontal adds) has twice the latency of the nine plain dot products, and in a single
/// body's step that latency is the cost.
template <typename T>
[[nodiscard]] Mat3<T> plus_scaled_product(const Mat3<T>& R, T s, const Mat3<T>& A, const Mat3<T>& B) {
  Mat3<T> out;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) out(i, j) = R(i, j) + s * (A(i, 0) * B(0, j) + A(i, 1) * B(1, j) + A(i, 2) * B(2, j));
  return out;
}
}  // namespace detail

/// cay(a) R, as R plus its increment (a in the world frame).
template <typename T>
[[nodiscard]] Mat3<T> so3_cayley_left(const Vec3<T>& a, const Mat3<T>& R) {
  const CayleyFactors<T> f(a);
  return detail::plus_scaled_product(R, f.s, f.G, R);
}
/// R cay(a), as R plus its increment (a in R's body frame).
template <typename T>
[[nodiscard]] Mat3<T> so3_cayley_right(const Mat3<T>& R, const Vec3<T>& a) {
  const CayleyFactors<T> f(a);
  return detail::plus_scaled_product(R, f.s, R, f.G);
}


// The nearest rotation to a matrix already close to one: the orthogonal polar factor
// R (R^T R)^(-1/2). With D = R^T R - E, the series (E + D)^(-1/2) = E - D/2 + 3/8 D^2 - ...
// cut after D^2 leaves a defect of O(|D|^3) (a third-order Bjorck-Bowie iteration; Bjorck and
// Bowie 1971, SIAM J. Numer. Anal. 8; Higham, Functions of Matrices §8.3). An integrator step
// drifts by |D| ~ 1e-5 at most in practice, so one sweep reaches round-off; the loop guards
// larger departures and stops as soon as the defect is at the level of round-off.
namespace detail {
/// The entries of the symmetric D = R^T R - E: column dot products, written out (Eigen's
/// vectorised dot on a 3-vector costs more than the three products it replaces).
template <typename T>
struct Gram3 {
  T d00, d11, d22, d01, d02, d12;
  explicit Gram3(const Mat3<T>& R) {
    auto dot = [&R](int i, int j) { return R(0, i) * R(0, j) + R(1, i) * R(1, j) + R(2, i) * R(2, j); };
    d00 = dot(0, 0) - T(1), d11 = dot(1, 1) - T(1), d22 = dot(2, 2) - T(1);
    d01 = dot(0, 1), d02 = dot(0, 2), d12 = dot(1, 2);
  }
  [[nodiscard]] T frobenius2() const {
    return d00 * d00 + d11 * d11 + d22 * d22 + T(2) * (d01 * d01 + d02 * d02 + d12 * d12);
  }
  [[nodiscard]] Mat3<T> matrix() const {
    Mat3<T> D;
    D << d00, d01, d02, d01, d11, d12, d02, d12, d22;
    return D;
  }
};

template <typename T>
RIGID_COLD void orthonormalize_sweeps(Mat3<T>& R) {
  constexpr int max_sweeps = 6;
  const T tolerance = T(16) * std::numeric_limits<T>::epsilon();
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    const Gram3<T> gram(R);
    const T defect2 = gram.frobenius2();
    if (defect2 <= tolerance * tolerance) return;
    const Mat3<T> D = gram.matrix();
    // Below |D| ~ sqrt(eps) the D^2 term is under round-off and the first-order sweep suffices.
    Mat3<T> correction = Mat3<T>::Identity() - T(0.5) * D;
    if (defect2 > std::numeric_limits<T>::epsilon()) correction.noalias() += T(0.375) * (D * D);
    R = (R * correction).eval();
  }
}
}  // namespace detail

/// ||R^T R - E||_F: how far a matrix has drifted off the rotation group (the six distinct
/// entries of the symmetric R^T R - E, the off-diagonal ones counted twice).
template <typename T>
[[nodiscard]] T orthonormality_error(const Mat3<T>& R) {
  return std::sqrt(detail::Gram3<T>(R).frobenius2());
}

/// A step that moves along the group (Cayley, exp) leaves a defect at the level of round-off,
/// so the sweeps run about once in a few hundred steps: the check is inline, the sweeps not.
template <typename T>
void orthonormalize(Mat3<T>& R) {
  const T tolerance = T(16) * std::numeric_limits<T>::epsilon();
  if (detail::Gram3<T>(R).frobenius2() > tolerance * tolerance) [[unlikely]]
    detail::orthonormalize_sweeps(R);
}

}  // namespace rigid
