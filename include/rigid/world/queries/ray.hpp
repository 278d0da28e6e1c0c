#pragma once
/// @file
/// Ray casts against a World's bodies: the closest hit, every hit, any hit. Each walks the
/// broad phase's AABB tree (World::broad_phase_tree(), nearest box first) and casts the exact
/// ray of collision/ray_cast.hpp against the shape of each body whose box the ray enters;
/// half-spaces, which the tree does not hold, are each tested directly. The answer is the one
/// a loop over every body would give (the tree only skips bodies the ray cannot reach), for
/// sleeping bodies as for awake ones; the tree's boxes hold every body where it is now
/// (stages/find_pairs.hpp, PairFinder::cover), so a query between steps sees the world as its
/// states say. A body is hit where the ray enters its shape; a ray that starts inside a body
/// passes through it (the rule of ray_cast.hpp).
///
/// Cost: a closest hit walks O(log n) boxes when it hits near its start, since every box
/// behind the nearest hit so far is skipped; every hit or a miss walks the boxes along the
/// whole ray. A mesh costs its triangle count per body entered.

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "rigid/collision/ray_cast.hpp"
#include "rigid/error.hpp"
#include "rigid/world/queries/common.hpp"

namespace rigid {

/// Where a ray enters a body (QueryHit: the distance is along the ray from its origin, the
/// point where the ray enters, the normal the body's there).
template <Scalar T>
using RayHit = QueryHit<T>;

namespace detail::query {

// The unit direction of a ray query, after checking its input (InvalidArgument names the value).
template <Scalar T>
[[nodiscard]] Vec3<T> checked_direction(const Vec3<T>& origin, const Vec3<T>& direction, T max_distance) {
  detail::ray::require_finite_origin(origin);
  const Vec3<T> unit = unit_direction(direction, "ray direction");
  require_non_negative(max_distance, "ray max distance");
  return unit;
}

// Calls on_hit(RayHit) for every hit within reach(), which on_hit may shorten (a closest hit)
// or set to a negative value to stop (any hit); reach() starts at max_distance.
template <typename W, typename OnHit>
void cast(const W& world, const Vec3<typename W::Scalar>& origin, const Vec3<typename W::Scalar>& direction,
          typename W::Scalar max_distance, const QueryFilter& options, OnHit&& on_hit) {
  using T = typename W::Scalar;
  const Vec3<T> d = checked_direction(origin, direction, max_distance);
  T reach = max_distance;  // the ray is cast up to here: the nearest hit so far for a closest hit
  auto test = [&](BodyId id) {
    const auto hit = detail::ray::cast_checked<T>(*world.shape(id), world.pose(id), origin, d, reach);
    if (!hit) return;
    const T fraction = max_distance > T(0) ? std::min(hit->distance / max_distance, T(1)) : T(0);
    reach = on_hit(RayHit<T>{id, hit->distance, fraction, hit->point_world, hit->normal_world}, reach);
  };
  // Half-spaces first: a ground hit clips the tree walk of a closest-hit query.
  for_each_half_space(
      world, options, [](const auto&) { return true; },
      [&](BodyId id) {
        test(id);
        return reach >= T(0);
      });
  if (reach < T(0)) return;
  const Vec3<T> end = origin + max_distance * d;
  world.broad_phase_tree().ray_cast(
      origin, end,
      [&](auto, BodyIndex index, T) -> T {
        const BodyId id = world.id(index);
        if (!(options.skip && options.skip(id))) test(id);
        if (reach < T(0)) return T(0);  // stop
        // The tree clips by fraction of the segment; a box entered beyond reach holds no nearer hit.
        return max_distance > T(0) ? reach / max_distance : std::numeric_limits<T>::infinity();
      },
      T(1), options.filter);
}

}  // namespace detail::query

/// The nearest body the ray origin + t direction, t in [0, max_distance], enters (world frame,
/// m; direction need not be unit), among those `options` admits; none if it enters none. Of
/// two hits at the same distance either may be returned. Throws InvalidArgument, naming the
/// value, for a non-finite origin or direction, a zero direction and a max_distance that is
/// negative or not finite.
template <typename W>
[[nodiscard]] std::optional<RayHit<typename W::Scalar>> cast_ray(const W& world,
                                                                 const Vec3<typename W::Scalar>& origin,
                                                                 const Vec3<typename W::Scalar>& direction,
                                                                 typename W::Scalar max_distance,
                                                                 const QueryFilter& options = {}) {
  using T = typename W::Scalar;
  std::optional<RayHit<T>> best;
  detail::query::cast(world, origin, direction, max_distance, options, [&](const RayHit<T>& hit, T reach) {
    if (!best || hit.distance < best->distance) best = hit;
    return std::min(reach, best->distance);
  });
  return best;
}

/// Every body the ray enters (as cast_ray), each once, nearest first (ties by body id). Throws
/// as cast_ray.
template <typename W>
[[nodiscard]] std::vector<RayHit<typename W::Scalar>> cast_ray_all(const W& world,
                                                                   const Vec3<typename W::Scalar>& origin,
                                                                   const Vec3<typename W::Scalar>& direction,
                                                                   typename W::Scalar max_distance,
                                                                   const QueryFilter& options = {}) {
  using T = typename W::Scalar;
  std::vector<RayHit<T>> hits;
  detail::query::cast(world, origin, direction, max_distance, options, [&](const RayHit<T>& hit, T reach) {
    hits.push_back(hit);
    return reach;
  });
  std::sort(hits.begin(), hits.end(), [](const RayHit<T>& x, const RayHit<T>& y) {
    return x.distance != y.distance ? x.distance < y.distance : x.body < y.body;
  });
  return hits;
}

/// Some body the ray enters (as cast_ray), not necessarily the nearest: the query stops at the
/// first hit it finds (a line-of-sight test). Throws as cast_ray.
template <typename W>
[[nodiscard]] std::optional<RayHit<typename W::Scalar>> cast_ray_any(const W& world,
                                                                     const Vec3<typename W::Scalar>& origin,
                                                                     const Vec3<typename W::Scalar>& direction,
                                                                     typename W::Scalar max_distance,
                                                                     const QueryFilter& options = {}) {
  using T = typename W::Scalar;
  std::optional<RayHit<T>> found;
  detail::query::cast(world, origin, direction, max_distance, options, [&](const RayHit<T>& hit, T) {
    found = hit;
    return T(-1);
  });
  return found;
}

}  // namespace rigid
