#pragma once
/// @file
/// A ray against one shape at a pose, exactly (to round-off) for every shape: the distance
/// along the ray to the first point where it enters the shape, and the shape's outward unit
/// normal there (world frame), the convention of the contact normal with the shape as body B
/// (collision/contact.hpp): it points out of the shape, back towards the ray's side. Eigen only.
///
/// The ray is cast in body coordinates (o_b = R^T (o - x), d_b = R^T d: a rotation keeps
/// lengths, so distances along the ray are the same in both frames) and the normal turned back.
///
///   Sphere      the nearer root of |o + t d|^2 = r^2
///   Box         the slab method (Kay & Kajiya 1986): the last of the three entering slab
///               crossings, if it comes before the first leaving one
///   Capsule     the first entry into the union of its parts: the side of the cylinder
///               between the two hemisphere centres and the two end spheres
///   Cylinder    the slab of its caps intersected with the infinite cylinder of its side
///   HalfSpace   the plane n . r = offset, crossed from its outer side
///   ConvexHull  Cyrus-Beck clipping against the plane of every face
///   Mesh        every triangle (Moller & Trumbore 1997), front faces only; O(triangles):
///               a bounding volume tree over the triangles is a later optimisation
///   Compound    the nearest hit over its children, each by its own rule (so a ray starting
///               inside one child still enters a child it then meets)
///
/// A ray only hits a surface it enters. A ray that starts inside a solid shape (strictly: the
/// origin is not on the surface) reports no hit, as Box2D and Jolt do by default, so that a
/// ray cast from within a body finds what lies beyond it, not the body itself; a ray that
/// starts on the surface and points into the shape hits at distance 0. For a mesh this is
/// the one-sided rule: a triangle is hit only from the side its counter-clockwise winding
/// faces (from outside a closed mesh); a ray from inside a closed mesh hits nothing.
/// A ray that grazes a shape (tangent to a sphere, along a box face) counts as a hit where
/// round-off allows, at the touching point.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <variant>

#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/error.hpp"

namespace rigid {

/// Where a ray first enters a shape.
template <Scalar T>
struct ShapeRayHit {
  /// The distance along the ray from its origin to the hit (m), in [0, max_distance].
  T distance{};
  /// The hit point, origin + distance * direction (world frame, m).
  Vec3<T> point_world = Vec3<T>::Zero();
  /// The shape's outward unit normal at the hit (world frame): out of the shape hit.
  Vec3<T> normal_world = Vec3<T>::UnitZ();
};

namespace detail::ray {

// The hit in body coordinates: distance t and the outward normal (body frame, not yet unit
// for the hull and mesh faces).
template <Scalar T>
struct BodyHit {
  T t;
  Vec3<T> normal_body;
};

// The roots t0 <= t1 of a t^2 + 2 b t + c = 0 (a > 0), or none when they are complex. The
// form q = -(b + sign(b) sqrt(b^2 - a c)), roots q / a and c / q, never subtracts nearly
// equal numbers (Press et al., Numerical Recipes, 3rd ed., section 5.6).
template <Scalar T>
[[nodiscard]] bool quadratic_roots(T a, T b, T c, T& t0, T& t1) {
  const T disc = b * b - a * c;
  if (disc < T(0)) return false;
  const T q = -(b + std::copysign(std::sqrt(disc), b));
  if (q == T(0)) {  // b = 0 and a c = 0: c = 0, a double root at 0
    t0 = t1 = T(0);
    return true;
  }
  const T x = q / a, y = c / q;
  t0 = std::min(x, y);
  t1 = std::max(x, y);
  return true;
}

// A sphere of radius r about centre, entered by o + t d (|d| = 1) at t in [0, t_max].
template <Scalar T>
[[nodiscard]] std::optional<BodyHit<T>> sphere(const Vec3<T>& centre, T r, const Vec3<T>& o, const Vec3<T>& d,
                                               T t_max) {
  const Vec3<T> m = o - centre;
  const T c = m.squaredNorm() - r * r;
  if (c < T(0)) return std::nullopt;  // starts inside
  const T b = m.dot(d);
  if (b > T(0)) return std::nullopt;  // outside and moving away: both roots behind
  // b^2 - c = r^2 - |m - b d|^2 (the squared half chord): the second form keeps its digits
  // when the origin is far from the sphere (Haines et al., Ray Tracing Gems, ch. 7, 2019).
  const T chord2 = r * r - (m - b * d).squaredNorm();
  if (chord2 < T(0)) return std::nullopt;
  const T q = -b + std::sqrt(chord2);  // > 0 unless the origin is on the surface, tangent
  const T t = q > T(0) ? c / q : T(0);
  if (t > t_max) return std::nullopt;
  return BodyHit<T>{t, Vec3<T>((m + t * d) / r)};
}

template <Scalar T>
[[nodiscard]] std::optional<BodyHit<T>> box(const Box<T>& s, const Vec3<T>& o, const Vec3<T>& d, T t_max) {
  const Vec3<T> h = s.half_extents();
  T enter = -std::numeric_limits<T>::infinity(), leave = std::numeric_limits<T>::infinity();
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == T(0)) {
      if (std::abs(o[k]) > h[k]) return std::nullopt;  // parallel to the slab, outside it
      continue;
    }
    const T inv = T(1) / d[k];
    T t0 = (-h[k] - o[k]) * inv, t1 = (h[k] - o[k]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > enter) enter = t0, axis = k;
    leave = std::min(leave, t1);
  }
  if (axis < 0 || enter > leave || enter < T(0) || enter > t_max) return std::nullopt;
  Vec3<T> n = Vec3<T>::Zero();
  n[axis] = d[axis] > T(0) ? T(-1) : T(1);  // the face the ray enters faces against it
  return BodyHit<T>{enter, n};
}

template <Scalar T>
[[nodiscard]] std::optional<BodyHit<T>> capsule(const Capsule<T>& s, const Vec3<T>& o, const Vec3<T>& d, T t_max) {
  const T r = s.radius, half = s.cylinder_height / T(2);
  // Inside: within r of the axis segment.
  const Vec3<T> nearest(T(0), T(0), std::clamp(o.z(), -half, half));
  if ((o - nearest).squaredNorm() < r * r) return std::nullopt;
  // The origin is outside every part, so the first entry into the union is the first entry
  // into any part. A ray entering the cylinder through a cap disc is already in that end's
  // sphere (the disc is its equator), so the side and the two spheres suffice.
  std::optional<BodyHit<T>> best;
  const T a = d.x() * d.x() + d.y() * d.y();
  const T c = o.x() * o.x() + o.y() * o.y() - r * r;
  T t0{}, t1{};
  if (a > T(0) && c >= T(0) && quadratic_roots(a, o.x() * d.x() + o.y() * d.y(), c, t0, t1) && t0 >= T(0) &&
      t0 <= t_max) {
    const Vec3<T> p = o + t0 * d;
    if (std::abs(p.z()) <= half) best = BodyHit<T>{t0, Vec3<T>(p.x() / r, p.y() / r, T(0))};
  }
  for (const T z : {-half, half}) {
    const auto hit = sphere(Vec3<T>(T(0), T(0), z), r, o, d, best ? best->t : t_max);
    if (hit && (!best || hit->t < best->t)) best = hit;
  }
  return best;
}

template <Scalar T>
[[nodiscard]] std::optional<BodyHit<T>> cylinder(const Cylinder<T>& s, const Vec3<T>& o, const Vec3<T>& d, T t_max) {
  const T r = s.radius, half = s.height / T(2);
  // The cylinder is the slab |z| <= half intersected with the infinite cylinder x^2 + y^2 <= r^2:
  // the ray is inside both over the intersection of its two intervals.
  T z_enter = -std::numeric_limits<T>::infinity(), z_leave = std::numeric_limits<T>::infinity();
  if (d.z() == T(0)) {
    if (std::abs(o.z()) > half) return std::nullopt;
  } else {
    z_enter = (-half - o.z()) / d.z();
    z_leave = (half - o.z()) / d.z();
    if (z_enter > z_leave) std::swap(z_enter, z_leave);
  }
  T side_enter = -std::numeric_limits<T>::infinity(), side_leave = std::numeric_limits<T>::infinity();
  const T a = d.x() * d.x() + d.y() * d.y();
  const T c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a == T(0)) {
    if (c > T(0)) return std::nullopt;  // along the axis, outside the side
  } else if (!quadratic_roots(a, o.x() * d.x() + o.y() * d.y(), c, side_enter, side_leave)) {
    return std::nullopt;
  }
  const T enter = std::max(z_enter, side_enter), leave = std::min(z_leave, side_leave);
  if (enter > leave || enter < T(0) || enter > t_max) return std::nullopt;
  if (z_enter >= side_enter) return BodyHit<T>{enter, Vec3<T>(T(0), T(0), d.z() > T(0) ? T(-1) : T(1))};
  const Vec3<T> p = o + enter * d;
  return BodyHit<T>{enter, Vec3<T>(p.x() / r, p.y() / r, T(0))};
}

template <Scalar T>
[[nodiscard]] std::optional<BodyHit<T>> half_space(const HalfSpace<T>& s, const Vec3<T>& o, const Vec3<T>& d,
                                                   T t_max) {
  const T height = s.normal.dot(o) - s.offset;  // signed distance of the origin to the plane
  const T closing = -s.normal.dot(d);           // how fast the ray approaches it
  if (height < T(0) || !(closing > T(0))) return std::nullopt;
  const T t = height / closing;
  if (t > t_max) return std::nullopt;
  return BodyHit<T>{t, s.normal};
}

template <Scalar T>
[[nodiscard]] std::optional<BodyHit<T>> convex_hull(const ConvexHull<T>& s, const Vec3<T>& o, const Vec3<T>& d,
                                                    T t_max) {
  // Cyrus-Beck: the hull is the intersection of the half-spaces n . r <= n . a of its faces;
  // the ray is inside from the last plane it crosses inwards to the first it crosses outwards.
  T enter = -std::numeric_limits<T>::infinity(), leave = std::numeric_limits<T>::infinity();
  Vec3<T> n_enter = Vec3<T>::Zero();
  const auto& v = s.data->vertices;
  for (const auto& tri : s.data->triangles) {
    const Vec3<T> n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]);  // outward, |n| = 2 area
    const T height = n.dot(o - v[tri[0]]);                                   // scaled by |n|
    const T rate = n.dot(d);
    if (rate == T(0)) {
      if (height > T(0)) return std::nullopt;  // parallel to the face, outside it
      continue;
    }
    const T t = -height / rate;  // the scale |n| cancels
    if (rate < T(0)) {
      if (t > enter) enter = t, n_enter = n;
    } else {
      leave = std::min(leave, t);
    }
    if (enter > leave) return std::nullopt;
  }
  if (!(enter >= T(0)) || enter > t_max) return std::nullopt;
  return BodyHit<T>{enter, n_enter};
}

template <Scalar T>
[[nodiscard]] std::optional<BodyHit<T>> mesh(const Mesh<T>& s, const Vec3<T>& o, const Vec3<T>& d, T t_max) {
  std::optional<BodyHit<T>> best;
  T limit = t_max;
  const auto& v = s.data->vertices;
  for (const auto& tri : s.data->triangles) {
    // Moller & Trumbore (1997): solve o + t d = a + u e1 + w e2 by Cramer's rule. The
    // determinant e1 . (d x e2) = -d . (e1 x e2) is > 0 exactly when the ray meets the front
    // (counter-clockwise) side.
    const Vec3<T>& a = v[tri[0]];
    const Vec3<T> e1 = v[tri[1]] - a, e2 = v[tri[2]] - a;
    const Vec3<T> p = d.cross(e2);
    const T det = e1.dot(p);
    if (!(det > T(0))) continue;
    const Vec3<T> s0 = o - a;
    const T u = s0.dot(p);
    if (u < T(0) || u > det) continue;
    const Vec3<T> q = s0.cross(e1);
    const T w = d.dot(q);
    if (w < T(0) || u + w > det) continue;
    const T t = e2.dot(q) / det;
    if (t < T(0) || t > limit) continue;
    limit = t;
    best = BodyHit<T>{t, e1.cross(e2)};
  }
  return best;
}

// The ray's origin, checked for every ray query (InvalidArgument names the value).
template <Scalar T>
void require_finite_origin(const Vec3<T>& origin) {
  if (!origin.allFinite())
    throw InvalidArgument(detail::concat("ray origin must be finite, got (", origin.transpose(), ")"));
}

// ray_cast without its checks of the ray, for callers that checked it once for many shapes
// (the world's queries): direction_unit is unit, max_distance >= 0, all finite.
template <Scalar T>
[[nodiscard]] std::optional<ShapeRayHit<T>> cast_checked(const Shape<T>& shape, const Pose<T>& pose,
                                                         const Vec3<T>& origin, const Vec3<T>& direction_unit,
                                                         T max_distance) {
  if (const auto* compound = std::get_if<Compound<T>>(&shape)) {  // the nearest child hit
    std::optional<ShapeRayHit<T>> best;
    for (const CompoundChild<T>& c : compound->data->children) {
      auto hit = cast_checked<T>(c.shape, c.pose.moved_by(pose), origin, direction_unit, best ? best->distance : max_distance);
      if (hit && (!best || hit->distance < best->distance)) best = hit;
    }
    return best;
  }
  const Vec3<T> o_body = pose.to_body(origin);
  const Vec3<T> d_body = pose.rotation.transpose() * direction_unit;
  const std::optional<BodyHit<T>> hit = std::visit(
      [&](const auto& s) -> std::optional<BodyHit<T>> {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) return sphere(Vec3<T>(Vec3<T>::Zero()), s.radius, o_body, d_body, max_distance);
        else if constexpr (std::is_same_v<S, Box<T>>) return box(s, o_body, d_body, max_distance);
        else if constexpr (std::is_same_v<S, Capsule<T>>) return capsule(s, o_body, d_body, max_distance);
        else if constexpr (std::is_same_v<S, Cylinder<T>>) return cylinder(s, o_body, d_body, max_distance);
        else if constexpr (std::is_same_v<S, HalfSpace<T>>) return half_space(s, o_body, d_body, max_distance);
        else if constexpr (std::is_same_v<S, ConvexHull<T>>) return convex_hull(s, o_body, d_body, max_distance);
        else if constexpr (std::is_same_v<S, Mesh<T>>) return mesh(s, o_body, d_body, max_distance);
        else return std::nullopt;  // a compound: its children, above
      },
      shape);
  if (!hit) return std::nullopt;
  return ShapeRayHit<T>{hit->t, Vec3<T>(origin + hit->t * direction_unit),
                        Vec3<T>((pose.rotation * hit->normal_body).normalized())};
}

}  // namespace detail::ray

/// The first point where the ray origin + t direction_unit, t in [0, max_distance], enters
/// `shape` at `pose` (every vector in the world frame, m), with the outward normal there; none
/// when it misses, starts inside (the file comment) or the shape lies beyond max_distance.
/// max_distance may be +infinity. The pose is taken as valid (a World's poses are; see
/// require_valid_pose). T comes from the shape and the pose alone, so the vectors may be Eigen
/// expressions (Vec3<T>::UnitZ()) and the distance a literal. Throws InvalidArgument, naming
/// the value, for a non-finite origin or direction, a direction that is not unit (within 64
/// epsilon) and a max_distance that is negative or NaN.
template <Scalar T>
[[nodiscard]] std::optional<ShapeRayHit<T>> ray_cast(const Shape<T>& shape, const Pose<T>& pose,
                                                     const std::type_identity_t<Vec3<T>>& origin,
                                                     const std::type_identity_t<Vec3<T>>& direction_unit,
                                                     std::type_identity_t<T> max_distance) {
  detail::ray::require_finite_origin<T>(origin);
  if (!direction_unit.allFinite() || !(std::abs(direction_unit.norm() - T(1)) <= T(64) * std::numeric_limits<T>::epsilon()))
    throw InvalidArgument(detail::concat("ray direction must be a finite unit vector, got (",
                                         direction_unit.transpose(), ") of length ", direction_unit.norm()));
  if (!(max_distance >= T(0)))
    throw InvalidArgument(detail::concat("ray max distance must be >= 0, got ", max_distance));
  return detail::ray::cast_checked<T>(shape, pose, origin, direction_unit, max_distance);
}

}  // namespace rigid
