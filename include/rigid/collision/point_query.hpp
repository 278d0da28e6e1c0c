#pragma once
/// @file
/// The closest surface point of one shape at a pose to a world point, with the signed distance
/// (negative inside) and the outward unit normal there, exactly (to round-off) for every shape.
/// The point is taken to body coordinates (p_b = R^T (p - x)), where each shape has
/// a closed form, and the answer turned back:
///
///   Sphere      along the ray from the centre
///   Box         outside: the point clamped to the box; inside: the nearest face
///   Capsule     the sphere about the nearest point of its axis segment
///   Cylinder    outside: the point clamped radially and axially (side, cap or rim); inside:
///               the nearer of the side and the nearer cap
///   HalfSpace   the projection onto its plane
///   ConvexHull  inside (behind every face plane): the nearest face plane, whose foot lies on
///               that face because the ball up to it lies in every half-space; outside: the
///               nearest point over its triangles
///   Mesh        the nearest point over its triangles, negative when the point is inside by
///               the generalised winding number (the summed solid angle of the triangles over
///               4 pi, 1 inside a closed outward mesh and 0 outside, robust to cracks and
///               round-off; Jacobson, Kavan, Sorkine-Hornung 2013). For an open mesh the sign
///               is that of a winding number above one half. O(triangles).
///   Compound    the nearest child's answer (children do not overlap): outside, the distance to
///               the union; inside a child, the depth below that child's own surface, a face it
///               shares with another child included
///
/// The normal is where the distance grows fastest: (p - q) / |p - q| outside, its opposite
/// inside. On the surface itself (distance 0) it is the face's normal; at the very centre of a
/// sphere or on a capsule's axis, where every direction is as near, it is a fixed choice (body
/// +z for the sphere, body +x for the capsule and cylinder axis).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <variant>

#include "rigid/collision/narrow_phase.hpp"  // closest_on_triangle
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/error.hpp"

namespace rigid {

/// The nearest surface point of a shape to a query point.
template <Scalar T>
struct PointProjection {
  /// The surface point nearest to the query point (world frame, m).
  Vec3<T> point_world = Vec3<T>::Zero();
  /// The shape's outward unit normal for the query point (world frame): the direction in which
  /// the signed distance grows, pointing from the surface towards the query point when it is
  /// outside.
  Vec3<T> normal_world = Vec3<T>::UnitZ();
  /// |query - point_world| (m), negative when the query point is inside the shape.
  T signed_distance{};
};

namespace detail::nearest {

// A body-frame answer: the surface point, the outward normal, the signed distance.
template <Scalar T>
struct Local {
  Vec3<T> point, normal;
  T distance;
};

// Outside (q != p): the normal from the surface point to p.
template <Scalar T>
[[nodiscard]] Local<T> outside(const Vec3<T>& p, const Vec3<T>& q, const Vec3<T>& fallback_normal) {
  const Vec3<T> v = p - q;
  const T d = v.norm();
  return {q, d > T(0) ? Vec3<T>(v / d) : fallback_normal, d};
}

// Distance from p to a ball of radius r about c; `axis` is the normal when p is the centre.
template <Scalar T>
[[nodiscard]] Local<T> ball(const Vec3<T>& p, const Vec3<T>& c, T r, const Vec3<T>& axis) {
  const Vec3<T> v = p - c;
  const T len = v.norm();
  const Vec3<T> n = len > T(0) ? Vec3<T>(v / len) : axis;
  return {c + r * n, n, len - r};
}

template <Scalar T>
[[nodiscard]] Local<T> box(const Box<T>& s, const Vec3<T>& p) {
  const Vec3<T> h = s.half_extents();
  const Vec3<T> q = p.cwiseMax(-h).cwiseMin(h);
  if (q != p) return outside<T>(p, q, Vec3<T>::UnitZ());
  // Inside or on the surface: the face with the smallest gap h_k - |p_k|.
  int k = 0;
  T gap = h[0] - std::abs(p[0]);
  for (int j = 1; j < 3; ++j)
    if (h[j] - std::abs(p[j]) < gap) gap = h[j] - std::abs(p[j]), k = j;
  const T sign = p[k] >= T(0) ? T(1) : T(-1);
  Vec3<T> on = p;
  on[k] = sign * h[k];
  return {on, sign * Vec3<T>::Unit(k), -gap};
}

template <Scalar T>
[[nodiscard]] Local<T> cylinder(const Cylinder<T>& s, const Vec3<T>& p) {
  const T half = s.height / T(2);
  const T rho = std::hypot(p.x(), p.y());
  const Vec3<T> radial = rho > T(0) ? Vec3<T>(p.x() / rho, p.y() / rho, T(0)) : Vec3<T>::UnitX();
  const T side_gap = rho - s.radius;       // > 0 outside the infinite cylinder
  const T cap_gap = std::abs(p.z()) - half;  // > 0 beyond a cap's plane
  const T zsign = p.z() >= T(0) ? T(1) : T(-1);
  if (side_gap > T(0) || cap_gap > T(0)) {
    const Vec3<T> q = std::min(rho, s.radius) * radial + std::clamp(p.z(), -half, half) * Vec3<T>::UnitZ();
    return outside<T>(p, q, Vec3<T>(zsign * Vec3<T>::UnitZ()));
  }
  if (side_gap >= cap_gap) return {Vec3<T>(s.radius * radial + p.z() * Vec3<T>::UnitZ()), radial, side_gap};
  return {Vec3<T>(p.x(), p.y(), zsign * half), Vec3<T>(zsign * Vec3<T>::UnitZ()), cap_gap};
}

// The nearest point over triangles, with the normal of the nearest triangle for a point on it.
template <Scalar T, typename Tri>
[[nodiscard]] Local<T> nearest_over(const Vec3<T>& p, const std::vector<Vec3<T>>& vs, const std::vector<Tri>& tris) {
  T best = std::numeric_limits<T>::infinity();
  Vec3<T> q = vs[tris[0][0]], face = Vec3<T>::UnitZ();
  for (const auto& t : tris) {
    const Vec3<T>& a = vs[t[0]];
    const Vec3<T>& b = vs[t[1]];
    const Vec3<T>& c = vs[t[2]];
    bool interior = false;
    const Vec3<T> x = closest_on_triangle(p, a, b, c, interior);
    const T d2 = (p - x).squaredNorm();
    if (d2 < best) {
      best = d2, q = x;
      const Vec3<T> n = (b - a).cross(c - a);
      if (n.norm() > T(0)) face = n.normalized();
    }
  }
  return outside<T>(p, q, face);
}

// The winding number of a triangle soup about p: the signed solid angles (Van Oosterom and
// Strackee 1983) summed over 4 pi.
template <Scalar T, typename Tri>
[[nodiscard]] T winding_number(const Vec3<T>& p, const std::vector<Vec3<T>>& vs, const std::vector<Tri>& tris) {
  T sum = 0;
  for (const auto& t : tris) {
    const Vec3<T> a = vs[t[0]] - p, b = vs[t[1]] - p, c = vs[t[2]] - p;
    const T la = a.norm(), lb = b.norm(), lc = c.norm();
    const T num = a.dot(b.cross(c));
    const T den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += T(2) * std::atan2(num, den);
  }
  return sum / (T(4) * std::numbers::pi_v<T>);
}

template <Scalar T>
[[nodiscard]] Local<T> hull(const ConvexHullData<T>& h, const Vec3<T>& p) {
  T deepest = -std::numeric_limits<T>::infinity();
  Vec3<T> face = Vec3<T>::UnitZ();
  for (const auto& t : h.triangles) {
    const Vec3<T>& a = h.vertices[t[0]];
    Vec3<T> n = (h.vertices[t[1]] - a).cross(h.vertices[t[2]] - a);
    const T len = n.norm();
    if (!(len > T(0))) continue;  // a sliver face adds no plane the others lack
    n /= len;
    const T plane = n.dot(p - a);
    if (plane > deepest) deepest = plane, face = n;
  }
  if (deepest <= T(0)) return {Vec3<T>(p - deepest * face), face, deepest};
  return nearest_over(p, h.vertices, h.triangles);
}

template <Scalar T>
[[nodiscard]] Local<T> mesh(const TriangleMesh<T>& m, const Vec3<T>& p) {
  Local<T> r = nearest_over(p, m.vertices, m.triangles);
  if (r.distance > T(0) && winding_number(p, m.vertices, m.triangles) > T(0.5)) {
    r.distance = -r.distance;
    r.normal = -r.normal;
  }
  return r;
}

// One branch per kind of shape: an added kind adds its closed form here.
template <Scalar T>
[[nodiscard]] Local<T> local(const Shape<T>& shape, const Vec3<T>& p) {
  return std::visit(
      [&](const auto& s) -> Local<T> {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) {
          return ball<T>(p, Vec3<T>::Zero(), s.radius, Vec3<T>::UnitZ());
        } else if constexpr (std::is_same_v<S, Box<T>>) {
          return box(s, p);
        } else if constexpr (std::is_same_v<S, Capsule<T>>) {
          const T half = s.cylinder_height / T(2);
          return ball<T>(p, Vec3<T>(T(0), T(0), std::clamp(p.z(), -half, half)), s.radius, Vec3<T>::UnitX());
        } else if constexpr (std::is_same_v<S, Cylinder<T>>) {
          return cylinder(s, p);
        } else if constexpr (std::is_same_v<S, HalfSpace<T>>) {
          const T d = s.normal.dot(p) - s.offset;
          return {Vec3<T>(p - d * s.normal), s.normal, d};
        } else if constexpr (std::is_same_v<S, ConvexHull<T>>) {
          return hull(*s.data, p);
        } else if constexpr (std::is_same_v<S, Compound<T>>) {
          // The nearest child: outside, the distance to the union; inside a child, the depth
          // below that child's own surface (a face two children share counts as surface).
          Local<T> best{Vec3<T>::Zero(), Vec3<T>::UnitZ(), std::numeric_limits<T>::infinity()};
          for (const CompoundChild<T>& c : s.data->children) {
            const Local<T> r = local(c.shape, c.pose.to_body(p));
            if (r.distance < best.distance) best = {c.pose.to_world(r.point), Vec3<T>(c.pose.rotation * r.normal), r.distance};
          }
          return best;
        } else {
          static_assert(std::is_same_v<S, Mesh<T>>, "closest_point: a shape kind without its closed form");
          return mesh(*s.data, p);
        }
      },
      shape);
}

}  // namespace detail::nearest

/// The surface point of `shape` at `pose` nearest to `point_world`, its outward normal and the
/// signed distance (world frame, m; see the file comment for each shape's rule). Throws
/// InvalidArgument, naming the value, for a non-finite point or an invalid pose.
template <Scalar T>
[[nodiscard]] PointProjection<T> closest_point(const Shape<T>& shape, const Pose<T>& pose, const Vec3<T>& point_world) {
  if (!point_world.allFinite())
    throw InvalidArgument(detail::concat("query point must be finite, got (", point_world.transpose(), ")"));
  require_valid_pose(pose, "pose of the shape queried");
  const auto r = detail::nearest::local(shape, pose.to_body(point_world));
  return {pose.to_world(r.point), pose.rotation * r.normal, r.distance};
}

}  // namespace rigid
