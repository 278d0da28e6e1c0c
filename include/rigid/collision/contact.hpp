#pragma once
/// @file
/// One contact point between two bodies, in the convention of docs/conventions.md ("The contact
/// convention"): the normal is a
/// unit vector pointing from body B towards body A, and depth >= 0 is the penetration along it.
/// This header needs only Eigen, so the response code can use contacts without FCL.

#include <cstdint>

#include "rigid/math/types.hpp"

namespace rigid {

/// A body's index: its slot in a World (World::id turns it into the body's BodyIndex, which also
/// knows when it is stale), or the label an AabbTree was given for it.
using BodyIndex = std::uint32_t;

/// One contact point: normal from B towards A, depth >= 0 (docs/conventions.md).
template <Scalar T>
struct Contact {
  /// Body A, the one the normal points towards.
  BodyIndex body_a{};
  /// Body B.
  BodyIndex body_b{};
  /// The contact point (world frame, m).
  Vec3<T> point_world = Vec3<T>::Zero();
  Vec3<T> normal_world = Vec3<T>::UnitZ();  ///< unit, from B towards A
  T depth{};                                ///< >= 0
  // Signed distance of the surfaces along the normal: -depth when they overlap, the gap when a
  // detector reports surfaces that are apart but within its margin (speculative contacts).
  /// Signed distance of the surfaces along the normal (m): -depth when they overlap, the gap
  /// when a detector reports surfaces that are apart but within its margin (speculative contacts).
  T separation{};
  /// A key of the pair of features that produced this point, stable from step to step while
  /// the same features touch and unique within one pair's contacts; 0 when the kernel gives
  /// none (match by position then). Box-box (box_box.hpp) packs the reference and incident
  /// faces and the clipped vertex, edge crossing or corner; a shape against a half-space gives
  /// its vertex (box corner, hull vertex, cylinder rim point, capsule end) + 1; a sphere's (or
  /// capsule-capsule's) point 1 (2 for the second of a parallel pair), a sphere on a mesh its
  /// triangle + 1.
  std::uint32_t feature = 0;
};

}  // namespace rigid
