#pragma once
/// @file
/// The slider (prismatic) joint: the bodies keep their relative orientation, and A's anchor
/// moves only along B's axis; optional translation limits and a velocity motor.
///
/// Rows (joints/joint_row.hpp): three angle rows on the rotation vector phi of R_a R0 R_b^T,
/// R0 = R_a^T R_b where the joint was added (dphi/dt = w_a - w_b near phi = 0); two point rows
/// along s1, s2, B's unit vectors orthogonal to its axis s = R_b axis_b, C_k = s_k . d with
/// d = p_a - p_b (b's lever reaches p_a: s_k turns with B, d(s_k . d)/dt picks up
/// w_b . (s_k x d)); then limit and motor rows on the translation tau = s . d.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "rigid/joints/joint_row.hpp"
#include "rigid/world/body_id.hpp"

namespace rigid {

/// A slider between body_a and body_b (or the static world).
template <Scalar T>
struct SliderJoint {
  BodyId body_a{};                   ///< the first body
  std::optional<BodyId> body_b{};    ///< the second body; none: the static world
  Vec3<T> anchor_a = Vec3<T>::Zero();  ///< in body a's frame, from its centre of mass (m)
  Vec3<T> anchor_b = Vec3<T>::Zero();  ///< in body b's frame, or in the world frame (m)
  Vec3<T> axis_a = Vec3<T>::UnitX();   ///< the sliding axis in body a's frame (any length > 0)
  Vec3<T> axis_b = Vec3<T>::UnitX();   ///< the sliding axis in body b's frame, or the world's; parallel to axis_a where added
  std::optional<JointLimits<T>> limits{};///< bounds of the translation tau = s . (p_a - p_b) (m)
  std::optional<JointMotor<T>> motor{};  ///< drives tau's rate (m/s) with at most max_force (N)
  bool collide = false;              ///< whether the two bodies still collide with each other
};

namespace detail {
/// The three angle rows that keep R_a^T R_b at R0 (slider, fixed joint): phi of R_a R0 R_b^T.
template <Scalar T>
int orientation_rows(const Pose<T>& A, const Pose<T>& B, const Mat3<T>& R0, JointRow<T>* out) {
  const Vec3<T> phi = rotation_error<T>(Mat3<T>(A.rotation * R0 * B.rotation.transpose()));
  for (int k = 0; k < 3; ++k) out[k] = angle_row<T>(Vec3<T>::Unit(k), phi[k]);
  return 3;
}
}  // namespace detail

/// The slider's rows (the file comment), as the world keeps it.
template <Scalar T>
class SliderModel {
 public:
  static constexpr int max_rows = 8;                        ///< rows it makes at most
  static constexpr std::string_view name = "slider joint";  ///< in messages

  /// The slider j between bodies at poses A and B; InvalidArgument for a non-finite anchor, a
  /// zero axis, axes not parallel at these poses, or bad limits or motor.
  SliderModel(const SliderJoint<T>& j, const Pose<T>& A, const Pose<T>& B)
      : local_a_(j.anchor_a), local_b_(j.anchor_b), limits_(j.limits), motor_(j.motor) {
    detail::require_finite(local_a_, "anchor_a", name);
    detail::require_finite(local_b_, "anchor_b", name);
    const Vec3<T> axis_a = detail::require_axis(j.axis_a, "axis_a", name);
    axis_b_ = detail::require_axis(j.axis_b, "axis_b", name);
    detail::require_parallel(A, axis_a, B, axis_b_, name);
    if (limits_) detail::require_valid(*limits_, name);
    if (motor_) detail::require_valid(*motor_, name);
    perp_b1_ = detail::orthogonal(axis_b_);
    perp_b2_ = axis_b_.cross(perp_b1_);
    R0_ = A.rotation.transpose() * B.rotation;
  }

  /// The rows at poses A and B into out; returns their number (5, plus 2 with limits, 1 with a motor).
  int rows(const Pose<T>& A, const Pose<T>& B, JointRow<T>* out) const {
    int n = detail::orientation_rows(A, B, R0_, out);
    const Vec3<T> pa = A.to_world(local_a_), pb = B.to_world(local_b_);
    const auto along = [&](const Vec3<T>& s) {
      JointRow<T> r = point_row<T>(s, pa, A.position, pb, B.position);
      r.ang_b = -((pa - B.position).cross(s));
      return r;
    };
    for (const Vec3<T>& s : {Vec3<T>(B.rotation * perp_b1_), Vec3<T>(B.rotation * perp_b2_)}) out[n++] = along(s);
    if (!limits_ && !motor_) return n;
    const Vec3<T> s = B.rotation * axis_b_;
    const T tau = s.dot(pa - pb);
    if (limits_) {
      out[n] = along(s);
      out[n].error = tau - limits_->lower;
      out[n++].kind = RowKind::limit;
      out[n] = along(Vec3<T>(-s));
      out[n].error = limits_->upper - tau;
      out[n++].kind = RowKind::limit;
    }
    if (motor_) {
      JointRow<T>& m = out[n++] = along(s);
      m.error = T(0);
      m.kind = RowKind::motor;
      m.target = motor_->speed;
      m.max_force = motor_->max_force;
    }
    return n;
  }

  /// The translation tau of A's anchor from B's along B's axis (m).
  [[nodiscard]] T translation(const Pose<T>& A, const Pose<T>& B) const {
    return (B.rotation * axis_b_).dot(A.to_world(local_a_) - B.to_world(local_b_));
  }

  /// Replaces the motor (none: off); InvalidArgument for a bad one.
  void set_motor(const std::optional<JointMotor<T>>& m) {
    if (m) detail::require_valid(*m, name);
    motor_ = m;
  }

  /// Body a's anchor (its frame, m).
  [[nodiscard]] const Vec3<T>& anchor_a() const { return local_a_; }

 private:
  Vec3<T> local_a_, local_b_, axis_b_, perp_b1_, perp_b2_;
  Mat3<T> R0_;
  std::optional<JointLimits<T>> limits_;
  std::optional<JointMotor<T>> motor_;
};

}  // namespace rigid
