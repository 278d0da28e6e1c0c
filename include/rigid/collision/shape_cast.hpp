#pragma once
/// @file
/// A bounded query shape against one target shape: their signed separation with the target's
/// outward normal and surface point (shape_gap), and the first contact of the query shape swept
/// along a straight line (shape_cast). Both are what the world's overlap and shape-cast queries
/// (world/queries/) ask of each candidate body.
///
/// Separation. Against a half-space, the query shape's lowest support point along the plane's
/// normal; for a query sphere, the exact closest point of the target (point_query.hpp) minus
/// the radius, for every target shape; otherwise FCL's GJK distance with its nearest points
/// (GST_LIBCCD, as everywhere in rigid), and when the shapes overlap the deepest contact of the
/// narrow phase, whose normal then is the penetration direction (from target to query). A
/// shape wholly inside a non-convex mesh, which FCL's triangles do not see, is found by the
/// winding number at its origin (point_query.hpp) and overlaps by minus its gap to the surface.
/// A compound, as query or target, is its children's: the separation of the nearest pair of
/// children (with no separating plane: a union of convex pieces is not convex), and the first
/// of the children's sweeps.
///
/// The sweep: conservative advancement along the translation (Mirtich 1996, as in
/// time_of_impact.hpp, restricted to a pure translation u, |u| = 1). Separated by d with the
/// separating plane of normal n (out of the target through its nearest point), a convex target
/// and the query shape cannot touch before the query shape has moved d / (-u . n): its point
/// nearest the plane is d away from it and closes in at -u . n per metre. Each step lands on a
/// lower bound of the contact distance, so the sweep never passes through a body; it stops when
/// the separation is within the tolerance, and reports that distance. A target that is not
/// convex (a mesh) has no separating plane, so its steps are d (no point moves faster than 1
/// per metre), except when the query starts apart from it: then the query shape is swept over
/// each of the mesh's triangles (convex each: a sphere by the triangle's exact closest point,
/// any other shape by GJK's distance to the triangle) and meets the first. For a sphere falling
/// onto a plane or a face it lands in one step; grazing approaches converge in a few. When
/// -u . n <= 0 the query shape moves away from the plane and
/// can never reach a convex target: a miss.
///
/// A query shape that starts within the tolerance of the target (touching or overlapping) hits
/// at distance 0, with the penetration normal (the normal of the deepest contact) and point.
/// Where the distance comes from GJK (neither a query sphere nor a half-space target) the hit's
/// normal and point are those 1 um (or 1000 tolerances) before the contact, where GJK's
/// nearest points still have a direction; the target's point moves by about that much.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <fcl/narrowphase/detail/gjk_solver_libccd.h>

#include "rigid/collision/narrow_phase.hpp"
#include "rigid/collision/point_query.hpp"
#include "rigid/world/broad_phase.hpp"

namespace rigid {

/// How far a query shape is from a target shape, and where.
template <Scalar T>
struct ShapeGap {
  /// The distance between the shapes (m), minus the penetration depth when they overlap.
  T separation{};
  /// The target's surface point nearest the query shape, or the deepest contact's point when
  /// they overlap (world, m).
  Vec3<T> point_world = Vec3<T>::Zero();
  /// Unit, out of the target towards the query shape (the contact normal with the target as B).
  Vec3<T> normal_world = Vec3<T>::UnitZ();
  /// The plane through point_world with normal_world separates the shapes (a convex target).
  bool separating_plane = false;
};

/// Where a swept query shape first touches a target.
template <Scalar T>
struct ShapeCastContact {
  /// How far the query shape moved along the unit direction before it touched (m).
  T distance{};
  /// The contact point on the target (world, m).
  Vec3<T> point_world = Vec3<T>::Zero();
  /// The target's outward unit normal there (world), towards the query shape.
  Vec3<T> normal_world = Vec3<T>::UnitZ();
};

/// The limits of a sweep.
template <Scalar T>
struct ShapeCastOptions {
  /// m: surfaces this close count as touching (the sweep's distance is within it of the exact
  /// contact, over -u . n). Raised to 64 ulps of the scene's scale for a coarse scalar.
  T tolerance = T(1e-9);
  /// Advancement steps before the sweep stops: within 1 um (or 1000 tolerances) of the target
  /// it reports where it has got to as the contact, further away a miss.
  int max_iterations = 64;
};

namespace detail::cast {

// FCL geometry for a target shape. Primitive geometry is cheap to build; a hull's or mesh's is
// kept per thread for the last few shapes seen, keyed by the address of their shared data (the
// cached collider holds that data, so the address cannot be reused while it is cached).
template <Scalar T>
[[nodiscard]] std::shared_ptr<const Collider<T>> collider_for(const Shape<T>& shape) {
  const void* key = nullptr;
  if (const auto* h = std::get_if<ConvexHull<T>>(&shape)) key = h->data.get();
  if (const auto* m = std::get_if<Mesh<T>>(&shape)) key = m->data.get();
  if (!key) return std::make_shared<const Collider<T>>(shape);
  constexpr std::size_t capacity = 64;
  thread_local std::vector<std::pair<const void*, std::shared_ptr<const Collider<T>>>> cache;
  for (const auto& [k, c] : cache)
    if (k == key) return c;
  if (cache.size() == capacity) cache.erase(cache.begin());
  cache.emplace_back(key, std::make_shared<const Collider<T>>(shape));
  return cache.back().second;
}

template <Scalar T>
[[nodiscard]] T tolerance_for(const ShapeCastOptions<T>& options, T scale) {
  return std::max(options.tolerance, T(64) * std::numeric_limits<T>::epsilon() * (T(1) + scale));
}

// A sphere (radius r, centre c0 + t u, body frame of the mesh) swept over each triangle of a
// mesh that is not convex: each triangle is convex, so conservative advancement with the exact
// closest point of the triangle lands on its first contact, and the mesh's is the first of
// theirs. Triangles whose box the swept sphere's box misses are skipped.
template <Scalar T>
[[nodiscard]] std::optional<ShapeCastContact<T>> sphere_on_triangles(T r, const Vec3<T>& c0, const Vec3<T>& u,
                                                                     T max_distance, const TriangleMesh<T>& m,
                                                                     T tol, int max_iterations) {
  const Vec3<T> end = c0 + max_distance * u;
  const Vec3<T> lo = c0.cwiseMin(end).array() - r, hi = c0.cwiseMax(end).array() + r;
  std::optional<ShapeCastContact<T>> best;
  T reach = max_distance;
  for (const auto& tri : m.triangles) {
    const Vec3<T>& a = m.vertices[tri[0]];
    const Vec3<T>& b = m.vertices[tri[1]];
    const Vec3<T>& c = m.vertices[tri[2]];
    if ((a.cwiseMax(b).cwiseMax(c).array() < lo.array()).any() || (a.cwiseMin(b).cwiseMin(c).array() > hi.array()).any())
      continue;
    T t = 0;
    for (int it = 0; it < max_iterations; ++it) {
      const Vec3<T> p = c0 + t * u;
      bool interior = false;
      const Vec3<T> q = closest_on_triangle(p, a, b, c, interior);
      const Vec3<T> v = p - q;
      const T len = v.norm();
      if (len - r <= tol) {
        const Vec3<T> face = (b - a).cross(c - a);
        const Vec3<T> n = len > T(0) ? Vec3<T>(v / len) : Vec3<T>(face.normalized());
        best = ShapeCastContact<T>{t, q, n};
        reach = t;
        break;
      }
      const T rate = -u.dot(v / len);
      if (!(rate > T(0))) break;  // leaving the triangle's separating plane
      t += (len - r) / rate;
      if (t > reach) break;
    }
  }
  return best;
}

// The distance from a convex query shape at tf to the triangle (a, b, c) (world), by GJK
// (libccd, as everywhere in rigid), with the nearest points on each; false if they intersect.
template <Scalar T>
[[nodiscard]] bool triangle_gap(const Collider<T>& query, const fcl::Transform3d& tf, const fcl::Vector3d& a,
                                const fcl::Vector3d& b, const fcl::Vector3d& c, double& d, fcl::Vector3d& on_query,
                                fcl::Vector3d& on_triangle) {
  static const fcl::detail::GJKSolver_libccd<double> solver;
  const fcl::CollisionGeometryd* g = query.geometry().get();
  const auto gap = [&](const auto& shape) { return solver.shapeTriangleDistance(shape, tf, a, b, c, &d, &on_query, &on_triangle); };
  switch (query.kind()) {
    case ShapeKind::sphere: return gap(*static_cast<const fcl::Sphered*>(g));
    case ShapeKind::box: return gap(*static_cast<const fcl::Boxd*>(g));
    case ShapeKind::capsule: return gap(*static_cast<const fcl::Capsuled*>(g));
    case ShapeKind::cylinder: return gap(*static_cast<const fcl::Cylinderd*>(g));
    case ShapeKind::convex_hull: return gap(*static_cast<const fcl::Convexd*>(g));
    case ShapeKind::mesh:
      if (!query.convex()) throw InvalidArgument("shape cast: a query mesh must be convex");
      return gap(*static_cast<const fcl::Convexd*>(g));
    default: throw InvalidArgument("shape cast: the query shape must be bounded and not a compound here");
  }
}

// A convex query shape swept from `start` along u over each triangle of a mesh that is not
// convex (at target_pose), as sphere_on_triangles does for a sphere: conservative advancement
// with each triangle's separating plane (the pair's nearest points) lands on its first contact
// at the rate the gap closes, where steps of the mesh's gap alone crawl at a grazing angle; the
// mesh's contact is the first of theirs. Triangles whose box the swept box misses are skipped.
// The normal is the last one taken while the gap was clear (GJK's nearest points lose their
// direction at touching).
template <Scalar T>
[[nodiscard]] std::optional<ShapeCastContact<T>> shape_on_triangles(const Collider<T>& query, const Pose<T>& start,
                                                                    const Vec3<T>& u, T max_distance,
                                                                    const TriangleMesh<T>& m, const Pose<T>& target_pose,
                                                                    T tol, int max_iterations) {
  const Aabb<T> b0 = world_aabb(query.shape(), start, tol);
  const Aabb<T> b1 = world_aabb(query.shape(), Pose<T>{Vec3<T>(start.position + max_distance * u), start.rotation}, tol);
  const Vec3<T> lo = b0.lo.cwiseMin(b1.lo), hi = b0.hi.cwiseMax(b1.hi);
  std::optional<ShapeCastContact<T>> best;
  T reach = max_distance;
  for (const auto& tri : m.triangles) {
    const Vec3<T> a = target_pose.to_world(m.vertices[tri[0]]);
    const Vec3<T> b = target_pose.to_world(m.vertices[tri[1]]);
    const Vec3<T> c = target_pose.to_world(m.vertices[tri[2]]);
    if ((a.cwiseMax(b).cwiseMax(c).array() < lo.array()).any() || (a.cwiseMin(b).cwiseMin(c).array() > hi.array()).any())
      continue;
    const fcl::Vector3d fa = to_fcl(a), fb = to_fcl(b), fc = to_fcl(c);
    const Vec3<T> face = (b - a).cross(c - a);
    Vec3<T> n = face.norm() > T(0) ? Vec3<T>(face.normalized()) : Vec3<T>::UnitZ();
    Vec3<T> point = a;
    T t = 0;
    for (int it = 0; it < max_iterations; ++it) {
      double d = 0;
      fcl::Vector3d on_query, on_triangle;
      const Pose<T> at{Vec3<T>(start.position + t * u), start.rotation};
      const bool apart = triangle_gap(query, to_fcl(at), fa, fb, fc, d, on_query, on_triangle);
      const fcl::Vector3d gap = on_query - on_triangle;
      if (!apart || !(T(d) > tol) || !(gap.norm() > 0.0)) {
        if (t < reach) best = ShapeCastContact<T>{t, point, n}, reach = t;
        break;
      }
      n = (gap / gap.norm()).cast<T>();
      point = on_triangle.cast<T>();
      const T rate = -u.dot(n);
      if (!(rate > T(0))) break;  // leaving the triangle's separating plane
      t += T(d) / rate;
      if (t > reach) break;
    }
  }
  return best;
}

}  // namespace detail::cast

/// The separation of `query` (a Collider of a bounded shape) at `query_pose` from `target` at
/// `target_pose`, with the target's nearest point and outward normal (see the file comment).
template <Scalar T>
[[nodiscard]] ShapeGap<T> shape_gap(const Collider<T>& query, const Pose<T>& query_pose, const Shape<T>& target,
                                    const Pose<T>& target_pose) {
  // A compound, as query or target: the nearest pair of children. The union of convex pieces
  // has no separating plane.
  if (const auto* c = std::get_if<Compound<T>>(&target)) {
    ShapeGap<T> best;
    best.separation = std::numeric_limits<T>::infinity();
    for (const CompoundChild<T>& child : c->data->children) {
      const ShapeGap<T> g = shape_gap(query, query_pose, child.shape, child.pose.moved_by(target_pose));
      if (g.separation < best.separation) best = g;
    }
    best.separating_plane = false;
    return best;
  }
  if (query.compound()) {
    ShapeGap<T> best;
    best.separation = std::numeric_limits<T>::infinity();
    for (const auto& child : query.children()) {
      const ShapeGap<T> g = shape_gap(child.collider, child.pose.moved_by(query_pose), target, target_pose);
      if (g.separation < best.separation) best = g;
    }
    best.separating_plane = false;
    return best;
  }
  ShapeGap<T> g;
  if (const auto* h = std::get_if<HalfSpace<T>>(&target)) {
    const WorldPlane<T> plane = world_plane(*h, target_pose);
    const Vec3<T> lowest =
        query_pose.to_world(support<T>(query.shape(), Vec3<T>(-(query_pose.rotation.transpose() * plane.normal))));
    g.separation = plane.normal.dot(lowest) - plane.offset;
    g.point_world = lowest - g.separation * plane.normal;
    g.normal_world = plane.normal;
    g.separating_plane = true;
    return g;
  }
  if (const auto* s = std::get_if<Sphere<T>>(&query.shape())) {
    const PointProjection<T> p = closest_point(target, target_pose, query_pose.position);
    g.separation = p.signed_distance - s->radius;
    g.point_world = p.point_world;
    g.normal_world = p.normal_world;
    // A mesh's convexity is its collider's (cached per mesh, so asked once).
    g.separating_plane = !std::holds_alternative<Mesh<T>>(target) || detail::cast::collider_for(target)->convex();
    return g;
  }
  const auto body = detail::cast::collider_for(target);
  fcl::DistanceRequestd request(/*enable_nearest_points=*/true);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = 1e-12;
  fcl::DistanceResultd result;
  const double d = fcl::distance(query.geometry().get(), detail::to_fcl(query_pose), body->geometry().get(),
                                 detail::to_fcl(target_pose), request, result);
  const bool o1_is_query = query.geometry() == body->geometry() || result.o1 == query.geometry().get();
  const fcl::Vector3d on_query = result.nearest_points[o1_is_query ? 0 : 1];
  const fcl::Vector3d on_target = result.nearest_points[o1_is_query ? 1 : 0];
  const fcl::Vector3d gap = on_query - on_target;
  if (std::isfinite(d) && d > 0.0 && gap.norm() > 0.0 && on_target.allFinite()) {
    g.separation = T(d);
    g.point_world = on_target.cast<T>();
    g.normal_world = (gap / gap.norm()).cast<T>();
    g.separating_plane = body->convex();
    // FCL sees a non-convex mesh as its triangles: a shape wholly inside it crosses none and
    // is "apart". Its origin's winding number tells; then it overlaps by at least the gap to
    // the surface, which it would cross leaving towards the nearest surface point.
    if (!body->convex() && closest_point(target, target_pose, query_pose.position).signed_distance < T(0)) {
      g.separation = -g.separation;
      g.normal_world = -g.normal_world;
      g.separating_plane = false;
    }
    return g;
  }
  // Touching or overlapping: the narrow phase's deepest contact (normal from target to query).
  thread_local std::vector<Contact<T>> scratch;
  scratch.clear();
  ContactOptions<T> contact_options;
  contact_options.margin = T(0);
  append_contacts(query, query_pose, 0, *body, target_pose, 1, scratch, contact_options);
  g.separation = T(0);
  g.point_world = on_target.allFinite() ? Vec3<T>(on_target.cast<T>()) : target_pose.position;
  const Vec3<T> apart = query_pose.position - target_pose.position;
  g.normal_world = apart.norm() > T(0) ? Vec3<T>(apart.normalized()) : Vec3<T>::UnitZ();
  const auto deepest = std::max_element(scratch.begin(), scratch.end(),
                                        [](const Contact<T>& x, const Contact<T>& y) { return x.depth < y.depth; });
  if (deepest != scratch.end()) {
    g.separation = -deepest->depth;
    g.point_world = deepest->point_world;
    g.normal_world = deepest->normal_world;
  }
  return g;
}

/// Sweeps `query` (a Collider of a bounded shape) from `start` along unit `direction` (world)
/// up to `max_distance` (m) against `target` at `target_pose`: the first contact, or none (see
/// the file comment). Inputs are the caller's to check (the world queries check them once).
template <Scalar T>
[[nodiscard]] std::optional<ShapeCastContact<T>> shape_cast(const Collider<T>& query, const Pose<T>& start,
                                                            const Vec3<T>& direction, T max_distance,
                                                            const Shape<T>& target, const Pose<T>& target_pose,
                                                            const ShapeCastOptions<T>& options = {}) {
  // A compound, as target or query: the first of its children's sweeps (each child convex, or
  // a mesh with its own rule), each cast only as far as the nearest hit so far.
  if (const auto* c = std::get_if<Compound<T>>(&target)) {
    std::optional<ShapeCastContact<T>> best;
    for (const CompoundChild<T>& child : c->data->children) {
      const auto hit = shape_cast(query, start, direction, best ? best->distance : max_distance, child.shape,
                                  child.pose.moved_by(target_pose), options);
      if (hit && (!best || hit->distance < best->distance)) best = hit;
    }
    return best;
  }
  if (query.compound()) {
    std::optional<ShapeCastContact<T>> best;
    for (const auto& child : query.children()) {
      const auto hit = shape_cast(child.collider, child.pose.moved_by(start), direction,
                                  best ? best->distance : max_distance, target, target_pose, options);
      if (hit && (!best || hit->distance < best->distance)) best = hit;
    }
    return best;
  }
  // Not scaled by max_distance: a closest-hit query shortens it, and must stop where a loop
  // over every body would.
  const T tol = detail::cast::tolerance_for(options, start.position.norm() + target_pose.position.norm());
  const bool exact = std::holds_alternative<Sphere<T>>(query.shape()) || std::holds_alternative<HalfSpace<T>>(target);
  T t = 0;
  Pose<T> at = start;
  for (int it = 0;; ++it) {
    at.position = start.position + t * direction;
    const ShapeGap<T> g = shape_gap(query, at, target, target_pose);
    const bool last = it + 1 >= options.max_iterations;
    // Where GJK's distance is used, a gap this small is within its accuracy: the contact.
    const T near = T(1e-6) + T(1000) * tol;
    // Out of steps and still clearly apart (steps of the gap alone along a mesh it never
    // meets): a miss, not a contact it has not reached.
    if (last && g.separation > near) return std::nullopt;
    const auto contact = [&]() -> ShapeCastContact<T> {
      if (exact || t == T(0)) return ShapeCastContact<T>{t, g.point_world, g.normal_world};
      // GJK's nearest points lose their direction as the gap closes (and at touching have
      // none): the normal and point are taken a little way back, where the gap is clear.
      const T back = std::min(t, std::max(T(1e-6), T(1000) * tol));
      at.position = start.position + (t - back) * direction;
      const ShapeGap<T> clear = shape_gap(query, at, target, target_pose);
      return ShapeCastContact<T>{t, clear.point_world, clear.normal_world};
    };
    if (g.separation <= tol || last) return contact();
    if (t == T(0) && !g.separating_plane) {
      const auto* sphere = std::get_if<Sphere<T>>(&query.shape());
      const auto* mesh = std::get_if<Mesh<T>>(&target);
      // Apart at the start from a mesh that is not convex: the sweep is the first of the
      // triangles' sweeps (each triangle convex).
      if (sphere && mesh) {
        const auto c = detail::cast::sphere_on_triangles(sphere->radius, target_pose.to_body(start.position),
                                                         Vec3<T>(target_pose.rotation.transpose() * direction),
                                                         max_distance, *mesh->data, tol, options.max_iterations);
        if (!c) return std::nullopt;
        return ShapeCastContact<T>{c->distance, target_pose.to_world(c->point_world), target_pose.rotation * c->normal_world};
      }
      if (mesh) return detail::cast::shape_on_triangles(query, start, direction, max_distance, *mesh->data, target_pose, tol,
                                                        options.max_iterations);
    }
    const T rate = g.separating_plane ? -direction.dot(g.normal_world) : T(1);
    if (!(rate > T(0))) {
      // A normal that turned away within GJK's accuracy of the target is GJK's lost direction
      // at touching (seen: 1.8e-9 m apart with the normal reversed), not the shape leaving.
      if (!exact && t > T(0) && g.separation <= near) return contact();
      return std::nullopt;  // leaving the separating plane: never meets it
    }
    t += g.separation / rate;
    if (t > max_distance) return std::nullopt;
  }
}

}  // namespace rigid
