#pragma once
/// @file
/// Unit-quaternion helpers: the exponential map on S^3 and the quaternion rate.

#include <cmath>

#include "rigid/math/so3.hpp"

namespace rigid {

/// The unit quaternion of the rotation by |phi| radians about phi / |phi|.
template <typename T>
[[nodiscard]] Quat<T> quat_exp(const Vec3<T>& phi) {
  const T t2 = phi.squaredNorm();
  T c, s;  // cos(t/2) and sin(t/2)/t
  if (t2 < detail::small_angle_squared<T>()) {
    c = T(1) - t2 / T(8) + t2 * t2 / T(384);
    s = T(0.5) - t2 / T(48) + t2 * t2 / T(3840);
  } else {
    const T t = std::sqrt(t2);
    c = std::cos(t / T(2));
    s = std::sin(t / T(2)) / t;
  }
  return Quat<T>(c, s * phi.x(), s * phi.y(), s * phi.z());
}

/// The unit quaternion of so3_cayley(a): a rotation by theta = 2 atan(|a|/2) about a, whose
/// half-angle tangent is |a|/2, so q = (1, a/2) / sqrt(1 + |a/2|^2).
template <typename T>
[[nodiscard]] Quat<T> quat_cayley(const Vec3<T>& a) {
  const Vec3<T> b = T(0.5) * a;
  const T scale = T(1) / std::sqrt(T(1) + b.squaredNorm());
  return Quat<T>(scale, scale * b.x(), scale * b.y(), scale * b.z());
}

/// q * quat_cayley(a) = c (q + q * (0, a/2)), c = 1/sqrt(1 + |a/2|^2), written out: the product
/// with the pure quaternion is formed while c is computed, and plain arithmetic has about half
/// the latency of Eigen's packet code for a quaternion product.
template <typename T>
[[nodiscard]] Quat<T> quat_times_cayley(const Quat<T>& q, const Vec3<T>& a) {
  const T bx = T(0.5) * a.x(), by = T(0.5) * a.y(), bz = T(0.5) * a.z();
  const T c = T(1) / std::sqrt(T(1) + (bx * bx + by * by + bz * bz));
  const T w = q.w() - (q.x() * bx + q.y() * by + q.z() * bz);
  const T x = q.x() + (q.w() * bx + (q.y() * bz - q.z() * by));
  const T y = q.y() + (q.w() * by + (q.z() * bx - q.x() * bz));
  const T z = q.z() + (q.w() * bz + (q.x() * by - q.y() * bx));
  return Quat<T>(c * w, c * x, c * y, c * z);
}

/// dq/dt = 1/2 (0, w) * q, w in the world frame (docs/conventions.md, "The state derivative"),
/// as coefficients [x y z w]
/// (Eigen's storage order).
template <typename T>
[[nodiscard]] Vec4<T> quat_rate(const Quat<T>& q, const Vec3<T>& w_world) {
  const Quat<T> pure(T(0), w_world.x(), w_world.y(), w_world.z());
  return T(0.5) * (pure * q).coeffs();
}

/// |q| - 1: how far a quaternion has drifted off the unit sphere.
template <typename T>
[[nodiscard]] T unit_norm_error(const Quat<T>& q) {
  return std::abs(q.norm() - T(1));
}

}  // namespace rigid
