#pragma once
/// @file
/// The contacts of a non-convex mesh, from the triangles (or triangle pairs) FCL's BVH found:
/// a sphere against the triangles by their closest points, and any other body against each
/// triangle's own plane by feature clipping, because FCL's per-triangle EPA gives sideways
/// normals and depths up to a triangle's size (measured). narrow_phase.hpp hands the mesh pairs
/// here; apart from it because the mesh rules (which triangle a point belongs to, which faces
/// face each other) are a subject of their own.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <variant>
#include <vector>

#include "rigid/collision/closest_on_segment_triangle.hpp"
#include "rigid/collision/collider.hpp"
#include "rigid/collision/contact_options.hpp"
#include "rigid/collision/contact_sink.hpp"
#include "rigid/collision/half_space_contacts.hpp"  // plane_candidates
#include "rigid/collision/manifold.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid::detail {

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

}  // namespace rigid::detail
