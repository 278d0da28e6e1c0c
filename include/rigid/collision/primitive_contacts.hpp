#pragma once
/// @file
/// The narrow phase's closed-form kernels of the round shapes and of a sphere against a box or
/// a convex polyhedron: sphere-sphere, sphere-box, sphere-capsule, capsule-capsule (a line
/// manifold for parallel capsules) and sphere against a hull or convex mesh. Each writes its
/// contacts through a Sink (contact_sink.hpp); narrow_phase.hpp decides which pair comes here.
/// Apart from the dispatch so that each kernel can be read, and tested, by itself.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "rigid/collision/closest_on_segment_triangle.hpp"
#include "rigid/collision/contact_sink.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid::detail {

template <Scalar T>
Vec3<T> safe_direction(const Vec3<T>& d, T len) {
  return len > std::numeric_limits<T>::min() * T(1e3) ? Vec3<T>(d / len) : Vec3<T>::UnitZ();
}

// Two balls (also the core of sphere-capsule and capsule-capsule).
// Its point's feature is `feature` (1: a sphere's single point).
template <Scalar T>
void balls(const Vec3<T>& ca, T ra, const Vec3<T>& cb, T rb, Sink<T>& sink, std::uint32_t feature = 1) {
  const Vec3<T> d = ca - cb;
  const T len = d.norm();
  const Vec3<T> n = safe_direction(d, len);
  sink.from_a_surface(ca - ra * n, n, len - ra - rb, feature);
}

// Sphere A against box B: the closest point of the box to the centre; inside, the nearest face.
template <Scalar T>
void sphere_box(const Sphere<T>& a, const Pose<T>& pa, const Box<T>& b, const Pose<T>& pb, Sink<T>& sink) {
  const Vec3<T> h = b.half_extents();
  const Vec3<T> c = pb.to_body(pa.position);
  const Vec3<T> q = c.cwiseMax(-h).cwiseMin(h);
  if (q != c) {
    const Vec3<T> d = c - q;
    const T len = d.norm();
    const Vec3<T> n = pb.rotation * safe_direction(d, len);
    sink.from_a_surface(pa.position - a.radius * n, n, len - a.radius, 1u);
    return;
  }
  int axis = 0;
  T best = std::numeric_limits<T>::infinity();
  for (int i = 0; i < 3; ++i) {
    const T gap = h[i] - std::abs(c[i]);
    if (gap < best) best = gap, axis = i;
  }
  Vec3<T> nl = Vec3<T>::Zero();
  nl[axis] = c[axis] >= T(0) ? T(1) : T(-1);
  const Vec3<T> n = pb.rotation * nl;
  sink.from_a_surface(pa.position - a.radius * n, n, -best - a.radius, 1u);
}

template <Scalar T>
std::pair<Vec3<T>, Vec3<T>> capsule_segment(const Capsule<T>& c, const Pose<T>& p) {
  const Vec3<T> axis = p.rotation.col(2) * (c.cylinder_height / T(2));
  return {p.position - axis, p.position + axis};
}

template <Scalar T>
void sphere_capsule(const Sphere<T>& a, const Pose<T>& pa, const Capsule<T>& b, const Pose<T>& pb, Sink<T>& sink) {
  const auto [b0, b1] = capsule_segment(b, pb);
  balls(pa.position, a.radius, closest_on_segment(b0, b1, pa.position), b.radius, sink);
}

// Segment-segment closest points (Ericson, "Real-Time Collision Detection", 2005, §5.1.9).
// Parallel overlapping segments (capsules lying side by side) give two contacts, the ends of
// the overlap, so that the pair has a line manifold.
template <Scalar T>
void capsule_capsule(const Capsule<T>& a, const Pose<T>& pa, const Capsule<T>& b, const Pose<T>& pb, Sink<T>& sink) {
  const auto [p1, q1] = capsule_segment(a, pa);
  const auto [p2, q2] = capsule_segment(b, pb);
  const Vec3<T> d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const T a11 = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const T tiny = std::numeric_limits<T>::epsilon();
  if (a11 <= tiny && e <= tiny) return balls(p1, a.radius, p2, b.radius, sink);
  if (a11 <= tiny) return balls(p1, a.radius, closest_on_segment(p2, q2, p1), b.radius, sink);
  if (e <= tiny) return balls(closest_on_segment(p1, q1, p2), a.radius, p2, b.radius, sink);
  const T c = d1.dot(r), bb = d1.dot(d2);
  const T denom = a11 * e - bb * bb;  // >= 0, = |d1 x d2|^2
  if (denom <= T(1e-6) * a11 * e) {
    // Parallel: the part of segment 1 whose projection lies on segment 2.
    const T t0 = std::clamp((-c) / a11, T(0), T(1));
    const T t1 = std::clamp((d2.dot(d1) - c) / a11, T(0), T(1));
    std::uint32_t feature = 1;
    for (T t : {std::min(t0, t1), std::max(t0, t1)}) {
      const Vec3<T> x1 = p1 + t * d1;
      balls(x1, a.radius, closest_on_segment(p2, q2, x1), b.radius, sink, feature++);
    }
    return;
  }
  T s = std::clamp((bb * f - c * e) / denom, T(0), T(1));
  T t = (bb * s + f) / e;
  if (t < T(0)) t = 0, s = std::clamp(-c / a11, T(0), T(1));
  else if (t > T(1)) t = 1, s = std::clamp((bb - c) / a11, T(0), T(1));
  balls(Vec3<T>(p1 + s * d1), a.radius, Vec3<T>(p2 + t * d2), b.radius, sink);
}

// Sphere A against a convex polyhedron B (hull or convex mesh): the closest point of B's
// surface over all its triangles, or, with the centre inside, the nearest face plane. Exact,
// O(faces); GJK/EPA on fcl::Convex gave arbitrary normals for a sphere exactly touching a face.
template <Scalar T>
void sphere_polyhedron(const Sphere<T>& a, const Pose<T>& pa, const std::vector<Vec3<T>>& vs,
                       const std::vector<std::array<std::uint32_t, 3>>& tris, const Pose<T>& pb, Sink<T>& sink) {
  const Vec3<T> c = pb.to_body(pa.position);
  T best_dist2 = std::numeric_limits<T>::infinity();
  Vec3<T> best_q = Vec3<T>::Zero();
  T max_plane = -std::numeric_limits<T>::infinity();  // the largest signed distance to a face plane
  Vec3<T> max_plane_n = Vec3<T>::UnitZ();
  for (const auto& t : tris) {
    const Vec3<T>& v0 = vs[t[0]];
    Vec3<T> fn = (vs[t[1]] - v0).cross(vs[t[2]] - v0);
    const T len = fn.norm();
    if (!(len > T(0))) continue;
    fn /= len;
    const T plane = fn.dot(c - v0);
    if (plane > max_plane) max_plane = plane, max_plane_n = fn;
    bool interior = false;
    const Vec3<T> q = closest_on_triangle(c, v0, vs[t[1]], vs[t[2]], interior);
    const T d2 = (c - q).squaredNorm();
    if (d2 < best_dist2) best_dist2 = d2, best_q = q;
  }
  if (max_plane > T(0)) {  // outside: in front of some face
    const T dist = std::sqrt(best_dist2);
    const Vec3<T> n = pb.rotation * safe_direction(Vec3<T>(c - best_q), dist);
    sink.from_a_surface(pa.position - a.radius * n, n, dist - a.radius, 1u);
  } else {
    const Vec3<T> n = pb.rotation * max_plane_n;
    sink.from_a_surface(pa.position - a.radius * n, n, max_plane - a.radius, 1u);
  }
}

}  // namespace rigid::detail
