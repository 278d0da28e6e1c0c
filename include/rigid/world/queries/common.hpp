#pragma once
/// @file
/// What every scene query shares: the options that say which bodies it considers (QueryFilter),
/// the checks of its input, and the walk over the candidates a world box may touch (the broad
/// phase's tree for the bounded bodies, each half-space directly).

#include <cmath>
#include <functional>
#include <string_view>

#include "rigid/collision/filter.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/error.hpp"
#include "rigid/world/body_id.hpp"
#include "rigid/world/broad_phase.hpp"

namespace rigid {

/// Which bodies a scene query considers: those its filter accepts (filters_accept: each one's
/// mask has a group of the other) and that skip, if set, does not reject. Every query of
/// world/queries.hpp takes one.
struct QueryFilter {
  /// The query's own groups and mask; by default it meets every body with a group and a mask.
  CollisionFilter filter = CollisionFilter::everything();
  /// Returns true for a body the query passes over (the caster's own body, say); empty: none
  /// skipped. Called at most once per body the query reaches, never with a stale id.
  std::function<bool(BodyId)> skip;
};

/// The options of a ray query: the same as every query's (its name before the other queries).
using RayQuery = QueryFilter;

/// Where a ray (RayHit) or a swept shape (ShapeHit) first touches a body.
template <Scalar T>
struct QueryHit {
  /// The body hit (a live id of the world queried).
  BodyId body;
  /// How far the ray or the swept shape travelled to the hit (m), in [0, max_distance].
  T distance{};
  /// distance / max_distance, in [0, 1] (0 when max_distance is 0).
  T fraction{};
  /// The hit point on the body (world frame, m).
  Vec3<T> point_world = Vec3<T>::Zero();
  /// The body's outward unit normal at the hit (world frame): the contact normal with the
  /// body hit as B (collision/contact.hpp), pointing out of it towards the ray's or the cast
  /// shape's side.
  Vec3<T> normal_world = Vec3<T>::UnitZ();
};

namespace detail::query {

template <Scalar T>
void require_finite(const Vec3<T>& v, std::string_view what) {
  if (!v.allFinite()) throw InvalidArgument(detail::concat(what, " must be finite, got (", v.transpose(), ")"));
}

template <Scalar T>
void require_non_negative(T value, std::string_view what) {
  if (!(value >= T(0)) || !std::isfinite(value))
    throw InvalidArgument(detail::concat(what, " must be finite and >= 0, got ", value));
}

// direction / |direction|; InvalidArgument for a non-finite or zero direction.
template <Scalar T>
[[nodiscard]] Vec3<T> unit_direction(const Vec3<T>& direction, std::string_view what) {
  const T length = direction.norm();
  if (!direction.allFinite() || !(length > T(0)) || !std::isfinite(length))
    throw InvalidArgument(detail::concat(what, " must be finite and non-zero, got (", direction.transpose(), ")"));
  return direction / length;
}

// The body of a live id, with its shape; InvalidArgument for a stale id or a body without one.
template <typename W>
[[nodiscard]] const auto& shape_of(const W& world, BodyId id) {
  const auto& shape = world.shape(id);  // throws InvalidArgument for an unknown or stale id
  if (!shape) throw InvalidArgument(detail::concat("body ", id, " has no collision shape to query"));
  return *shape;
}

// Calls f(BodyId) for every half-space the options admit (filter, then skip) and `reaches`
// accepts (given its world plane), until f returns false.
template <typename W, typename Reaches, typename F>
void for_each_half_space(const W& world, const QueryFilter& options, Reaches&& reaches, F&& f) {
  for (const BodyIndex index : world.half_spaces()) {
    const BodyId id = world.id(index);
    if (!filters_accept(options.filter, world.filter(id))) continue;
    const auto& h = std::get<HalfSpace<typename W::Scalar>>(*world.shape(id));
    if (!reaches(world_plane(h, world.pose(id)))) continue;
    if (options.skip && options.skip(id)) continue;
    if (!f(id)) return;
  }
}

// Calls f(BodyId) once for every body the options admit whose box may meet `box` (world): the
// tree's leaves whose fat box overlaps it and every half-space the box reaches.
template <typename W, typename F>
void for_each_candidate(const W& world, const Aabb<typename W::Scalar>& box, const QueryFilter& options, F&& f) {
  for_each_half_space(
      world, options, [&](const auto& plane) { return touches_half_space(box, plane.normal, plane.offset); },
      [&](BodyId id) {
        f(id);
        return true;
      });
  world.broad_phase_tree().query(
      box,
      [&](auto, BodyIndex index) {
        const BodyId id = world.id(index);
        if (options.skip && options.skip(id)) return;
        f(id);
      },
      options.filter);
}

}  // namespace detail::query
}  // namespace rigid
