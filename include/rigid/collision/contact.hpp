#pragma once
/// @file
/// One contact point between two bodies, in the convention of docs/conventions.md ("The contact
/// convention"): the normal is a
/// unit vector pointing from body B towards body A, and depth >= 0 is the penetration along it.
/// This header needs only Eigen, so the response code can use contacts without FCL.

#include <cstdint>

#include "rigid/math/types.hpp"

namespace rigid {

/// A body's index: its slot in a World (World::id turns it into the body's BodyId, which also
/// knows when it is stale), or the label a BroadPhase or AabbTree was given for it.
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
};

}  // namespace rigid
