#pragma once
/// @file
/// Where a shape is in the world: the body frame's origin (the centre of mass) and the rotation
/// body -> world, as in the state (docs/conventions.md, "The formulation"). A point r of the
/// shape is at R r + x.

#include <cmath>
#include <string_view>

#include "rigid/error.hpp"
#include "rigid/math/so3.hpp"

namespace rigid {

/// Where a body is: x (the centre of mass, world, m) and R (body to world).
template <Scalar T>
struct Pose {
  /// x, the body frame's origin in the world frame (m).
  Vec3<T> position = Vec3<T>::Zero();
  /// R, body to world.
  Mat3<T> rotation = Mat3<T>::Identity();

  /// R p + x: a body point in world coordinates.
  [[nodiscard]] Vec3<T> to_world(const Vec3<T>& p_body) const { return rotation * p_body + position; }
  /// R^T (p - x): a world point in body coordinates.
  [[nodiscard]] Vec3<T> to_body(const Vec3<T>& p_world) const {
    return rotation.transpose() * (p_world - position);
  }
  /// A rigid motion applied after this pose: world' = M world.
  [[nodiscard]] Pose moved_by(const Pose& motion) const {
    return {motion.rotation * position + motion.position, motion.rotation * rotation};
  }
  /// Every entry is finite.
  [[nodiscard]] bool all_finite() const { return position.allFinite() && rotation.allFinite(); }
};

/// Rejects a non-finite pose, and a "rotation" that is far from one (an integrator's drift is
/// a few ulps per step; 1e-3 in ||R^T R - E||_F means the caller passed something else, and
/// the collision code would silently scale or shear the shape).
template <Scalar T>
void require_valid_pose(const Pose<T>& pose, std::string_view what) {
  if (!pose.all_finite())
    throw InvalidArgument(detail::concat(what, " is not finite: position ", pose.position.transpose(),
                                         ", rotation\n", pose.rotation));
  const T err = orthonormality_error(pose.rotation);
  const auto& R = pose.rotation;
  if (!(err <= T(1e-3)) || R.col(0).cross(R.col(1)).dot(R.col(2)) < T(0)) [[unlikely]]
    throw InvalidArgument(detail::concat(what, " has a rotation that is not in SO(3) (||R^T R - E|| = ",
                                         err, ", det = ", pose.rotation.determinant(), "):\n",
                                         pose.rotation));
}

/// The pose a fraction s in [0, 1] of the way from p0 to p1: the position moves on a straight
/// line and the rotation at constant world angular velocity, R(s) = exp(s log(R1 R0^T)) R0 —
/// the motion a step of the integrators in integrate/ approximates.
template <Scalar T>
[[nodiscard]] Pose<T> interpolate(const Pose<T>& p0, const Pose<T>& p1, T s) {
  const Vec3<T> phi = so3_log<T>(p1.rotation * p0.rotation.transpose());
  return {p0.position + s * (p1.position - p0.position), so3_exp<T>(s * phi) * p0.rotation};
}

}  // namespace rigid
