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

// ||R^T R - E||_F: how far a matrix has drifted off the rotation group.
template <typename T>
[[nodiscard]] T orthonormality_error(const Mat3<T>& R) {
  return (R.transpose() * R - Mat3<T>::Identity()).norm();
}

// The nearest rotation to a matrix already close to one, by Bjorck-Bowie iteration
// R <- R (3E - R^T R) / 2, which converges quadratically to the orthogonal polar factor
// (Bjorck and Bowie 1971, SIAM J. Numer. Anal. 8). A step drifts by O(h^p) at most, so one
// or two sweeps reach round-off; the loop stops as soon as a sweep no longer helps.
template <typename T>
void orthonormalize(Mat3<T>& R) {
  constexpr int max_sweeps = 4;
  const T tolerance = T(4) * std::numeric_limits<T>::epsilon();
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    const Mat3<T> defect = R.transpose() * R - Mat3<T>::Identity();
    if (defect.cwiseAbs().maxCoeff() <= tolerance) return;
    R = R * (Mat3<T>::Identity() - T(0.5) * defect);
  }
}

}  // namespace rigid
