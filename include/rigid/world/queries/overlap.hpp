#pragma once
/// @file
/// Overlap queries against a World: the bodies a bounded shape at a pose touches, through the
/// broad phase's tree (a box query with the shape's box) and every half-space, then the exact
/// separation of collision/shape_cast.hpp (shape_gap) for each candidate; and the bodies a
/// point is in (the signed distance of collision/point_query.hpp).

#include <algorithm>
#include <vector>

#include "rigid/collision/point_query.hpp"
#include "rigid/collision/shape_cast.hpp"
#include "rigid/world/queries/common.hpp"

namespace rigid {

namespace detail::query {

// A Collider for a query shape, after checking it and its pose (InvalidArgument names them).
template <Scalar T>
[[nodiscard]] Collider<T> query_collider(const Shape<T>& shape, const Pose<T>& pose) {
  if (!is_bounded(shape)) throw InvalidArgument("a query shape must be bounded, got a half-space");
  require_valid_pose(pose, "query shape pose");
  return Collider<T>(shape);
}

}  // namespace detail::query

/// Every body that `shape` (bounded) at `pose` touches or overlaps, to within `tolerance` (m,
/// >= 0: separations up to it count), among those `options` admits, sorted by id. Throws
/// InvalidArgument, naming the value, for a half-space, an invalid pose and a tolerance that is
/// negative or not finite.
template <typename W>
[[nodiscard]] std::vector<BodyId> overlap(const W& world, const Shape<typename W::Scalar>& shape,
                                          const Pose<typename W::Scalar>& pose, const QueryFilter& options = {},
                                          typename W::Scalar tolerance = 0) {
  using T = typename W::Scalar;
  detail::query::require_non_negative(tolerance, "overlap tolerance");
  const Collider<T> query = detail::query::query_collider(shape, pose);
  std::vector<BodyId> found;
  detail::query::for_each_candidate(world, world_aabb(shape, pose, tolerance), options, [&](BodyId id) {
    if (shape_gap(query, pose, *world.shape(id), world.pose(id)).separation <= tolerance) found.push_back(id);
  });
  std::sort(found.begin(), found.end());
  return found;
}

/// Every body `point_world` is inside or on the surface of (signed distance <= 0; a mesh's
/// inside by its winding number), among those `options` admits, sorted by id. Throws
/// InvalidArgument, naming the value, for a non-finite point.
template <typename W>
[[nodiscard]] std::vector<BodyId> overlap_point(const W& world, const Vec3<typename W::Scalar>& point_world,
                                                const QueryFilter& options = {}) {
  using T = typename W::Scalar;
  detail::query::require_finite(point_world, "query point");
  std::vector<BodyId> found;
  detail::query::for_each_candidate(world, Aabb<T>{point_world, point_world}, options, [&](BodyId id) {
    if (closest_point(*world.shape(id), world.pose(id), point_world).signed_distance <= T(0)) found.push_back(id);
  });
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace rigid
