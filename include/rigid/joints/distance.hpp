#pragma once
/// @file
/// The distance joint: the anchors kept a length apart (a rigid rod, both ends free to turn),
/// or pulled towards it by a spring. One point row along u = d / |d|, d = p_a - p_b, with
/// C = |d| - length (joints/joint_row.hpp): d|d|/dt = u . dd/dt.

#include <cmath>
#include <optional>
#include <string_view>

#include "rigid/joints/joint_row.hpp"
#include "rigid/world/body_id.hpp"

namespace rigid {

/// A rod or spring between body_a and body_b (or the static world).
template <Scalar T>
struct DistanceJoint {
  BodyId body_a{};                   ///< the first body
  std::optional<BodyId> body_b{};    ///< the second body; none: the static world
  Vec3<T> anchor_a = Vec3<T>::Zero();  ///< in body a's frame, from its centre of mass (m)
  Vec3<T> anchor_b = Vec3<T>::Zero();  ///< in body b's frame, or in the world frame (m)
  std::optional<T> length{};         ///< m, > 0; none: the anchors' distance where the joint is added
  std::optional<JointSpring<T>> spring{};///< none: a rigid rod; else a spring of this rest length
  bool collide = false;              ///< whether the two bodies still collide with each other
};

/// The distance joint's row (the file comment), as the world keeps it.
template <Scalar T>
class DistanceModel {
 public:
  static constexpr int max_rows = 1;                          ///< rows it makes
  static constexpr std::string_view name = "distance joint";  ///< in messages

  /// The joint j between bodies at poses A and B; InvalidArgument for a non-finite anchor, a
  /// length that is not finite and > 0 (given, or the anchors' distance at these poses), or a
  /// bad spring.
  DistanceModel(const DistanceJoint<T>& j, const Pose<T>& A, const Pose<T>& B)
      : local_a_(j.anchor_a), local_b_(j.anchor_b), spring_(j.spring) {
    detail::require_finite(local_a_, "anchor_a", name);
    detail::require_finite(local_b_, "anchor_b", name);
    length_ = j.length ? *j.length : (A.to_world(local_a_) - B.to_world(local_b_)).norm();
    if (!(length_ > T(0)) || !std::isfinite(length_))
      throw InvalidArgument(detail::concat(name, ": length must be finite and > 0, got ", length_,
                                           j.length ? "" : " (the anchors' distance; give a length)"));
    if (spring_) detail::require_valid(*spring_, name);
  }

  /// The row at poses A and B into out; returns 1.
  int rows(const Pose<T>& A, const Pose<T>& B, JointRow<T>* out) const {
    const Vec3<T> pa = A.to_world(local_a_), pb = B.to_world(local_b_), d = pa - pb;
    const T len = d.norm();
    // Anchors that meet have no direction; any will do, the row then pushes them apart.
    const Vec3<T> u = len > T(0) ? Vec3<T>(d / len) : Vec3<T>::UnitZ();
    JointRow<T>& r = out[0] = point_row<T>(u, pa, A.position, pb, B.position);
    r.error = len - length_;
    if (spring_) {
      r.kind = RowKind::spring;
      r.stiffness = spring_->stiffness;
      r.damping = spring_->damping;
      r.frequency = spring_->frequency;
    }
    return 1;
  }

  /// The rest length (m).
  [[nodiscard]] T length() const { return length_; }

  /// Body a's anchor (its frame, m).
  [[nodiscard]] const Vec3<T>& anchor_a() const { return local_a_; }

 private:
  Vec3<T> local_a_, local_b_;
  T length_{};
  std::optional<JointSpring<T>> spring_;
};

}  // namespace rigid
