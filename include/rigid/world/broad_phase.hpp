#pragma once
/// @file
/// The boxes and box tests of the world's broad phase: Aabb, world_aabb (the box of a shape at a
/// pose), CandidatePair, overlap and touches_half_space. The broad phase itself is the dynamic
/// AABB tree (collision/aabb_tree.hpp), driven by the step's first stage
/// (world/stages/find_pairs.hpp). Eigen only.

#include <algorithm>
#include <cmath>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid {

/// An axis-aligned box in the world frame.
template <Scalar T>
struct Aabb {
  ///@{
  Vec3<T> lo, hi;  ///< the lowest and highest corner (world, m)
  ///@}
};

/// The world box of a bounded shape at a pose, grown by margin (m).
template <Scalar T>
[[nodiscard]] Aabb<T> world_aabb(const Shape<T>& shape, const Pose<T>& pose, T margin) {
  Vec3<T> half;
  Vec3<T> centre = pose.position;
  if (const auto* s = std::get_if<Sphere<T>>(&shape)) {
    half.setConstant(s->radius);
  } else if (const auto* b = std::get_if<Box<T>>(&shape)) {
    half = pose.rotation.cwiseAbs() * b->half_extents();
  } else {
    // Support points along +-e_k (in the body frame R^T e_k): exact for any convex shape.
    Vec3<T> hi, lo;
    for (int k = 0; k < 3; ++k) {
      const Vec3<T> d = pose.rotation.row(k).transpose();
      hi[k] = pose.rotation.row(k).dot(support(shape, d));
      lo[k] = pose.rotation.row(k).dot(support(shape, Vec3<T>(-d)));
    }
    centre += T(0.5) * (hi + lo);
    half = T(0.5) * (hi - lo);
  }
  half.array() += margin;
  return {centre - half, centre + half};
}

/// A pair of body ids whose boxes overlap.
struct CandidatePair {
  ///@{
  BodyIndex a, b;  ///< a < b
  ///@}
  /// Equal ids.
  friend bool operator==(const CandidatePair&, const CandidatePair&) = default;
  /// Ordered by a, then b.
  friend auto operator<=>(const CandidatePair&, const CandidatePair&) = default;
};

/// Whether two boxes overlap, faces touching included (closed intervals on every axis).
template <Scalar T>
[[nodiscard]] bool overlap(const Aabb<T>& x, const Aabb<T>& y) {
  return !((x.lo.array() > y.hi.array()).any() || (y.lo.array() > x.hi.array()).any());
}

/// A half-space in the world frame: the solid {normal . r <= offset} (normal unit, offset in m).
template <Scalar T>
struct WorldPlane {
  Vec3<T> normal;  ///< outward, world frame
  T offset;        ///< m
};

/// The half-space `plane` (body frame) of a body at `pose`, in the world frame.
template <Scalar T>
[[nodiscard]] WorldPlane<T> world_plane(const HalfSpace<T>& plane, const Pose<T>& pose) {
  const Vec3<T> n = pose.rotation * plane.normal;
  return {n, plane.offset + n.dot(pose.position)};
}

/// Whether a box can touch the half-space {n.r <= offset} (world; offset in m), within the margin
/// already in the box: its lowest corner along n.
template <Scalar T>
[[nodiscard]] bool touches_half_space(const Aabb<T>& box, const Vec3<T>& n, T offset) {
  Vec3<T> corner;
  for (int k = 0; k < 3; ++k) corner[k] = n[k] >= T(0) ? box.lo[k] : box.hi[k];
  return n.dot(corner) <= offset;
}

}  // namespace rigid
