#pragma once
/// @file
/// Point queries against a World: the closest surface point of one body to a world point with
/// its signed distance and outward normal (closest_point, exact per shape: point_query.hpp), and
/// the body nearest a point within a distance (nearest_body), found through the broad phase's
/// tree (a box query about the point) and every half-space.

#include <optional>

#include "rigid/collision/point_query.hpp"
#include "rigid/world/queries/common.hpp"

namespace rigid {

/// A body's surface point nearest a query point.
template <Scalar T>
struct PointHit {
  /// The body (a live id of the world queried).
  BodyId body;
  /// Its surface point nearest the query point (world, m).
  Vec3<T> point_world = Vec3<T>::Zero();
  /// Its outward unit normal for the query point (world): towards the query point when outside.
  Vec3<T> normal_world = Vec3<T>::UnitZ();
  /// The distance to the surface (m), negative when the query point is inside the body.
  T signed_distance{};
};

/// The surface point of body `id` nearest `point_world`, its outward normal and the signed
/// distance (negative inside; exact per shape, see collision/point_query.hpp; a mesh's sign
/// is its winding number's). Throws InvalidArgument, naming the value, for a non-finite point,
/// a stale or unknown id and a body without a shape.
template <typename W>
[[nodiscard]] PointHit<typename W::Scalar> closest_point(const W& world, BodyId id,
                                                         const Vec3<typename W::Scalar>& point_world) {
  detail::query::require_finite(point_world, "query point");
  const auto& shape = detail::query::shape_of(world, id);
  const auto p = closest_point(shape, world.pose(id), point_world);
  return {id, p.point_world, p.normal_world, p.signed_distance};
}

/// The body whose surface is nearest `point_world` (the least signed distance, so a body the
/// point is inside comes first) among those within `max_distance` (m) of it that `options`
/// admits; none if there is none. Of two at the same distance, the lower id. Throws
/// InvalidArgument, naming the value, for a non-finite point and a max_distance that is
/// negative or not finite.
template <typename W>
[[nodiscard]] std::optional<PointHit<typename W::Scalar>> nearest_body(const W& world,
                                                                       const Vec3<typename W::Scalar>& point_world,
                                                                       typename W::Scalar max_distance,
                                                                       const QueryFilter& options = {}) {
  using T = typename W::Scalar;
  detail::query::require_finite(point_world, "query point");
  detail::query::require_non_negative(max_distance, "nearest body max distance");
  const Vec3<T> reach = Vec3<T>::Constant(max_distance);
  std::optional<PointHit<T>> best;
  detail::query::for_each_candidate(world, Aabb<T>{point_world - reach, point_world + reach}, options, [&](BodyId id) {
    const auto p = closest_point(*world.shape(id), world.pose(id), point_world);
    if (p.signed_distance > max_distance) return;
    if (best && (p.signed_distance > best->signed_distance ||
                 (p.signed_distance == best->signed_distance && !(id < best->body))))
      return;
    best = PointHit<T>{id, p.point_world, p.normal_world, p.signed_distance};
  });
  return best;
}

}  // namespace rigid
