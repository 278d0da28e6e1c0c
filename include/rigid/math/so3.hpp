#pragma once
// The rotation group SO(3): exponential and logarithm, the inverse of the exponential's
// differential (for Runge-Kutta-Munthe-Kaas), and projection back onto the group.

#include <cmath>

#include "rigid/math/skew.hpp"

namespace rigid {

namespace detail {
// Taylor thresholds: below these the closed forms lose digits to cancellation, and the
// truncated series (error of order theta^6) is exact to round-off in the scalar type.
template <typename T>
T small_angle_squared() {
  return std::sqrt(std::numeric_limits<T>::epsilon());
}
}  // namespace detail

// Rodrigues: exp([phi]x) = E + sin(t)/t [phi]x + (1 - cos t)/t^2 [phi]x^2, t = |phi|.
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

// The rotation vector phi with so3_exp(phi) == R, |phi| in [0, pi].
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

// The geodesic distance between two rotations, in radians: |log(A^T B)|.
template <typename T>
[[nodiscard]] T so3_angle_between(const Mat3<T>& A, const Mat3<T>& B) {
  return so3_log<T>(A.transpose() * B).norm();
}

// dexp^{-1}_phi(u): if R(t) = exp([phi(t)]x) R0 then phi' = dexp^{-1}_phi(w) with w the
// world angular velocity (Iserles, Munthe-Kaas, Norsett, Zanna 2000, Acta Numerica, §2.3;
// the closed form on so(3) sums the Bernoulli series).
//   dexp^{-1}_phi(u) = u - 1/2 phi x u + (1 - (t/2) cot(t/2)) / t^2 * phi x (phi x u)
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

// The Cayley map cay(a) = (E - [a/2]x)^-1 (E + [a/2]x) = E + 2/(1 + |a/2|^2) ([a/2]x + [a/2]x^2):
// a rotation by 2 atan(|a|/2) about a, which agrees with exp([a]x) to O(|a|^3) and is
// orthogonal to round-off without any trigonometric call (Iserles et al. 2000, §8.3).
template <typename T>
[[nodiscard]] Mat3<T> so3_cayley(const Vec3<T>& a) {
  const Vec3<T> b = T(0.5) * a;
  const T b2 = b.squaredNorm();
  const T s = T(2) / (T(1) + b2);
  // [b]x^2 = b b^T - |b|^2 E, written out: the 3x3 product would cost three times as much.
  Mat3<T> C;
  C << T(1) + s * (b.x() * b.x() - b2), s * (b.x() * b.y() - b.z()), s * (b.x() * b.z() + b.y()),
       s * (b.y() * b.x() + b.z()), T(1) + s * (b.y() * b.y() - b2), s * (b.y() * b.z() - b.x()),
       s * (b.z() * b.x() - b.y()), s * (b.z() * b.y() + b.x()), T(1) + s * (b.z() * b.z() - b2);
  return C;
}

// ||R^T R - E||_F: how far a matrix has drifted off the rotation group.
template <typename T>
[[nodiscard]] T orthonormality_error(const Mat3<T>& R) {
  return (R.transpose() * R - Mat3<T>::Identity()).norm();
}

// The nearest rotation to a matrix already close to one: the orthogonal polar factor
// R (R^T R)^(-1/2). With D = R^T R - E, the series (E + D)^(-1/2) = E - D/2 + 3/8 D^2 - ...
// cut after D^2 leaves a defect of O(|D|^3) (a third-order Bjorck-Bowie iteration; Bjorck and
// Bowie 1971, SIAM J. Numer. Anal. 8; Higham, Functions of Matrices §8.3). An integrator step
// drifts by |D| ~ 1e-5 at most in practice, so one sweep reaches round-off; the loop guards
// larger departures and stops as soon as the defect is at the level of round-off.
template <typename T>
void orthonormalize(Mat3<T>& R) {
  constexpr int max_sweeps = 6;
  const T tolerance = T(16) * std::numeric_limits<T>::epsilon();
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    // D = R^T R - E is symmetric: six column dot products.
    const auto c0 = R.col(0), c1 = R.col(1), c2 = R.col(2);
    const T d00 = c0.dot(c0) - T(1), d11 = c1.dot(c1) - T(1), d22 = c2.dot(c2) - T(1);
    const T d01 = c0.dot(c1), d02 = c0.dot(c2), d12 = c1.dot(c2);
    const T defect2 = d00 * d00 + d11 * d11 + d22 * d22 + T(2) * (d01 * d01 + d02 * d02 + d12 * d12);
    if (defect2 <= tolerance * tolerance) return;
    Mat3<T> D;
    D << d00, d01, d02, d01, d11, d12, d02, d12, d22;
    // Below |D| ~ sqrt(eps) the D^2 term is under round-off and the first-order sweep suffices.
    Mat3<T> correction = Mat3<T>::Identity() - T(0.5) * D;
    if (defect2 > std::numeric_limits<T>::epsilon()) correction.noalias() += T(0.375) * (D * D);
    R = (R * correction).eval();
  }
}

}  // namespace rigid
