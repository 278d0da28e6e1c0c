#pragma once
/// @file
/// The convex hull of a point set, by Qhull (the reentrant C library, libqhull_r: Quickhull
/// with facet merging, Barber, Dobkin, Huhdanpaa 1996; O(n log n) expected). Near-coplanar
/// input is where a hull with one fixed tolerance goes wrong (faces found twice, or a face
/// list that never stops growing); Qhull's merging is what keeps the answer a convex polytope
/// at any precision, so the library relies on it rather than on a hull of its own.
///
/// The result, for float, double and long double alike:
///   - is a closed, consistently outward-wound triangle mesh of a convex polytope: every edge
///     in exactly two triangles, once each way, V - E + F = 2;
///   - has input points as vertices, copied bit for bit, and no unused vertex;
///   - leaves no input point more than convex_hull_tolerance(points) in front of any face
///     plane (twice convex_hull_width, below).
/// Qhull computes in double, on the points moved to their bounding-box centre first, so a
/// cloud 1e6 m from the origin loses nothing to its offset. Points closer to the hull being
/// built than the width are not made vertices (Qhull's 'W' option): a cluster of nearly
/// coincident points gives one vertex rather than a micro-hull of slivers whose planes
/// round-off would tilt. Facets coplanar to Qhull's round-off are merged (its default 'C-0'),
/// so faces stay flat to ~1e-14 of the diagonal, and each merged polygon is triangulated by
/// cutting off its best-shaped ear first, which never makes a triangle of three collinear
/// vertices. Input flat within the width (coincident, collinear or coplanar points) has no
/// solid hull and is refused, saying which.
///
/// Qhull itself comes in through qhull.hpp, which keeps its names and macros out of every
/// translation unit that includes rigid (and says how to use Qhull directly as well).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <new>
#include <queue>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rigid/collision/qhull.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid {

/// Points closer than convex_hull_width to the hull being built are not made vertices
/// (Qhull's 'W' option), and input thinner than it in every direction but two is refused as
/// flat. It is 1e-9 of the bounding-box diagonal D, which keeps near-coincident points
/// (1e-12 D apart) to one vertex while staying far above double round-off on centred
/// coordinates (~1e-16 D), or two units in the last place of T at the largest coordinate if
/// that is more: below it, the input's own rounding (6e-8 relative in float) would pass for
/// shape. In m (the points' units); throws InvalidArgument for no points.
template <Scalar T>
[[nodiscard]] T convex_hull_width(const std::vector<Vec3<T>>& points);

/// How far (m) an input point may lie in front of a face plane of make_convex_hull's result:
/// points left out by the width above sit at most that far outside, Qhull's facets are flat
/// to a few 1e-15 D, and a triangle cut from a merged face inherits that flatness tilted by
/// its shape. The measured worst cases are in tests/collision/test_convex_hull.cpp.
template <Scalar T>
[[nodiscard]] T convex_hull_tolerance(const std::vector<Vec3<T>>& points) {
  return T(2) * convex_hull_width(points);
}

namespace detail::hull {

// The bounding box's centre and diagonal, and the largest coordinate, in a type at least
// as wide as double.
template <Scalar T>
struct Bounds {
  using Wide = std::conditional_t<(sizeof(T) > sizeof(double)), T, double>;
  Vec3<Wide> centre;
  double diagonal;
  double width;
};

template <Scalar T>
[[nodiscard]] Bounds<T> bounds(const std::vector<Vec3<T>>& points) {
  using Wide = typename Bounds<T>::Wide;
  Vec3<Wide> lo = points.at(0).template cast<Wide>(), hi = lo;
  for (const auto& p : points) lo = lo.cwiseMin(p.template cast<Wide>()), hi = hi.cwiseMax(p.template cast<Wide>());
  const double diagonal = double((hi - lo).norm());
  const double largest = double(std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()));
  const double width = std::max(1e-9 * diagonal, 2 * double(std::numeric_limits<T>::epsilon()) * largest);
  return {(lo + hi) / Wide(2), diagonal, width};
}

using Triangle = std::array<std::uint32_t, 3>;

// Triangulates a convex polygon (point indices in winding order, coordinates xyz of point i
// at xyz[3 i]) whose vertices are coplanar to round-off, with plane normal n: repeatedly cuts
// off the ear that is highest over its chord relative to the chord's length. A convex polygon
// always has such an ear of positive height, so no triangle runs along three collinear
// vertices, and cutting keeps the winding.
inline void triangulate_polygon(const std::vector<std::uint32_t>& polygon, const double* xyz, const double* n,
                                std::vector<Triangle>& out) {
  const std::size_t k = polygon.size();
  if (k == 3) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return;
  }
  std::vector<std::size_t> prev(k), next(k);
  std::vector<std::uint32_t> version(k, 0);
  for (std::size_t i = 0; i < k; ++i) prev[i] = (i + k - 1) % k, next[i] = (i + 1) % k;
  // Measured along the polygon's own winding (Newell's normal), so that an ear's sign does
  // not hang on which way round the caller's normal points.
  double newell = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const double* a = xyz + 3 * std::size_t(polygon[i]);
    const double* b = xyz + 3 * std::size_t(polygon[(i + 1) % k]);
    newell += n[0] * (a[1] - b[1]) * (a[2] + b[2]) + n[1] * (a[2] - b[2]) * (a[0] + b[0]) +
              n[2] * (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double side = newell < 0 ? -1.0 : 1.0;
  auto quality = [&](std::size_t i) {
    const double* a = xyz + 3 * std::size_t(polygon[prev[i]]);
    const double* v = xyz + 3 * std::size_t(polygon[i]);
    const double* b = xyz + 3 * std::size_t(polygon[next[i]]);
    const double va[3] = {v[0] - a[0], v[1] - a[1], v[2] - a[2]};
    const double bv[3] = {b[0] - v[0], b[1] - v[1], b[2] - v[2]};
    const double ba[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    // (v - a) x (b - v) . n: twice the ear's area, positive for a convex corner.
    const double twice_area = (va[1] * bv[2] - va[2] * bv[1]) * n[0] + (va[2] * bv[0] - va[0] * bv[2]) * n[1] +
                              (va[0] * bv[1] - va[1] * bv[0]) * n[2];
    const double chord2 = ba[0] * ba[0] + ba[1] * ba[1] + ba[2] * ba[2];
    return chord2 > 0 ? side * twice_area / chord2 : -std::numeric_limits<double>::infinity();
  };
  struct Ear {
    double quality;
    std::size_t corner;
    std::uint32_t version;
    bool operator<(const Ear& o) const { return quality < o.quality; }
  };
  std::priority_queue<Ear> ears;
  for (std::size_t i = 0; i < k; ++i) ears.push({quality(i), i, 0});
  std::size_t left = k;
  while (left > 3) {
    const Ear ear = ears.top();
    ears.pop();
    if (ear.version != version[ear.corner]) continue;  // superseded by a neighbour's cut
    const std::size_t i = ear.corner, a = prev[i], b = next[i];
    out.push_back({polygon[a], polygon[i], polygon[b]});
    version[i] = std::numeric_limits<std::uint32_t>::max();  // gone
    next[a] = b, prev[b] = a;
    --left;
    ears.push({quality(a), a, ++version[a]});
    ears.push({quality(b), b, ++version[b]});
  }
  std::size_t i = 0;
  while (version[i] == std::numeric_limits<std::uint32_t>::max()) ++i;
  out.push_back({polygon[prev[i]], polygon[i], polygon[next[i]]});
}

// Throws unless the triangles form a closed surface with every edge used once in each
// direction; returns six times the enclosed signed volume, whose sign is the winding's.
inline double check_closed_and_volume(const std::vector<Triangle>& tris, const double* xyz) {
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * tris.size());
  double six_volume = 0;
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k)
      edges.push_back(std::uint64_t(t[std::size_t(k)]) << 32 | t[std::size_t((k + 1) % 3)]);
    const double* a = xyz + 3 * std::size_t(t[0]);
    const double* b = xyz + 3 * std::size_t(t[1]);
    const double* c = xyz + 3 * std::size_t(t[2]);
    six_volume += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                  a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::uint64_t e = edges[i], twin = (e << 32) | (e >> 32);
    RIGID_CHECK(i + 1 == edges.size() || edges[i + 1] != e, "convex hull edge (", e >> 32, ", ",
                e & 0xffffffffu, ") is used twice in the same direction");
    RIGID_CHECK(std::binary_search(edges.begin(), edges.end(), twin), "convex hull edge (", e >> 32, ", ",
                e & 0xffffffffu, ") has no opposite edge: the surface is not closed");
  }
  return six_volume;
}

// Input too flat for a solid hull, named by what it is: coincident, collinear or coplanar
// within `width`. xyz are the centred coordinates; empty if the points span a solid.
inline std::string flatness(const std::vector<double>& xyz, double width) {
  const std::size_t n = xyz.size() / 3;
  auto p = [&](std::size_t i) { return Eigen::Map<const Eigen::Vector3d>(xyz.data() + 3 * i); };
  auto argmax = [&](auto&& f) {
    std::size_t best = 0;
    double best_v = -1;
    for (std::size_t i = 0; i < n; ++i)
      if (const double v = f(p(i)); v > best_v) best_v = v, best = i;
    return std::pair{best, best_v};
  };
  // Farthest from the centre, farthest from that, then from their line, then from that plane.
  // (Plain copies, not structured bindings: clang 14 cannot capture those in a lambda.)
  const Eigen::Vector3d a = p(argmax([](const Eigen::Vector3d& q) { return q.norm(); }).first);
  const auto far = argmax([&](const Eigen::Vector3d& q) { return (q - a).norm(); });
  if (!(far.second > width)) return detail::concat("coincide (all within ", far.second, " m of each other)");
  const Eigen::Vector3d axis = (p(far.first) - a) / far.second;
  const auto off_line = argmax([&](const Eigen::Vector3d& q) { return (q - a).cross(axis).norm(); });
  if (!(off_line.second > width))
    return detail::concat("are collinear (all within ", off_line.second, " m of one line)");
  const Eigen::Vector3d normal = axis.cross(p(off_line.first) - a).normalized();
  const auto off_plane = argmax([&](const Eigen::Vector3d& q) { return std::abs((q - a).dot(normal)); });
  if (!(off_plane.second > width))
    return detail::concat("are coplanar (all within ", off_plane.second, " m of one plane)");
  return {};
}

}  // namespace detail::hull

template <Scalar T>
[[nodiscard]] T convex_hull_width(const std::vector<Vec3<T>>& points) {
  if (points.empty()) throw InvalidArgument("the convex hull width needs points, got none");
  return T(detail::hull::bounds(points).width);
}

/// The convex hull of points (body frame, m) as a collision shape, with the properties the
/// file comment lists. Throws InvalidArgument for fewer than 4 points, a non-finite point or
/// input flat within convex_hull_width (saying whether it is coincident, collinear or
/// coplanar), NumericalError if Qhull fails otherwise.
template <Scalar T>
[[nodiscard]] ConvexHull<T> make_convex_hull(const std::vector<Vec3<T>>& points) {
  namespace q = detail::qhull_c;
  const std::size_t n = points.size();
  if (n < 4) throw InvalidArgument(detail::concat("a convex hull needs at least 4 points, got ", n));
  if (n > std::size_t(std::numeric_limits<int>::max() / 3))
    throw InvalidArgument(detail::concat("a convex hull takes at most ", std::numeric_limits<int>::max() / 3,
                                         " points, got ", n));
  for (std::size_t i = 0; i < n; ++i)
    if (!points[i].allFinite())
      throw InvalidArgument(detail::concat("convex hull point ", i, " is not finite: (", points[i].transpose(), ")"));

  // Centred on the bounding box, in double (long double is centred before it is rounded).
  const detail::hull::Bounds<T> box = detail::hull::bounds(points);
  using Wide = typename detail::hull::Bounds<T>::Wide;
  std::vector<double> xyz(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) xyz[3 * i + std::size_t(k)] = double(Wide(points[i][k]) - box.centre[k]);
  const double width = box.width;
  if (const std::string flat = detail::hull::flatness(xyz, width); !flat.empty())
    throw InvalidArgument(detail::concat("convex hull points ", flat, ": the hull of ", n,
                                         " points has no volume"));

  detail::hull::CapturedStream messages;
  detail::hull::QhullRun run(messages.get());
  q::qhT* qh = run.get();
  char options[64];
  std::snprintf(options, sizeof options, "qhull W%.6g", width);
  const int code = q::qh_new_qhull(qh, 3, int(n), xyz.data(), 0u, options, messages.get(), messages.get());
  if (code == detail::hull::qhull_error_singular)
    throw InvalidArgument(detail::concat("convex hull points are coplanar or collinear: Qhull finds the input flat (",
                                         messages.text(), ")"));
  if (code == detail::hull::qhull_error_memory) throw std::bad_alloc();
  if (code != detail::hull::qhull_ok)
    throw NumericalError(detail::concat("convex hull of ", n, " points: Qhull failed with code ", code, " (",
                                        messages.text(), ")"));

  const double* first = qh->first_point;
  auto id = [&](q::vertexT* v) {
    const std::ptrdiff_t offset = v->point - first;
    RIGID_CHECK(offset >= 0 && offset % 3 == 0 && std::size_t(offset / 3) < n, "Qhull vertex ", offset,
                " is not an input point");
    return std::uint32_t(offset / 3);
  };
  std::vector<detail::hull::Triangle> tris;
  std::vector<std::uint32_t> polygon;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (q::facetT* f = qh->facet_list; f && f->next; f = f->next) {
    if (f->simplicial) {
      // Qhull lists a simplicial facet's vertices clockwise seen from outside when toporient
      // (qh_ORIENTclock 0), counter-clockwise otherwise; the mesh winds counter-clockwise.
      std::array<std::uint32_t, 3> v{};
      std::size_t k = 0;
      detail::hull::for_each_in<q::vertexT>(f->vertices, [&](q::vertexT* vx) {
        RIGID_CHECK(k < 3, "Qhull simplicial facet ", f->id, " has more than 3 vertices");
        v[k++] = id(vx);
      });
      RIGID_CHECK(k == 3, "Qhull simplicial facet ", f->id, " has ", k, " vertices");
      if (f->toporient) tris.push_back({v[1], v[0], v[2]});
      else tris.push_back({v[0], v[1], v[2]});
      continue;
    }
    // A merged facet: its ridges are its edges. A ridge whose top facet this is runs from its
    // second vertex to its first, counter-clockwise seen from outside, the other way for the
    // bottom facet, so they chain into the boundary polygon in the mesh's winding.
    edges.clear();
    detail::hull::for_each_in<q::ridgeT>(f->ridges, [&](q::ridgeT* r) {
      std::array<std::uint32_t, 2> e{};
      std::size_t k = 0;
      detail::hull::for_each_in<q::vertexT>(r->vertices, [&](q::vertexT* vx) {
        RIGID_CHECK(k < 2, "Qhull ridge ", r->id, " has more than 2 vertices");
        e[k++] = id(vx);
      });
      RIGID_CHECK(k == 2, "Qhull ridge ", r->id, " has ", k, " vertices");
      edges.push_back(r->top == f ? std::pair{e[1], e[0]} : std::pair{e[0], e[1]});
    });
    RIGID_CHECK(edges.size() >= 3, "Qhull facet ", f->id, " has ", edges.size(), " ridges");
    std::sort(edges.begin(), edges.end());
    polygon.clear();
    std::uint32_t at = edges.front().first;
    do {
      polygon.push_back(at);
      const auto it = std::lower_bound(edges.begin(), edges.end(), std::pair{at, std::uint32_t(0)});
      RIGID_CHECK(it != edges.end() && it->first == at && polygon.size() <= edges.size(), "Qhull facet ", f->id,
                  "'s ridges do not chain into one polygon");
      at = it->second;
    } while (at != polygon.front());
    RIGID_CHECK(polygon.size() == edges.size(), "Qhull facet ", f->id, "'s ridges form more than one loop");
    detail::hull::triangulate_polygon(polygon, xyz.data(), f->normal, tris);
  }

  const double six_volume = detail::hull::check_closed_and_volume(tris, xyz.data());
  // Closed and consistent, so the sign of the volume is the winding's: outward is positive.
  RIGID_CHECK(six_volume > 0, "Qhull's hull of ", n, " points winds inward or encloses no volume (6 V = ",
              six_volume, ")");

  // The vertices the triangles use, in input order.
  constexpr std::uint32_t unused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> index(n, unused);
  for (const auto& t : tris)
    for (auto i : t) index[i] = 0;
  auto data = std::make_shared<ConvexHullData<T>>();
  for (std::size_t i = 0; i < n; ++i)
    if (index[i] != unused) index[i] = std::uint32_t(data->vertices.size()), data->vertices.push_back(points[i]);
  data->triangles.reserve(tris.size());
  for (const auto& t : tris) data->triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
  return ConvexHull<T>{std::move(data)};
}

}  // namespace rigid
