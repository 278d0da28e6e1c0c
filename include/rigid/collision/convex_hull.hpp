#pragma once
// The convex hull of a point set, by the incremental (beneath-beyond) algorithm: start from
// a tetrahedron of extreme points, then add each point outside the current hull by deleting
// the faces it sees and coning the horizon to it (de Berg et al., "Computational Geometry",
// ch. 11; Barber, Dobkin, Huhdanpaa 1996 for the coplanarity tolerance). O(n h) for n points
// and h hull faces: meant for the tens to thousands of points of a collision hull.
//
// Points within a relative tolerance of a face count as inside, so coplanar points do not make
// slivers; the result's faces are triangles (a planar face is triangulated).

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "rigid/collision/shapes.hpp"

namespace rigid {

template <Scalar T>
[[nodiscard]] ConvexHull<T> make_convex_hull(const std::vector<Vec3<T>>& points) {
  const std::size_t n = points.size();
  if (n < 4) throw InvalidArgument(detail::concat("a convex hull needs at least 4 points, got ", n));
  for (std::size_t i = 0; i < n; ++i)
    if (!points[i].allFinite()) throw InvalidArgument(detail::concat("convex hull point ", i, " is not finite"));

  Vec3<T> lo = points[0], hi = points[0];
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const T scale = (hi - lo).norm();
  const T eps = T(1e3) * std::numeric_limits<T>::epsilon() * scale;
  if (!(scale > T(0))) throw InvalidArgument("convex hull points all coincide");

  // Initial tetrahedron: extreme in x, farthest from it, farthest from that line, farthest
  // from that plane.
  std::size_t i0 = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (points[i].x() < points[i0].x()) i0 = i;
  auto argmax = [&](auto&& f) {
    std::size_t best = 0;
    T best_v = -1;
    for (std::size_t i = 0; i < n; ++i) {
      const T v = f(points[i]);
      if (v > best_v) best_v = v, best = i;
    }
    return std::pair{best, best_v};
  };
  const auto [i1, d1] = argmax([&](const Vec3<T>& p) { return (p - points[i0]).norm(); });
  const Vec3<T> axis = (points[i1] - points[i0]) / d1;
  const auto [i2, d2] = argmax([&](const Vec3<T>& p) { return (p - points[i0]).cross(axis).norm(); });
  const Vec3<T> pn = axis.cross(points[i2] - points[i0]).normalized();
  const auto [i3, d3] = argmax([&](const Vec3<T>& p) { return std::abs((p - points[i0]).dot(pn)); });
  if (!(d2 > eps) || !(d3 > eps))
    throw InvalidArgument("convex hull points are collinear or coplanar (the hull has no volume)");

  struct Face {
    std::array<std::uint32_t, 3> v;
    Vec3<T> normal;
    T offset;
    bool alive;
  };
  std::vector<Face> faces;
  const Vec3<T> inside = (points[i0] + points[i1] + points[i2] + points[i3]) / T(4);
  auto add_face = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    Vec3<T> nrm = (points[b] - points[a]).cross(points[c] - points[a]);
    if (nrm.dot(points[a] - inside) < T(0)) std::swap(b, c), nrm = -nrm;
    const T len = nrm.norm();
    nrm = len > T(0) ? Vec3<T>(nrm / len) : Vec3<T>::Zero();
    faces.push_back({{a, b, c}, nrm, nrm.dot(points[a]), true});
  };
  const auto u0 = static_cast<std::uint32_t>(i0), u1 = static_cast<std::uint32_t>(i1),
             u2 = static_cast<std::uint32_t>(i2), u3 = static_cast<std::uint32_t>(i3);
  add_face(u0, u1, u2);
  add_face(u0, u1, u3);
  add_face(u0, u2, u3);
  add_face(u1, u2, u3);

  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges, horizon;
  for (std::size_t i = 0; i < n; ++i) {
    if (i == i0 || i == i1 || i == i2 || i == i3) continue;
    const Vec3<T>& p = points[i];
    edges.clear();
    for (auto& f : faces) {
      if (!f.alive || f.normal.dot(p) - f.offset <= eps) continue;
      f.alive = false;
      edges.push_back({f.v[0], f.v[1]});
      edges.push_back({f.v[1], f.v[2]});
      edges.push_back({f.v[2], f.v[0]});
    }
    if (edges.empty()) continue;  // inside (or on) the hull
    // The horizon: edges of the visible region whose twin is not visible.
    horizon.clear();
    for (const auto& e : edges)
      if (std::find(edges.begin(), edges.end(), std::pair{e.second, e.first}) == edges.end())
        horizon.push_back(e);
    const auto up = static_cast<std::uint32_t>(i);
    for (const auto& [a, b] : horizon) {
      // Keep the visible face's orientation: (a, b) was counter-clockwise seen from outside.
      Vec3<T> nrm = (points[b] - points[a]).cross(p - points[a]);
      const T len = nrm.norm();
      nrm = len > T(0) ? Vec3<T>(nrm / len) : Vec3<T>::Zero();
      faces.push_back({{a, b, up}, nrm, nrm.dot(points[a]), true});
    }
    // Dead faces pile up; compact once they dominate so the scan stays O(h).
    if (faces.size() > 64 && std::count_if(faces.begin(), faces.end(), [](const Face& f) { return f.alive; }) * 2 <
                                 static_cast<std::ptrdiff_t>(faces.size()))
      faces.erase(std::remove_if(faces.begin(), faces.end(), [](const Face& f) { return !f.alive; }), faces.end());
  }

  // Keep only the vertices the faces use, renumbered.
  auto data = std::make_shared<ConvexHullData<T>>();
  std::vector<std::uint32_t> index(n, std::numeric_limits<std::uint32_t>::max());
  for (const auto& f : faces) {
    if (!f.alive) continue;
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      auto& slot = index[f.v[k]];
      if (slot == std::numeric_limits<std::uint32_t>::max()) {
        slot = static_cast<std::uint32_t>(data->vertices.size());
        data->vertices.push_back(points[f.v[k]]);
      }
      tri[k] = slot;
    }
    data->triangles.push_back(tri);
  }
  return ConvexHull<T>{std::move(data)};
}

}  // namespace rigid
