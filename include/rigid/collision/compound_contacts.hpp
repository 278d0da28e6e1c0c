#pragma once
/// @file
/// The narrow phase of a compound against any shape (another compound and a half-space
/// included): every pair of children (a non-compound side is its own single child) whose boxes
/// come within the margin goes through the ordinary narrow phase, and its contacts are kept
/// per child pair. append_contacts_at_valid_poses (narrow_phase.hpp) hands compounds here.
///
/// Feature keys (Contact::feature): a child pair's keys are made unique across the compound
/// pair by folding the pair's number into them, so that the world's persistent manifolds (which
/// match by pair of bodies, then by key) still match a point to last step's point of the same
/// child pair and feature. A key of 0 (the kernel gave none) stays 0: the world matches those by
/// position, which tells child pairs apart by itself.
///
/// Contacts of different child pairs closer than the merge distance are merged like those of
/// one pair (two cubes side by side on the ground meet it at the same two corners).

#include <cstdint>
#include <limits>
#include <vector>

#include "rigid/collision/narrow_phase.hpp"

namespace rigid::detail {

/// A box in the world frame (centre, half extents); unbounded sides have an infinite half.
template <Scalar T>
struct ChildBox {
  Vec3<T> centre = Vec3<T>::Zero();                                   ///< world (m)
  Vec3<T> half = Vec3<T>::Constant(std::numeric_limits<T>::infinity());  ///< m
};

// The world box of a compound's child at the compound's pose: its box in the compound frame,
// turned (|R| h bounds the turned box's half extents).
template <Scalar T>
[[nodiscard]] ChildBox<T> child_box(const ChildCollider<T>& c, const Pose<T>& compound_pose) {
  return {compound_pose.to_world(c.box_centre), compound_pose.rotation.cwiseAbs() * c.box_half};
}

// The world box of a whole non-compound shape at a pose (infinite for a half-space).
template <Scalar T>
[[nodiscard]] ChildBox<T> shape_box(const Shape<T>& shape, const Pose<T>& pose) {
  ChildBox<T> box;
  if (!is_bounded(shape)) return box;
  Vec3<T> lo, hi;
  for (int k = 0; k < 3; ++k) {
    const Vec3<T> e_body = pose.rotation.row(k).transpose();
    hi[k] = pose.to_world(support(shape, e_body))[k];
    lo[k] = pose.to_world(support(shape, Vec3<T>(-e_body)))[k];
  }
  return {T(0.5) * (lo + hi), T(0.5) * (hi - lo)};
}

template <Scalar T>
[[nodiscard]] bool boxes_within(const ChildBox<T>& x, const ChildBox<T>& y, T margin) {
  return ((x.centre - y.centre).cwiseAbs() - x.half - y.half).maxCoeff() <= margin;
}

/// The key of feature f of child pair number `pair` (>= 1): the pair's number in the top 12
/// bits when both fit (the kernels' keys are below 2^20 but for the vertices of large hulls),
/// else a mix of the two that is 0 only by a 2^-32 chance (then 1). 0 stays 0.
[[nodiscard]] inline std::uint32_t child_pair_feature(std::uint32_t f, std::uint32_t pair) {
  if (f == 0) return 0;
  if (f < (1u << 20) && pair < (1u << 12)) return f | (pair << 20);
  const std::uint32_t mixed = (f * 0x9E3779B1u) ^ (pair * 0x85EBCA6Bu);
  return mixed != 0 ? mixed : 1u;
}

template <Scalar T>
std::size_t compound_contacts(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                              const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                              const ContactOptions<T>& options) {
  const std::size_t first = out.size();
  // A side that is not a compound is one child at the body's own pose (number 0 below).
  const std::size_t na = a.compound() ? a.children().size() : 1;
  const std::size_t nb = b.compound() ? b.children().size() : 1;
  thread_local std::vector<ChildBox<T>> boxes_b;
  thread_local std::vector<Pose<T>> poses_b;
  boxes_b.clear();
  poses_b.clear();
  for (std::size_t j = 0; j < nb; ++j) {
    if (b.compound()) {
      poses_b.push_back(b.children()[j].pose.moved_by(pb));
      boxes_b.push_back(child_box(b.children()[j], pb));
    } else {
      poses_b.push_back(pb);
      boxes_b.push_back(shape_box(b.shape(), pb));
    }
  }
  for (std::size_t i = 0; i < na; ++i) {
    const Collider<T>& ca = a.compound() ? a.children()[i].collider : a;
    const Pose<T> pose_a = a.compound() ? a.children()[i].pose.moved_by(pa) : pa;
    const ChildBox<T> box_a = a.compound() ? child_box(a.children()[i], pa) : shape_box(a.shape(), pa);
    for (std::size_t j = 0; j < nb; ++j) {
      if (!boxes_within(box_a, boxes_b[j], options.margin)) continue;
      const Collider<T>& cb = b.compound() ? b.children()[j].collider : b;
      const std::size_t before = out.size();
      append_contacts_at_valid_poses(ca, pose_a, id_a, cb, poses_b[j], id_b, out, options);
      // Pair number: (i + 1) for a compound A (0 otherwise), and likewise for B, in base na + 1.
      const auto pair = static_cast<std::uint32_t>((a.compound() ? i + 1 : 0) + (na + 1) * (b.compound() ? j + 1 : 0));
      for (std::size_t k = before; k < out.size(); ++k) out[k].feature = child_pair_feature(out[k].feature, pair);
    }
  }
  return finish_contacts(out, first, options);
}

}  // namespace rigid::detail
