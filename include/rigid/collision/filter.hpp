#pragma once
/// @file
/// The collision filter, groups and masks, shared by every broad phase: two bodies may collide
/// only if each one's mask has a group of the other. Standard library only, so that a broad
/// phase without FCL (collision/aabb_tree.hpp) filters by the same type.

#include <cstdint>
#include <limits>

namespace rigid {

/// Collision groups and masks: two bodies may collide if each one's mask has a group of the other.
struct CollisionFilter {
  std::uint32_t group = 1;                                      ///< the groups this body is in
  std::uint32_t mask = std::numeric_limits<std::uint32_t>::max();  ///< the groups it collides with
  /// This mask has one of other's groups.
  [[nodiscard]] bool accepts(const CollisionFilter& other) const { return (mask & other.group) != 0; }
  /// In every group, colliding with every group: what a query uses unless told otherwise.
  [[nodiscard]] static constexpr CollisionFilter everything() {
    return {std::numeric_limits<std::uint32_t>::max(), std::numeric_limits<std::uint32_t>::max()};
  }
};

/// Both filters accept each other: the rule every pair and every query obeys.
[[nodiscard]] inline bool filters_accept(const CollisionFilter& x, const CollisionFilter& y) {
  return x.accepts(y) && y.accepts(x);
}

}  // namespace rigid
