#pragma once
/// @file
/// The ball-and-socket joint: an anchor of each body kept at one point, rotation free.
/// Three point rows along the world axes: C = p_a - p_b (joints/joint_row.hpp).

#include <optional>
#include <string_view>

#include "rigid/joints/joint_row.hpp"
#include "rigid/world/body_id.hpp"

namespace rigid {

/// A ball-and-socket joint between body_a and body_b, or the static world if body_b is empty.
template <Scalar T>
struct BallJoint {
  BodyId body_a{};                   ///< the first body
  std::optional<BodyId> body_b{};    ///< the second body; none: the static world
  Vec3<T> anchor_a = Vec3<T>::Zero();  ///< in body a's frame, from its centre of mass (m)
  Vec3<T> anchor_b = Vec3<T>::Zero();  ///< in body b's frame, from its centre of mass, or in the world frame (m)
  bool collide = false;              ///< whether the two bodies still collide with each other
};

/// The ball joint's rows, as the world keeps it (made when the joint is added).
template <Scalar T>
class BallModel {
 public:
  static constexpr int max_rows = 3;                    ///< rows it makes
  static constexpr std::string_view name = "ball joint";  ///< in messages

  /// The joint j between bodies at poses A and B; InvalidArgument for a non-finite anchor.
  BallModel(const BallJoint<T>& j, const Pose<T>&, const Pose<T>&) : local_a_(j.anchor_a), local_b_(j.anchor_b) {
    detail::require_finite(local_a_, "anchor_a", name);
    detail::require_finite(local_b_, "anchor_b", name);
  }

  /// The rows at poses A and B into out; returns their number.
  int rows(const Pose<T>& A, const Pose<T>& B, JointRow<T>* out) const {
    const Vec3<T> pa = A.to_world(local_a_), pb = B.to_world(local_b_);
    for (int k = 0; k < 3; ++k) out[k] = point_row<T>(Vec3<T>::Unit(k), pa, A.position, pb, B.position);
    return 3;
  }

  ///@{
  /// The anchors (body frames, or the world frame for the static world).
  [[nodiscard]] const Vec3<T>& anchor_a() const { return local_a_; }
  [[nodiscard]] const Vec3<T>& anchor_b() const { return local_b_; }
  ///@}

 private:
  Vec3<T> local_a_, local_b_;
};

}  // namespace rigid
