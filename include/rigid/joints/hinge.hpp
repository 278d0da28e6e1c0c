#pragma once
/// @file
/// The hinge (revolute) joint: a ball joint whose bodies may turn only about one common axis,
/// with optional angle limits and a velocity motor.
///
/// Rows (joints/joint_row.hpp): the ball joint's three point rows; two angle rows that keep A's
/// axis a = R_a axis_a orthogonal to the two unit vectors b1, b2 orthogonal to B's axis
/// b = R_b axis_b, C_k = a . b_k with dC_k/dt = (w_a - w_b) . (a x b_k); then the limit and
/// motor rows on the hinge angle theta, the angle of A relative to B about b, zero where the
/// joint was added: theta = atan2(b . (r_b x r_a), r_b . r_a) for reference vectors r_a, r_b
/// orthogonal to the axes that coincided then, d theta / dt = (w_a - w_b) . b.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string_view>

#include "rigid/joints/joint_row.hpp"
#include "rigid/world/body_id.hpp"

namespace rigid {

/// A hinge between body_a and body_b (or the static world): the anchors kept together, the
/// axes kept parallel.
template <Scalar T>
struct HingeJoint {
  BodyId body_a{};                   ///< the first body
  std::optional<BodyId> body_b{};    ///< the second body; none: the static world
  Vec3<T> anchor_a = Vec3<T>::Zero();  ///< in body a's frame, from its centre of mass (m)
  Vec3<T> anchor_b = Vec3<T>::Zero();  ///< in body b's frame, or in the world frame (m)
  Vec3<T> axis_a = Vec3<T>::UnitZ();   ///< the hinge axis in body a's frame (any length > 0)
  Vec3<T> axis_b = Vec3<T>::UnitZ();   ///< the hinge axis in body b's frame, or the world's; parallel to axis_a where the joint is added
  std::optional<JointLimits<T>> limits{};///< bounds of the hinge angle (rad, within [-pi, pi]; 0 where added)
  std::optional<JointMotor<T>> motor{};  ///< drives the angle's rate (rad/s) with at most max_force (N m)
  bool collide = false;              ///< whether the two bodies still collide with each other
};

/// The hinge's rows (the file comment), as the world keeps it.
template <Scalar T>
class HingeModel {
 public:
  static constexpr int max_rows = 8;                       ///< rows it makes at most
  static constexpr std::string_view name = "hinge joint";  ///< in messages

  /// The hinge j between bodies at poses A and B; InvalidArgument for a non-finite anchor, a
  /// zero axis, axes not parallel at these poses, or bad limits or motor.
  HingeModel(const HingeJoint<T>& j, const Pose<T>& A, const Pose<T>& B)
      : local_a_(j.anchor_a), local_b_(j.anchor_b), limits_(j.limits), motor_(j.motor) {
    detail::require_finite(local_a_, "anchor_a", name);
    detail::require_finite(local_b_, "anchor_b", name);
    axis_a_ = detail::require_axis(j.axis_a, "axis_a", name);
    axis_b_ = detail::require_axis(j.axis_b, "axis_b", name);
    detail::require_parallel(A, axis_a_, B, axis_b_, name);
    if (limits_) detail::require_valid(*limits_, name, std::numbers::pi_v<T>);
    if (motor_) detail::require_valid(*motor_, name);
    perp_b1_ = detail::orthogonal(axis_b_);
    perp_b2_ = axis_b_.cross(perp_b1_);
    ref_a_ = detail::orthogonal(axis_a_);
    const Vec3<T> r = B.rotation.transpose() * (A.rotation * ref_a_);
    ref_b_ = (r - r.dot(axis_b_) * axis_b_).normalized();
  }

  /// The rows at poses A and B into out; returns their number (5, plus 2 with limits, 1 with a motor).
  int rows(const Pose<T>& A, const Pose<T>& B, JointRow<T>* out) const {
    const Vec3<T> pa = A.to_world(local_a_), pb = B.to_world(local_b_);
    int n = 0;
    for (int k = 0; k < 3; ++k) out[n++] = point_row<T>(Vec3<T>::Unit(k), pa, A.position, pb, B.position);
    const Vec3<T> a = A.rotation * axis_a_;
    for (const Vec3<T>& bk : {Vec3<T>(B.rotation * perp_b1_), Vec3<T>(B.rotation * perp_b2_)})
      out[n++] = angle_row<T>(a.cross(bk), a.dot(bk));
    if (!limits_ && !motor_) return n;
    const Vec3<T> b = B.rotation * axis_b_;
    const T theta = angle(A, B);
    if (limits_) {
      out[n] = angle_row<T>(b, theta - limits_->lower);
      out[n++].kind = RowKind::limit;
      out[n] = angle_row<T>(Vec3<T>(-b), limits_->upper - theta);
      out[n++].kind = RowKind::limit;
    }
    if (motor_) {
      JointRow<T>& m = out[n++] = angle_row<T>(b, T(0));
      m.kind = RowKind::motor;
      m.target = motor_->speed;
      m.max_force = motor_->max_force;
    }
    return n;
  }

  /// The hinge angle theta of A relative to B (rad, in (-pi, pi]; 0 where the joint was added).
  [[nodiscard]] T angle(const Pose<T>& A, const Pose<T>& B) const {
    const Vec3<T> b = B.rotation * axis_b_, ra = A.rotation * ref_a_, rb = B.rotation * ref_b_;
    return std::atan2(b.dot(rb.cross(ra)), rb.dot(ra));
  }

  /// Replaces the motor (none: off); InvalidArgument for a bad one.
  void set_motor(const std::optional<JointMotor<T>>& m) {
    if (m) detail::require_valid(*m, name);
    motor_ = m;
  }

  /// Body a's anchor (its frame, m).
  [[nodiscard]] const Vec3<T>& anchor_a() const { return local_a_; }

 private:
  Vec3<T> local_a_, local_b_, axis_a_, axis_b_, perp_b1_, perp_b2_, ref_a_, ref_b_;
  std::optional<JointLimits<T>> limits_;
  std::optional<JointMotor<T>> motor_;
};

}  // namespace rigid
