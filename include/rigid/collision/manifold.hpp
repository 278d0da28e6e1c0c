#pragma once
/// @file
/// Contact manifolds by feature clipping, for convex pairs where FCL's GJK/EPA gives a single
/// point (box-cylinder, cylinder-cylinder, hull-box, ...). Given the contact normal n (B -> A),
/// take the feature of A most extreme along -n and of B along +n (a face polygon, an edge
/// segment or a point), project both onto the plane orthogonal to n, clip one against the
/// other (Sutherland and Hodgman 1974, "Reentrant polygon clipping", CACM 17), and measure at
/// every clipped point the gap between the two surfaces along n. This is the usual reference /
/// incident face construction (e.g. Ericson, "Real-Time Collision Detection", 2005, §5.x, and
/// the box-box clipping of ODE): the points are exact for polyhedral features, the depths are
/// exact for flat features, and a cylinder cap is its inscribed regular K-gon.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid::detail {

template <Scalar T>
struct Feature {
  /// World points; for a polygon (>= 3) counter-clockwise about the feature's outward normal
  /// after sort_polygon. At most 2 points: an edge or a point.
  static constexpr int max_points = 32;
  std::array<Vec3<T>, max_points> points;
  /// Per point, which vertex of the shape it is (box corner bits x = 1, y = 2, z = 4; a hull's
  /// vertex index; cylinder_rim_slot; a capsule's segment end 0 (-z) or 1 (+z)), as
  /// plane_candidates numbers them.
  std::array<std::uint32_t, max_points> ids{};
  int count = 0;
  void push(const Vec3<T>& p, std::uint32_t id = 0) {
    if (count < max_points) {
      ids[static_cast<std::size_t>(count)] = id;
      points[static_cast<std::size_t>(count++)] = p;
    }
  }
};

/// A cylinder's rim point as a vertex number: per cap (side +z: 0, -z: 1) its deepest rim point
/// (slot 0) and its K body-fixed polygon points (slots 1..K).
inline constexpr std::uint32_t cylinder_rim_slot(bool plus_z, int polygon_point, int k) {
  return (plus_z ? 0u : std::uint32_t(k + 1)) + std::uint32_t(polygon_point + 1);
}

/// The cosine test for "this feature faces the direction": within about 1.1 degrees.
template <Scalar T>
constexpr T feature_sin_tolerance() {
  return T(0.02);
}

/// The feature of `shape` at `pose` most extreme along the world direction d (unit).
template <Scalar T>
void extreme_feature(const Shape<T>& shape, const Pose<T>& pose, const Vec3<T>& d, int rim_points, Feature<T>& f) {
  f.count = 0;
  const Vec3<T> dl = pose.rotation.transpose() * d;
  const T tol = feature_sin_tolerance<T>();
  auto sgn = [](T v) { return v >= T(0) ? T(1) : T(-1); };
  auto corner_id = [](const Vec3<T>& p) {
    return std::uint32_t(p.x() > T(0) ? 1 : 0) | std::uint32_t(p.y() > T(0) ? 2 : 0) | std::uint32_t(p.z() > T(0) ? 4 : 0);
  };
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Box<T>>) {
          const Vec3<T> h = s.half_extents();
          // Axes nearly orthogonal to d leave both signs: 1, 2 or 4 corners, in cyclic order.
          std::array<int, 3> free{};
          int nfree = 0;
          for (int i = 0; i < 3; ++i)
            if (std::abs(dl[i]) < tol) free[static_cast<std::size_t>(nfree++)] = i;
          if (nfree > 2) return;
          const Vec3<T> base(sgn(dl.x()) * h.x(), sgn(dl.y()) * h.y(), sgn(dl.z()) * h.z());
          if (nfree == 0) {
            f.push(pose.to_world(base), corner_id(base));
          } else if (nfree == 1) {
            for (T sign : {T(1), T(-1)}) {
              Vec3<T> p = base;
              p[free[0]] = sign * h[free[0]];
              f.push(pose.to_world(p), corner_id(p));
            }
          } else {
            constexpr std::array<std::array<int, 2>, 4> cycle{{{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}};
            for (const auto& c : cycle) {
              Vec3<T> p = base;
              p[free[0]] = T(c[0]) * h[free[0]];
              p[free[1]] = T(c[1]) * h[free[1]];
              f.push(pose.to_world(p), corner_id(p));
            }
          }
        } else if constexpr (std::is_same_v<S, Cylinder<T>>) {
          const T radial = std::hypot(dl.x(), dl.y());
          const T hz = s.height / T(2);
          const int rim_k = std::clamp(rim_points, 3, Feature<T>::max_points);
          if (radial < tol) {  // a cap faces d: its rim as a regular polygon
            const int k = rim_k;
            for (int i = 0; i < k; ++i) {
              const T a = T(2) * std::numbers::pi_v<T> * T(i) / T(k);
              f.push(pose.to_world(Vec3<T>(s.radius * std::cos(a), s.radius * std::sin(a), sgn(dl.z()) * hz)),
                     cylinder_rim_slot(dl.z() >= T(0), i, k));
            }
          } else {
            const Vec3<T> rim(dl.x() / radial * s.radius, dl.y() / radial * s.radius, T(0));
            if (std::abs(dl.z()) < tol) {  // the side faces d: a line
              f.push(pose.to_world(Vec3<T>(rim.x(), rim.y(), hz)), cylinder_rim_slot(true, -1, rim_k));
              f.push(pose.to_world(Vec3<T>(rim.x(), rim.y(), -hz)), cylinder_rim_slot(false, -1, rim_k));
            } else {
              f.push(pose.to_world(Vec3<T>(rim.x(), rim.y(), sgn(dl.z()) * hz)),
                     cylinder_rim_slot(dl.z() >= T(0), -1, rim_k));
            }
          }
        } else if constexpr (std::is_same_v<S, Capsule<T>>) {
          const T hz = s.cylinder_height / T(2);
          if (std::abs(dl.z()) < tol && hz > T(0)) {
            const Vec3<T> off = dl.normalized() * s.radius;
            f.push(pose.to_world(Vec3<T>(off.x(), off.y(), off.z() + hz)), 1u);
            f.push(pose.to_world(Vec3<T>(off.x(), off.y(), off.z() - hz)), 0u);
          } else {
            f.push(pose.to_world(support<T>(shape, dl)), dl.z() >= T(0) ? 1u : 0u);
          }
        } else if constexpr (std::is_same_v<S, ConvexHull<T>> || std::is_same_v<S, Mesh<T>>) {
          // (a mesh gets here only when it is convex)
          const auto& vs = s.data->vertices;
          T smax = -std::numeric_limits<T>::infinity();
          T rmax = 0;
          for (const auto& v : vs) smax = std::max(smax, v.dot(dl)), rmax = std::max(rmax, v.norm());
          const T slack = T(1e-3) * rmax;
          for (std::size_t i = 0; i < vs.size(); ++i)
            if (vs[i].dot(dl) >= smax - slack) f.push(pose.to_world(vs[i]), std::uint32_t(i));
        } else {
          f.push(pose.to_world(support<T>(shape, dl)));
        }
      },
      shape);
}

template <Scalar T>
struct Point2 {
  T u, v;
  Vec3<T> p3;  ///< the 3D point on the feature it came from
};

/// A polygon in the contact plane, fixed capacity (no allocation per contact): clipping a
/// K-gon by an M-gon gives at most K + M vertices.
template <Scalar T>
struct Poly {
  std::array<Point2<T>, 2 * Feature<T>::max_points> p;
  std::size_t n = 0;
  void clear() { n = 0; }
  void push_back(const Point2<T>& q) {
    if (n < p.size()) p[n++] = q;
  }
  [[nodiscard]] std::size_t size() const { return n; }
  [[nodiscard]] bool empty() const { return n == 0; }
  const Point2<T>& operator[](std::size_t i) const { return p[i]; }
  auto begin() { return p.begin(); }
  auto end() { return p.begin() + static_cast<std::ptrdiff_t>(n); }
  auto begin() const { return p.begin(); }
  auto end() const { return p.begin() + static_cast<std::ptrdiff_t>(n); }
};

/// Orders a polygon counter-clockwise in (u, v), by angle about its centroid starting just
/// above -pi (the order of atan2, without it): points below the centroid (v < 0) first, then
/// those at angles [0, pi), then those at pi; within a class (less than a half-turn wide) by
/// the sign of the cross product.
template <Scalar T>
void sort_ccw(Poly<T>& poly) {
  T cu = 0, cv = 0;
  for (const auto& p : poly) cu += p.u, cv += p.v;
  cu /= T(poly.size()), cv /= T(poly.size());
  auto half = [&](const Point2<T>& p) {
    const T du = p.u - cu, dv = p.v - cv;
    return dv < T(0) ? 0 : (dv > T(0) || du >= T(0) ? 1 : 2);
  };
  std::sort(poly.begin(), poly.end(), [&](const Point2<T>& a, const Point2<T>& b) {
    const int ha = half(a), hb = half(b);
    if (ha != hb) return ha < hb;
    return (a.u - cu) * (b.v - cv) - (a.v - cv) * (b.u - cu) > T(0);
  });
}

/// Height along n of the plane through a polygon feature, above the lateral position of x:
/// the surface point x + t n with (x + t n - q) . m = 0.
template <Scalar T>
bool plane_height(const Poly<T>& poly, const Vec3<T>& n, const Vec3<T>& x, T& height) {
  Vec3<T> m = Vec3<T>::Zero(), q = Vec3<T>::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec3<T>& a = poly[i].p3;
    const Vec3<T>& b = poly[(i + 1) % poly.size()].p3;
    m += a.cross(b);  // Newell's normal
    q += a;
  }
  q /= T(poly.size());
  const T mn = m.dot(n);
  if (!(std::abs(mn) > T(1e-6) * m.norm())) return false;
  height = x.dot(n) + (q - x).dot(m) / mn;
  return true;
}

/// Builds the manifold: if the surfaces are within `margin` at some clipped point, emit(point,
/// depth) for each clipped point where they are within max(margin, reach) (depth < 0: apart).
/// Returns false when the features do not give one (point features, crossing edges, nothing
/// within the margin): the caller keeps its single contact then.
template <Scalar T, typename Emit>
bool clip_features(const Feature<T>& fa, const Feature<T>& fb, const Vec3<T>& n, T margin, T reach, Emit&& emit) {
  if (fa.count < 3 && fb.count < 3) return false;
  // An orthonormal frame (u, v, n).
  const Vec3<T> helper = std::abs(n.x()) < T(0.6) ? Vec3<T>::UnitX() : Vec3<T>::UnitY();
  const Vec3<T> u = n.cross(helper).normalized();
  const Vec3<T> v = n.cross(u);
  auto project = [&](const Feature<T>& f) {
    Poly<T> out;
    for (int i = 0; i < f.count; ++i) {
      const Vec3<T>& p = f.points[static_cast<std::size_t>(i)];
      out.push_back({p.dot(u), p.dot(v), p});
    }
    if (out.size() >= 3) sort_ccw(out);
    return out;
  };
  // Heights along n: A's surface lies below B's where they overlap; depth = h_B - h_A.
  bool a_is_subject = true;
  Poly<T> subject = project(fa), clip = project(fb);
  if (clip.size() < 3) {
    if (subject.size() < 3) return false;  // edge against edge: FCL's point is the answer
    std::swap(subject, clip);
    a_is_subject = false;
  }
  // Sutherland-Hodgman: clip the subject by each edge's inner half-plane of the (convex, CCW)
  // clip polygon, interpolating the subject's 3D points along its own edges.
  Poly<T> next;
  const bool subject_is_segment = subject.size() == 2;
  const bool subject_is_point = subject.size() == 1;
  for (std::size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const auto& c0 = clip[e];
    const auto& c1 = clip[(e + 1) % clip.size()];
    auto side = [&](const Point2<T>& p) { return (c1.u - c0.u) * (p.v - c0.v) - (c1.v - c0.v) * (p.u - c0.u); };
    next.clear();
    const std::size_t m = subject.size();
    const std::size_t edges = subject_is_segment ? 1 : m;
    if (subject_is_point) {
      if (side(subject[0]) < T(0)) subject.clear();
      continue;
    }
    if (subject_is_segment) {
      // A segment: keep the part inside.
      const T s0 = side(subject[0]), s1 = side(subject[1]);
      if (s0 < T(0) && s1 < T(0)) { subject.clear(); break; }
      auto cut = [&](const Point2<T>& p, const Point2<T>& q, T sp, T sq) {
        const T t = sp / (sp - sq);
        return Point2<T>{p.u + t * (q.u - p.u), p.v + t * (q.v - p.v), p.p3 + t * (q.p3 - p.p3)};
      };
      next.push_back(s0 >= T(0) ? subject[0] : cut(subject[0], subject[1], s0, s1));
      next.push_back(s1 >= T(0) ? subject[1] : cut(subject[0], subject[1], s0, s1));
    } else {
      for (std::size_t i = 0; i < edges; ++i) {
        const auto& p = subject[i];
        const auto& q = subject[(i + 1) % m];
        const T sp = side(p), sq = side(q);
        if (sp >= T(0)) next.push_back(p);
        if ((sp >= T(0)) != (sq >= T(0))) {
          const T t = sp / (sp - sq);
          next.push_back({p.u + t * (q.u - p.u), p.v + t * (q.v - p.v), p.p3 + t * (q.p3 - p.p3)});
        }
      }
    }
    std::swap(subject, next);
  }
  if (subject.empty()) return false;
  std::array<T, 2 * Feature<T>::max_points> depths{};
  std::array<Vec3<T>, 2 * Feature<T>::max_points> mids;
  bool touching = false;
  for (std::size_t i = 0; i < subject.size(); ++i) {
    const auto& p = subject[i];
    T h_other;
    if (!plane_height(clip, n, p.p3, h_other)) return false;
    const T h_self = p.p3.dot(n);
    const T h_a = a_is_subject ? h_self : h_other;
    const T h_b = a_is_subject ? h_other : h_self;
    depths[i] = h_b - h_a;
    mids[i] = p.p3 + ((h_a + h_b) / T(2) - h_self) * n;
    touching = touching || depths[i] >= -margin;
  }
  if (!touching) return false;
  const T keep = std::max(margin, reach);
  for (std::size_t i = 0; i < subject.size(); ++i)
    if (depths[i] >= -keep) emit(mids[i], depths[i]);
  return true;
}

}  // namespace rigid::detail

namespace rigid::detail {

template <Scalar T, typename Emit>
bool clip_manifold(const Shape<T>& a, const Pose<T>& pa, const Shape<T>& b, const Pose<T>& pb, const Vec3<T>& n,
                   T margin, T reach, int rim_points, Emit&& emit) {
  Feature<T> fa, fb;
  extreme_feature(a, pa, Vec3<T>(-n), rim_points, fa);
  extreme_feature(b, pb, n, rim_points, fb);
  // A vertex against a vertex or an edge: the caller's single contact is as good. A vertex
  // against a face is kept: its point and depth then come out exact, where EPA's are only
  // within its tolerance (1e-4 measured for a capsule tip on a box).
  if (fa.count + fb.count < 4) return false;
  return clip_features(fa, fb, n, margin, reach, emit);
}

}  // namespace rigid::detail
