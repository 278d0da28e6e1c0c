#pragma once
/// @file
/// The narrow phase: the full contact set of two shapes at two poses, in the convention of
/// docs/conventions.md ("The contact convention"): unit normal from B towards A, depth >= 0.
///
/// Where each pair goes:
///   analytic here   sphere-sphere, sphere-box, sphere-capsule, capsule-capsule, sphere against
///                   a hull or convex mesh, and every bounded shape against a half-space (FCL
///                   gives one point for a box lying flat; here every corner / rim point /
///                   vertex below the plane is a contact); box-box by the separating axes and
///                   face clipping (box_box.hpp), except boxes apart within the margin whose
///                   nearest features are not a face over a face or two edges (to FCL then)
///   FCL, GST_LIBCCD the other convex pairs (collider.hpp converts the convention, once).
///                   Boxes, capsules, cylinders, hulls and convex meshes get a manifold clipped
///                   around FCL's normal (manifold.hpp), because FCL's own box-box manifold
///                   keeps only the overlapping points: a box tilted by 1e-6 rad on another
///                   then rests on one edge.
///
/// Compounds: child pair by child pair, in compound_contacts.hpp.
///
/// Contact::feature: box-box and the analytic kernels give each point a key of the features
/// that produced it (see contact.hpp); the FCL paths and mesh faces give 0.
///                   If FCL reports nothing but GJK puts them within the margin (or exactly
///                   touching), one depth-0 contact from the nearest points, then clipped too.
///   non-convex mesh FCL's BVH finds the triangles in contact; the contacts are then computed
///                   here against each triangle's own plane (sphere: closest point on the
///                   triangle; others: feature clipping), because FCL's per-triangle EPA gives
///                   sideways normals and depths up to a triangle's size (measured). Known gap:
///                   FCL's BVH does not report a round end (capsule tip) exactly touching a
///                   triangle, so the margin is not honoured there.
///
/// Where a contact point is: midway between the two surfaces along the normal, so it does not
/// depend on which body is A. Points closer than `merge_distance` are merged (the deepest
/// kept); FCL's mesh contacts otherwise repeat a corner once per triangle pair.
///
/// Surfaces within `margin` of each other count as touching and give contacts of depth 0, so
/// that a body resting exactly on another is seen (and round-off does not make contacts
/// flicker). With a `manifold_reach`, a pair that touches also reports the other points of its
/// touching features (a face's corners, a clipped polygon's vertices) up to that far apart,
/// with their gap as the separation: the world's speculative contacts for resting faces.

#include <algorithm>
#include <cmath>
#include <vector>

#include "rigid/collision/box_box.hpp"
#include "rigid/collision/collider.hpp"
#include "rigid/collision/manifold.hpp"

namespace rigid {

/// What the narrow phase reports as touching, and how it thins and widens a pair's contacts.
template <Scalar T>
struct ContactOptions {
  T margin = T(1e-6);          ///< m: separations up to this are reported, with depth 0
  T merge_distance = T(1e-6);  ///< m: contacts of one pair closer than this are one contact
  int cylinder_rim_points = 8; ///< a cylinder cap in contact is this regular polygon (3..32)
  T manifold_reach = T(0);     ///< m: points of touching features this far apart are reported too
};

/// Throws InvalidArgument naming a distance that is negative or not finite. (The rim point
/// count is clamped into 3..32 where it is used.)
template <Scalar T>
void require_valid(const ContactOptions<T>& options) {
  if (!(options.margin >= T(0)) || !std::isfinite(options.margin))
    throw InvalidArgument(detail::concat("contact margin must be finite and >= 0, got ", options.margin));
  if (!(options.merge_distance >= T(0)) || !std::isfinite(options.merge_distance))
    throw InvalidArgument(detail::concat("contact merge distance must be finite and >= 0, got ", options.merge_distance));
  if (!(options.manifold_reach >= T(0)) || !std::isfinite(options.manifold_reach))
    throw InvalidArgument(detail::concat("contact manifold reach must be finite and >= 0, got ", options.manifold_reach));
}

namespace detail {

// Collects contacts for one pair; `flip` when a kernel was called with A and B swapped.
template <Scalar T>
struct Sink {
  std::vector<Contact<T>>& out;
  BodyIndex a, b;
  T margin;
  T reach = T(0);  // ContactOptions::manifold_reach
  bool flip = false;

  void emit(const Vec3<T>& point, const Vec3<T>& n_b_to_a, T depth, std::uint32_t feature = 0) {
    Contact<T> c;
    c.body_a = a;
    c.body_b = b;
    c.point_world = point;
    c.normal_world = flip ? Vec3<T>(-n_b_to_a) : n_b_to_a;
    c.depth = std::max(depth, T(0));
    c.separation = -depth;
    c.feature = feature;
    out.push_back(c);
  }
  // p_a: the point of the kernel's A furthest into B (along -n), separation s = -depth.
  // B's surface is at p_a - s n; the contact point is midway.
  void from_a_surface(const Vec3<T>& p_a, const Vec3<T>& n, T s, std::uint32_t feature = 0) {
    if (!(s <= margin)) return;
    emit(p_a - (s / T(2)) * n, n, -s, feature);
  }
};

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

// The closest point to p on the segment [p0, p1].
template <Scalar T>
Vec3<T> closest_on_segment(const Vec3<T>& p0, const Vec3<T>& p1, const Vec3<T>& p) {
  const Vec3<T> d = p1 - p0;
  const T dd = d.squaredNorm();
  if (!(dd > T(0))) return p0;
  return p0 + std::clamp((p - p0).dot(d) / dd, T(0), T(1)) * d;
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

// The points of a bounded shape that can be deepest below a plane with outward normal n
// (world): the corners of a box, a hull's or mesh's vertices, the deepest points of the
// spheres at a capsule's segment ends, and per cylinder cap its deepest rim point (exact)
// plus, while the cap faces the plane more than the side does (axis within 45 degrees of n),
// a body-fixed regular polygon of rim points, so that a cap lying flat gives a manifold (the
// merge removes coincidences). A cylinder on its side rolls: its rim points turn through the
// contact, and as contacts of their own they braked the roll (a cylinder rolling at 2 m/s kept
// 89 % of its speed over 2 s at h = 1/60); the deepest rim points alone are its exact line
// contact. f(point, vertex) for each, vertex a number fixed per point of the shape (box corner
// bits x = 1, y = 2, z = 4; a hull's vertex index; cylinder_rim_slot; capsule end 0 (-z), 1).
template <Scalar T, typename F>
void plane_candidates(const Shape<T>& a, const Pose<T>& pa, const Vec3<T>& n, int rim_points, F&& f) {
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) {
          f(Vec3<T>(pa.position - s.radius * n), 0u);
        } else if constexpr (std::is_same_v<S, Box<T>>) {
          const Vec3<T> h = s.half_extents();
          for (std::uint32_t i = 0; i < 8; ++i)
            f(pa.to_world(Vec3<T>(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z())), i);
        } else if constexpr (std::is_same_v<S, Capsule<T>>) {
          const auto [e0, e1] = capsule_segment(s, pa);
          f(Vec3<T>(e0 - s.radius * n), 0u);
          if (s.cylinder_height > T(0)) f(Vec3<T>(e1 - s.radius * n), 1u);
        } else if constexpr (std::is_same_v<S, Cylinder<T>>) {
          const Vec3<T> axis = pa.rotation.col(2);
          const Vec3<T> radial = n - n.dot(axis) * axis;
          const T rlen = radial.norm();
          const int k = std::clamp(rim_points, 3, 32);
          for (T side : {T(1), T(-1)}) {
            const Vec3<T> centre = pa.position + side * (s.height / T(2)) * axis;
            if (rlen > T(1e-9)) f(Vec3<T>(centre - (s.radius / rlen) * radial), cylinder_rim_slot(side > T(0), -1, k));
            if (std::abs(n.dot(axis)) < std::numbers::sqrt2_v<T> / T(2)) continue;
            for (int i = 0; i < k; ++i) {
              const T ang = T(2) * std::numbers::pi_v<T> * T(i) / T(k);
              f(Vec3<T>(centre + s.radius * (std::cos(ang) * pa.rotation.col(0) + std::sin(ang) * pa.rotation.col(1))),
                cylinder_rim_slot(side > T(0), i, k));
            }
          }
        } else if constexpr (std::is_same_v<S, ConvexHull<T>> || std::is_same_v<S, Mesh<T>>) {
          for (std::size_t i = 0; i < s.data->vertices.size(); ++i) f(pa.to_world(s.data->vertices[i]), std::uint32_t(i));
        }
      },
      a);
}

// Any bounded shape A against half-space B: each candidate point below the plane (within the
// margin) is a contact; if any is, so is every point of A's feature facing the plane (a face,
// an edge) within the reach.
template <Scalar T>
void against_half_space(const Shape<T>& a, const Pose<T>& pa, const HalfSpace<T>& b, const Pose<T>& pb,
                        int rim_points, Sink<T>& sink) {
  const Vec3<T> n = pb.rotation * b.normal;
  const T plane = n.dot(pb.position) + b.offset;
  bool touching = false;
  plane_candidates(a, pa, n, rim_points, [&](const Vec3<T>& p, std::uint32_t vertex) {
    const T s = n.dot(p) - plane;
    touching = touching || s <= sink.margin;
    sink.from_a_surface(p, n, s, vertex + 1);
  });
  if (!touching || !(sink.reach > sink.margin)) return;
  Feature<T> f;
  extreme_feature(a, pa, Vec3<T>(-n), rim_points, f);
  if (f.count < 2) return;
  for (int i = 0; i < f.count; ++i) {
    const Vec3<T>& p = f.points[static_cast<std::size_t>(i)];
    const T s = n.dot(p) - plane;
    if (s > sink.margin && s <= sink.reach) sink.emit(p - (s / T(2)) * n, n, -s, f.ids[static_cast<std::size_t>(i)] + 1);
  }
}

// The closest point of triangle (a, b, c) to p, by its Voronoi regions (Ericson, "Real-Time
// Collision Detection", 2005, §5.1.5). `interior` tells whether it is inside the face.
template <Scalar T>
Vec3<T> closest_on_triangle(const Vec3<T>& p, const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c, bool& interior) {
  interior = false;
  const Vec3<T> ab = b - a, ac = c - a, ap = p - a;
  const T d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= T(0) && d2 <= T(0)) return a;
  const Vec3<T> bp = p - b;
  const T d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= T(0) && d4 <= d3) return b;
  const T vc = d1 * d4 - d3 * d2;
  if (vc <= T(0) && d1 >= T(0) && d3 <= T(0)) return a + d1 / (d1 - d3) * ab;
  const Vec3<T> cp = p - c;
  const T d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= T(0) && d5 <= d6) return c;
  const T vb = d5 * d2 - d1 * d6;
  if (vb <= T(0) && d2 >= T(0) && d6 <= T(0)) return a + d2 / (d2 - d6) * ac;
  const T va = d3 * d6 - d5 * d4;
  if (va <= T(0) && (d4 - d3) >= T(0) && (d5 - d6) >= T(0)) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const T denom = T(1) / (va + vb + vc);
  interior = true;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Sphere A against the candidate triangles of mesh B (FCL's BVH found them). FCL's own
// sphere-triangle contact has the sign of its depth reversed on this FCL (measured: -0.1 for a
// sphere 0.1 deep), so the contact is recomputed from the closest point. A face contact is
// kept; an edge or vertex contact only if it is not on the plane of a face contact already
// kept (a sphere on a triangulated flat floor then gets one contact, not one per triangle,
// while a sphere in a V-groove still gets one per wall).
template <Scalar T>
void sphere_mesh(const Sphere<T>& a, const Pose<T>& pa, const Mesh<T>& b, const Pose<T>& pb,
                 const std::vector<std::uint32_t>& triangles, Sink<T>& sink) {
  const Vec3<T> c = pb.to_body(pa.position);  // in the mesh frame
  struct Candidate {
    Vec3<T> q, n;
    T s;
    bool face;
    std::uint32_t triangle;
  };
  std::array<Candidate, 64> cand;
  std::size_t count = 0;
  for (const std::uint32_t t : triangles) {
    if (t >= b.data->triangles.size() || count == cand.size()) continue;
    const auto& tri = b.data->triangles[t];
    const Vec3<T>& v0 = b.data->vertices[tri[0]];
    const Vec3<T>& v1 = b.data->vertices[tri[1]];
    const Vec3<T>& v2 = b.data->vertices[tri[2]];
    bool face = false;
    const Vec3<T> q = closest_on_triangle(c, v0, v1, v2, face);
    const Vec3<T> fn = (v1 - v0).cross(v2 - v0).normalized();
    const Vec3<T> d = c - q;
    const T len = d.norm();
    const bool behind = d.dot(fn) < T(0);  // the centre is inside the solid
    const Vec3<T> n = behind || !(len > T(0)) ? fn : Vec3<T>(d / len);
    const T s = behind ? -len - a.radius : len - a.radius;
    if (s <= sink.margin) cand[count++] = {q, n, s, face, t};
  }
  std::sort(cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(count),
            [](const Candidate& x, const Candidate& y) { return x.face != y.face ? x.face : x.s < y.s; });
  const T tol = T(1e-6) * (T(1) + a.radius);
  for (std::size_t i = 0; i < count; ++i) {
    const Candidate& k = cand[i];
    bool covered = false;
    if (!k.face)
      for (std::size_t j = 0; j < i && !covered; ++j)
        covered = cand[j].face && std::abs((k.q - cand[j].q).dot(cand[j].n)) <= tol;
    if (covered) continue;
    const Vec3<T> n = pb.rotation * k.n;
    sink.from_a_surface(pa.position - a.radius * n, n, k.s, k.triangle + 1);
  }
}

// A non-convex mesh against anything bounded, from the primitive pairs FCL's BVH found. The
// reference plane is always a triangle's own plane, never an EPA direction against a lone
// triangle (on this FCL those come out sideways, with depths up to the triangle's size).
//   convex X vs triangle t: used when X's origin is in front of t (so a wall that X only
//     overlaps past a mesh edge does not push it sideways). The contacts: X's extreme
//     feature along -n_t clipped against t (a face resting on t, also one larger than t),
//     and X's plane candidates (corners, vertices, rim points, as against a half-space) that
//     lie over t and below its plane (a tilted corner). The triangles: those FCL finds crossing
//     X and their vertex neighbours (the one under a corner need not cross X). A mesh peak poking into the middle
//     of a face of X that is not parallel to the peak's triangles is not seen.
//   triangle s of mesh A vs triangle t of mesh B: used when the two face each other
//     (n_s . n_t < -1/2) and each body's origin is in front of the other's triangle; s is
//     clipped against t. (The front rules assume the origin, the centre of mass, lies inside
//     the body's material, as it does for most solids; a U-shaped mesh may lose contacts.)
// Depths are heights above t's plane; the contacts of neighbouring triangles merge.
template <Scalar T>
void triangle_feature(const Mesh<T>& m, const Pose<T>& p, int t, Feature<T>& f, Vec3<T>& normal) {
  const auto& tri = m.data->triangles[static_cast<std::size_t>(t)];
  f.count = 0;
  for (auto i : tri) f.push(p.to_world(m.data->vertices[i]));
  normal = (f.points[1] - f.points[0]).cross(f.points[2] - f.points[0]);
  const T len = normal.norm();
  normal = len > T(0) ? Vec3<T>(normal / len) : Vec3<T>::Zero();
}

template <Scalar T>
void mesh_contacts(const Collider<T>& a, const Pose<T>& pa, const Collider<T>& b, const Pose<T>& pb,
                   const std::vector<std::pair<int, int>>& pairs, const ContactOptions<T>& options, Sink<T>& sink) {
  const auto* ma = std::get_if<Mesh<T>>(&a.shape());
  const auto* mb = std::get_if<Mesh<T>>(&b.shape());
  const bool a_tri = ma && !a.convex(), b_tri = mb && !b.convex();
  Feature<T> fa, fb;
  Vec3<T> na, nb;
  if (a_tri && b_tri) {
    // FCL reports triangles that cross; two faces resting on each other do not cross (they
    // are parallel), but each crosses the other body's side walls. So every triangle of A
    // that FCL saw is paired with every triangle of B that it saw.
    thread_local std::vector<int> ta, tb;
    ta.clear();
    tb.clear();
    for (const auto& [ia, ib] : pairs) {
      if (ia >= 0) ta.push_back(ia);
      if (ib >= 0) tb.push_back(ib);
    }
    std::sort(ta.begin(), ta.end());
    ta.erase(std::unique(ta.begin(), ta.end()), ta.end());
    std::sort(tb.begin(), tb.end());
    tb.erase(std::unique(tb.begin(), tb.end()), tb.end());
    sink.flip = false;
    for (const int s : ta) {
      triangle_feature(*ma, pa, s, fa, na);
      for (const int t : tb) {
        triangle_feature(*mb, pb, t, fb, nb);
        if (!(na.dot(nb) < T(-0.5))) continue;
        // Each body's origin in front of the other's triangle: rules out faces that face each
        // other from the far sides of a body (two caps a body-length apart).
        if (!((pa.position - fb.points[0]).dot(nb) > T(0)) || !((pb.position - fa.points[0]).dot(na) > T(0))) continue;
        clip_features(fa, fb, nb, options.margin, T(0), [&](const Vec3<T>& pt, T depth) { sink.emit(pt, nb, depth); });
      }
    }
    return;
  }
  // A convex body X against single triangles.
  const bool mesh_is_b = b_tri;
  const Mesh<T>& m = mesh_is_b ? *mb : *ma;
  const Pose<T>& pm = mesh_is_b ? pb : pa;
  const Collider<T>& x = mesh_is_b ? a : b;
  const Pose<T>& px = mesh_is_b ? pa : pb;
  sink.flip = !mesh_is_b;
  struct Tri {
    Vec3<T> v0, e1, e2, n;
    T d11, d12, d22, det;
  };
  thread_local std::vector<Tri> tris;
  tris.clear();
  for (const auto& [ia, ib] : pairs) {
    const int t = mesh_is_b ? ib : ia;
    if (t < 0) continue;
    Vec3<T> n;
    triangle_feature(m, pm, t, fb, n);
    if (!((px.position - fb.points[0]).dot(n) > T(0))) continue;  // X's origin behind the triangle
    // (1) X's extreme feature along -n clipped against the triangle: a face of X resting on
    // the triangle, also where X's face is larger than the triangle.
    extreme_feature(x.shape(), px, Vec3<T>(-n), options.cylinder_rim_points, fa);
    clip_features(fa, fb, n, options.margin, T(0), [&](const Vec3<T>& pt, T depth) { sink.emit(pt, n, depth); });
    Tri tri{fb.points[0], fb.points[1] - fb.points[0], fb.points[2] - fb.points[0], n, 0, 0, 0, 0};
    tri.d11 = tri.e1.dot(tri.e1), tri.d12 = tri.e1.dot(tri.e2), tri.d22 = tri.e2.dot(tri.e2);
    tri.det = tri.d11 * tri.d22 - tri.d12 * tri.d12;
    if (tri.det > T(0)) tris.push_back(tri);
  }
  if (tris.empty()) return;
  // (2) Each of X's plane candidates (for the mean normal) goes to the one triangle it lies
  // over best: projected along each triangle's own normal, a point can fall into the gap
  // between two tilted neighbours, so the triangle with the least barycentric overshoot wins
  // (within the tolerance below), and the contact uses that triangle's plane.
  Vec3<T> mean = Vec3<T>::Zero();
  for (const auto& t : tris) mean += t.n;
  mean.normalize();
  plane_candidates(x.shape(), px, mean, options.cylinder_rim_points, [&](const Vec3<T>& p, std::uint32_t) {
    const Tri* best = nullptr;
    T best_over = std::numeric_limits<T>::infinity(), best_s = 0;
    for (const auto& t : tris) {
      const Vec3<T> w = p - t.v0;
      const T w1 = w.dot(t.e1), w2 = w.dot(t.e2);
      const T beta = (t.d22 * w1 - t.d12 * w2) / t.det, gamma = (t.d11 * w2 - t.d12 * w1) / t.det;
      const T over = std::max({-beta, -gamma, beta + gamma - T(1), T(0)});
      const T sep = t.n.dot(w);
      if (over < best_over || (over == best_over && sep < best_s)) best = &t, best_over = over, best_s = sep;
    }
    if (!best || !(best_s <= options.margin)) return;
    // The gap between two neighbours' prisms at depth s is about |s| times the angle between
    // their normals: accept an overshoot (as a distance, barycentric overshoot times the
    // triangle's size sqrt(2 area)) up to |s| / 4, neighbours up to ~14 degrees apart.
    const T size = std::sqrt(std::sqrt(best->det));
    if (best_over * size <= std::abs(best_s) / T(4) + options.margin) sink.from_a_surface(p, best->n, best_s);
  });
  sink.flip = false;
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

// Merges the contacts out[first..] closer than tol to each other (keeps the deepest).
template <Scalar T>
void merge_close(std::vector<Contact<T>>& out, std::size_t first, T tol) {
  const T tol2 = tol * tol;
  std::size_t kept = first;
  for (std::size_t i = first; i < out.size(); ++i) {
    bool merged = false;
    for (std::size_t j = first; j < kept; ++j) {
      if ((out[j].point_world - out[i].point_world).squaredNorm() <= tol2) {
        if (out[i].depth > out[j].depth) out[j] = out[i];
        merged = true;
        break;
      }
    }
    if (!merged) out[kept++] = out[i];
  }
  out.resize(kept);
}

// Kernels written for (X, Y); tries (A, B), then (B, A) with the sink flipped.
template <Scalar T>
bool analytic(const Shape<T>& a, const Pose<T>& pa, const Shape<T>& b, const Pose<T>& pb, bool convex_b,
              int rim_points, Sink<T>& sink) {
  if (const auto* hb = std::get_if<HalfSpace<T>>(&b)) {
    if (std::holds_alternative<HalfSpace<T>>(a)) return true;  // two static infinite solids: nothing
    against_half_space(a, pa, *hb, pb, rim_points, sink);
    return true;
  }
  const auto* sa = std::get_if<Sphere<T>>(&a);
  const auto* ca = std::get_if<Capsule<T>>(&a);
  if (sa) {
    if (const auto* sb = std::get_if<Sphere<T>>(&b)) return balls(pa.position, sa->radius, pb.position, sb->radius, sink), true;
    if (const auto* bb = std::get_if<Box<T>>(&b)) return sphere_box(*sa, pa, *bb, pb, sink), true;
    if (const auto* cb = std::get_if<Capsule<T>>(&b)) return sphere_capsule(*sa, pa, *cb, pb, sink), true;
    if (const auto* hb = std::get_if<ConvexHull<T>>(&b))
      return sphere_polyhedron(*sa, pa, hb->data->vertices, hb->data->triangles, pb, sink), true;
    if (const auto* mb = std::get_if<Mesh<T>>(&b); mb && convex_b)
      return sphere_polyhedron(*sa, pa, mb->data->vertices, mb->data->triangles, pb, sink), true;
  }
  if (ca) {
    if (const auto* cb = std::get_if<Capsule<T>>(&b)) return capsule_capsule(*ca, pa, *cb, pb, sink), true;
  }
  return false;
}

// A convex pair through FCL (GJK/EPA, libccd; FCL's own box-box): FCL's deepest normal, or the
// nearest points' direction when FCL reports nothing but GJK puts them within the margin, then
// the manifold clipped around it (manifold.hpp) in place of FCL's points.
template <Scalar T>
void fcl_convex_contacts(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b, const Pose<T>& pb,
                         BodyIndex id_b, std::vector<Contact<T>>& out, const ContactOptions<T>& options, Sink<T>& sink) {
  const std::size_t first = out.size();
  if (fcl_contacts(a, pa, id_a, b, pb, id_b, out) == 0 && options.margin > T(0) && a.convex() && b.convex())
    fcl_margin_contact(a, pa, id_a, b, pb, id_b, double(options.margin), out);
  const ShapeKind ka = a.kind(), kb = b.kind();
  if (out.size() > first && a.convex() && b.convex() && ka != ShapeKind::sphere && kb != ShapeKind::sphere) {
    // Replace GJK/EPA's single point by the clipped manifold around its normal.
    const auto deepest = std::max_element(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                                          [](const Contact<T>& x, const Contact<T>& y) { return x.depth < y.depth; });
    const Contact<T> reference = *deepest;
    const std::size_t fcl_end = out.size();
    sink.flip = false;
    const bool clipped = clip_manifold(a.shape(), pa, b.shape(), pb, reference.normal_world, options.margin,
                                       options.manifold_reach, options.cylinder_rim_points, [&](const Vec3<T>& p, T depth) {
                                         sink.emit(p, reference.normal_world, depth);
                                       });
    if (clipped) out.erase(out.begin() + static_cast<std::ptrdiff_t>(first), out.begin() + static_cast<std::ptrdiff_t>(fcl_end));
    else out.resize(fcl_end);
  }
}

// Box A against box B in closed form (box_box.hpp); false when it leaves the pair to FCL (boxes
// apart within the margin whose nearest features are not a face over a face or crossing edges).
template <Scalar T>
bool box_box(const Box<T>& a, const Pose<T>& pa, const Box<T>& b, const Pose<T>& pb, Sink<T>& sink) {
  BoxBoxManifold<T> m;
  const BoxBoxStatus status = box_box_manifold(a, pa, b, pb, sink.margin, sink.reach, m);
  if (status == BoxBoxStatus::undecided) return false;
  sink.flip = false;
  for (int i = 0; i < m.count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    sink.emit(m.points[k], m.normal, -m.separations[k], m.features[k]);
  }
  return true;
}

// What every path ends with: nothing non-finite leaves the narrow phase, whatever the source,
// and contacts closer than the merge distance are one.
template <Scalar T>
std::size_t finish_contacts(std::vector<Contact<T>>& out, std::size_t first, const ContactOptions<T>& options) {
  out.erase(std::remove_if(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                           [](const Contact<T>& c) {
                             return !c.point_world.allFinite() || !c.normal_world.allFinite() || !std::isfinite(c.depth);
                           }),
            out.end());
  merge_close(out, first, options.merge_distance);
  return out.size() - first;
}

/// The narrow phase of a convex pair through FCL and the clipped manifold, as box-box went
/// before box_box.hpp: kept for the benchmark and the tests that compare the two. Poses valid.
template <Scalar T>
std::size_t append_contacts_fcl(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                                const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                                const ContactOptions<T>& options = {}) {
  require_valid(options);
  const std::size_t first = out.size();
  Sink<T> sink{out, id_a, id_b, options.margin, options.manifold_reach};
  fcl_convex_contacts(a, pa, id_a, b, pb, id_b, out, options, sink);
  return finish_contacts(out, first, options);
}

// The narrow phase of a compound pair (compound_contacts.hpp, included at the end).
template <Scalar T>
std::size_t compound_contacts(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                              const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                              const ContactOptions<T>& options);

}  // namespace detail

/// append_contacts for a caller whose poses are valid by construction (the world's: its states
/// are checked when set and after every step): the two pose checks, 5 % of a 1 000-sphere pile's
/// step, become debug asserts. Ids and options are still checked.
template <Scalar T>
std::size_t append_contacts_at_valid_poses(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                                           const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                                           const ContactOptions<T>& options = {}) {
  if (id_a == id_b) throw InvalidArgument(detail::concat("contacts of body ", id_a, " with itself were asked for"));
  RIGID_ASSERT(pa.all_finite() && orthonormality_error(pa.rotation) <= T(1e-3));
  RIGID_ASSERT(pb.all_finite() && orthonormality_error(pb.rotation) <= T(1e-3));
  require_valid(options);
  if (a.compound() || b.compound()) return detail::compound_contacts(a, pa, id_a, b, pb, id_b, out, options);
  const std::size_t first = out.size();
  detail::Sink<T> sink{out, id_a, id_b, options.margin, options.manifold_reach};
  const auto* box_a = std::get_if<Box<T>>(&a.shape());
  const auto* box_b = std::get_if<Box<T>>(&b.shape());
  bool done = box_a && box_b && detail::box_box(*box_a, pa, *box_b, pb, sink);
  if (!done) done = detail::analytic(a.shape(), pa, b.shape(), pb, b.convex(), options.cylinder_rim_points, sink);
  if (!done) {
    sink.flip = true;
    done = detail::analytic(b.shape(), pb, a.shape(), pa, a.convex(), options.cylinder_rim_points, sink);
  }
  const auto* sphere_a = std::get_if<Sphere<T>>(&a.shape());
  const auto* sphere_b = std::get_if<Sphere<T>>(&b.shape());
  const auto* mesh_a = std::get_if<Mesh<T>>(&a.shape());
  const auto* mesh_b = std::get_if<Mesh<T>>(&b.shape());
  if (!done && ((sphere_a && mesh_b && !b.convex()) || (sphere_b && mesh_a && !a.convex()))) {
    // FCL's BVH finds the triangles; the contacts are computed here.
    thread_local std::vector<std::pair<int, int>> pairs;
    thread_local std::vector<std::uint32_t> triangles;
    pairs.clear();
    triangles.clear();
    detail::fcl_primitive_pairs(a, pa, b, pb, pairs);
    for (const auto& [ta, tb] : pairs) {
      const int t = sphere_a ? tb : ta;
      if (t >= 0) triangles.push_back(static_cast<std::uint32_t>(t));
    }
    sink.flip = sphere_b != nullptr;
    if (sphere_a) detail::sphere_mesh(*sphere_a, pa, *mesh_b, pb, triangles, sink);
    else detail::sphere_mesh(*sphere_b, pb, *mesh_a, pa, triangles, sink);
    done = true;
  }
  if (!done && (!a.convex() || !b.convex())) {
    // A non-convex mesh: contacts triangle by triangle, against each triangle's own plane.
    thread_local std::vector<std::pair<int, int>> pairs;
    pairs.clear();
    // FCL's BVH: the triangles that cross the other body (or, for two meshes, the
    // triangle pairs that cross each other).
    detail::fcl_primitive_pairs(a, pa, b, pb, pairs);
    if (a.convex() || b.convex()) {
      // Widen by the triangles around each crossing one (see Collider::neighbours).
      const Collider<T>& m = a.convex() ? b : a;
      thread_local std::vector<int> triangles;
      triangles.clear();
      for (const auto& [ia, ib] : pairs) {
        const int t = a.convex() ? ib : ia;
        if (t < 0) continue;
        const auto [first_n, last_n] = m.neighbours(t);
        triangles.insert(triangles.end(), first_n, last_n);
      }
      std::sort(triangles.begin(), triangles.end());
      triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
      pairs.clear();
      for (const int t : triangles) pairs.emplace_back(a.convex() ? -1 : t, a.convex() ? t : -1);
    }
    detail::mesh_contacts(a, pa, b, pb, pairs, options, sink);
    done = true;
  }
  if (!done) detail::fcl_convex_contacts(a, pa, id_a, b, pb, id_b, out, options, sink);
  return detail::finish_contacts(out, first, options);
}

/// Appends the contacts of body A (collider a at pose pa, world frame) with body B to `out`
/// (normal_world from B towards A, depth >= 0) and returns how many it appended. `out` is the
/// caller's, reused across calls: nothing is allocated once it has grown. Throws
/// InvalidArgument for A == B, a non-finite or non-rotation pose, or a negative or non-finite
/// margin or merge distance, before anything is appended.
template <Scalar T>
std::size_t append_contacts(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                            const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                            const ContactOptions<T>& options = {}) {
  if (id_a == id_b) throw InvalidArgument(detail::concat("contacts of body ", id_a, " with itself were asked for"));
  require_valid_pose(pa, "pose of body A");
  require_valid_pose(pb, "pose of body B");
  return append_contacts_at_valid_poses(a, pa, id_a, b, pb, id_b, out, options);
}

/// Convenience: the contact set as a new vector (allocates; for tests and one-off queries).
template <Scalar T>
[[nodiscard]] std::vector<Contact<T>> contacts(const Collider<T>& a, const Pose<T>& pa, const Collider<T>& b,
                                               const Pose<T>& pb, BodyIndex id_a = 0, BodyIndex id_b = 1,
                                               const ContactOptions<T>& options = {}) {
  std::vector<Contact<T>> out;
  append_contacts(a, pa, id_a, b, pb, id_b, out, options);
  return out;
}

}  // namespace rigid

#include "rigid/collision/compound_contacts.hpp"  // after append_contacts_at_valid_poses, which it calls
