#pragma once
/// @file
/// The fixed (weld) joint: the anchors kept together and the relative orientation kept as it
/// was where the joint was added. The ball joint's three point rows and the slider's three
/// orientation rows (joints/joint_row.hpp, joints/slider.hpp).

#include <optional>
#include <string_view>

#include "rigid/joints/joint_row.hpp"
#include "rigid/joints/slider.hpp"
#include "rigid/world/body_id.hpp"

namespace rigid {

/// A weld between body_a and body_b (or the static world).
template <Scalar T>
struct FixedJoint {
  BodyId body_a{};                   ///< the first body
  std::optional<BodyId> body_b{};    ///< the second body; none: the static world
  Vec3<T> anchor_a = Vec3<T>::Zero();  ///< in body a's frame, from its centre of mass (m)
  Vec3<T> anchor_b = Vec3<T>::Zero();  ///< in body b's frame, or in the world frame (m)
  bool collide = false;              ///< whether the two bodies still collide with each other
};

/// The weld's rows, as the world keeps it.
template <Scalar T>
class FixedModel {
 public:
  static constexpr int max_rows = 6;                       ///< rows it makes
  static constexpr std::string_view name = "fixed joint";  ///< in messages

  /// The weld j between bodies at poses A and B; InvalidArgument for a non-finite anchor.
  FixedModel(const FixedJoint<T>& j, const Pose<T>& A, const Pose<T>& B)
      : local_a_(j.anchor_a), local_b_(j.anchor_b), R0_(A.rotation.transpose() * B.rotation) {
    detail::require_finite(local_a_, "anchor_a", name);
    detail::require_finite(local_b_, "anchor_b", name);
  }

  /// The rows at poses A and B into out; returns their number.
  int rows(const Pose<T>& A, const Pose<T>& B, JointRow<T>* out) const {
    const Vec3<T> pa = A.to_world(local_a_), pb = B.to_world(local_b_);
    for (int k = 0; k < 3; ++k) out[k] = point_row<T>(Vec3<T>::Unit(k), pa, A.position, pb, B.position);
    return 3 + detail::orientation_rows(A, B, R0_, out + 3);
  }

  /// Body a's anchor (its frame, m).
  [[nodiscard]] const Vec3<T>& anchor_a() const { return local_a_; }

 private:
  Vec3<T> local_a_, local_b_;
  Mat3<T> R0_;
};

}  // namespace rigid
