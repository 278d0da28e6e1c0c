#pragma once
/// @file
/// Shape casts against a World: a bounded shape swept along a straight line from a pose, the
/// first body it touches (cast_shape) or every body it would touch (cast_shape_all). The
/// candidates are the tree's leaves whose fat box the shape's box meets as it moves
/// (AabbTree::box_cast, nearest first, so a closest hit skips every box behind it), and every
/// half-space the swept box reaches; each is swept exactly by conservative advancement
/// (collision/shape_cast.hpp), so the answer is the loop over every body's.
///
/// A shape that starts touching or overlapping a body hits it at distance 0, with the
/// penetration normal (the deepest contact's, out of the body) and point; a caller that wants
/// to move out of a body it starts in skips it (QueryFilter::skip). The shape's orientation is
/// kept through the sweep.

#include <algorithm>
#include <optional>
#include <vector>

#include "rigid/world/queries/overlap.hpp"

namespace rigid {

/// Where a swept shape first touches a body (QueryHit: the distance is how far the shape moved
/// before it touched, the point the contact point on the body).
template <Scalar T>
using ShapeHit = QueryHit<T>;

namespace detail::query {

// Calls on_hit(ShapeHit, reach) for every body the sweep touches within reach, which on_hit
// returns, shortened for a closest hit.
template <typename W, typename OnHit>
void sweep(const W& world, const Shape<typename W::Scalar>& shape, const Pose<typename W::Scalar>& pose,
           const Vec3<typename W::Scalar>& direction, typename W::Scalar max_distance, const QueryFilter& options,
           const ShapeCastOptions<typename W::Scalar>& cast_options, OnHit&& on_hit) {
  using T = typename W::Scalar;
  const Collider<T> query = query_collider(shape, pose);
  const Vec3<T> u = unit_direction(direction, "shape cast direction");
  require_non_negative(max_distance, "shape cast max distance");
  T reach = max_distance;  // the sweep goes up to here: the nearest hit so far for a closest hit
  auto test = [&](BodyId id) {
    const auto hit = shape_cast(query, pose, u, reach, *world.shape(id), world.pose(id), cast_options);
    if (!hit) return;
    const T fraction = max_distance > T(0) ? std::min(hit->distance / max_distance, T(1)) : T(0);
    reach = on_hit(ShapeHit<T>{id, hit->distance, fraction, hit->point_world, hit->normal_world}, reach);
  };
  // Half-spaces first (a ground hit clips the tree walk), each if the swept box reaches it.
  const Aabb<T> a = world_aabb(shape, pose, T(0));
  const Vec3<T> sweep = max_distance * u;
  const Aabb<T> swept{a.lo.cwiseMin(a.lo + sweep), a.hi.cwiseMax(a.hi + sweep)};
  for_each_half_space(
      world, options, [&](const auto& plane) { return touches_half_space(swept, plane.normal, plane.offset); },
      [&](BodyId id) {
        test(id);
        return true;
      });
  // The tree nearest box first: a box the shape's box first touches beyond reach holds no nearer hit.
  world.broad_phase_tree().box_cast(
      a, sweep,
      [&](auto, BodyIndex index, T) -> T {
        const BodyId id = world.id(index);
        if (!(options.skip && options.skip(id))) test(id);
        return max_distance > T(0) ? reach / max_distance : std::numeric_limits<T>::infinity();
      },
      T(1), options.filter);
}

}  // namespace detail::query

/// The first body that `shape` (bounded) at `pose` touches when it moves by t direction, t in
/// [0, max_distance] (world frame, m; direction need not be unit, the orientation is kept),
/// among those `options` admits; none if it touches none. The distance is within
/// cast_options.tolerance of the exact first contact. Of two hits at the same distance, the
/// lower id. Throws InvalidArgument, naming the value, for a half-space, an invalid pose, a
/// non-finite or zero direction and a max_distance that is negative or not finite.
template <typename W>
[[nodiscard]] std::optional<ShapeHit<typename W::Scalar>> cast_shape(
    const W& world, const Shape<typename W::Scalar>& shape, const Pose<typename W::Scalar>& pose,
    const Vec3<typename W::Scalar>& direction, typename W::Scalar max_distance, const QueryFilter& options = {},
    const ShapeCastOptions<typename W::Scalar>& cast_options = {}) {
  using T = typename W::Scalar;
  std::optional<ShapeHit<T>> best;
  detail::query::sweep(world, shape, pose, direction, max_distance, options, cast_options,
                       [&](const ShapeHit<T>& hit, T reach) {
                         if (!best || hit.distance < best->distance ||
                             (hit.distance == best->distance && hit.body < best->body))
                           best = hit;
                         return std::min(reach, best->distance);
                       });
  return best;
}

/// Every body the swept shape touches (as cast_shape), each once with its first contact,
/// nearest first (ties by id). Throws as cast_shape.
template <typename W>
[[nodiscard]] std::vector<ShapeHit<typename W::Scalar>> cast_shape_all(
    const W& world, const Shape<typename W::Scalar>& shape, const Pose<typename W::Scalar>& pose,
    const Vec3<typename W::Scalar>& direction, typename W::Scalar max_distance, const QueryFilter& options = {},
    const ShapeCastOptions<typename W::Scalar>& cast_options = {}) {
  using T = typename W::Scalar;
  std::vector<ShapeHit<T>> hits;
  detail::query::sweep(world, shape, pose, direction, max_distance, options, cast_options,
                       [&](const ShapeHit<T>& hit, T reach) {
                         hits.push_back(hit);
                         return reach;
                       });
  std::sort(hits.begin(), hits.end(), [](const ShapeHit<T>& x, const ShapeHit<T>& y) {
    return x.distance != y.distance ? x.distance < y.distance : x.body < y.body;
  });
  return hits;
}

}  // namespace rigid
