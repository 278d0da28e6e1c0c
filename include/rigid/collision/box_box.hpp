#pragma once
/// @file
/// Box against box in closed form: the separating-axis test over the 15 axes (the 3 face
/// normals of each box and the 9 cross products of their edge directions; Gottschalk, Lin and
/// Manocha 1996, "OBBTree"), then the contact manifold of the axis it picks, with no GJK/EPA
/// and no trigonometry:
///
///   face axis   the reference face (that box's face along the axis) and the incident face
///               (the other box's face most anti-parallel to it); the incident face is clipped
///               against the reference face's four side planes (Sutherland and Hodgman 1974,
///               "Reentrant polygon clipping", CACM 17), and every clipped point becomes a
///               contact, its separation its height above the reference plane: up to 8
///               points (the octagon of two squares turned 45 degrees).
///   edge axis   one point, midway between the closest points of the two supporting edges,
///               the separation the axis's.
///
/// A face axis is preferred over an edge axis unless the edge's separation is larger by a
/// relative tolerance (5 % of the face's, as ODE's dBoxBox and Box2D's hull test do), and A's
/// face over B's likewise (2 %): near ties then do not flip the manifold from step to step.
/// Edge axes of nearly parallel edges (sine of their angle below edge_axis_min_sine) are
/// skipped: their direction is round-off there, and the face axes cover them.
///
/// Every point carries a feature key (Contact::feature): which box gives the reference face,
/// the reference and incident faces, and which incident vertex, incident edge crossing a side
/// plane or reference corner the point is (or, edge-edge, the two edges), packed into bits;
/// the key stays the same while the same features touch.
///
/// Eigen only (shapes.hpp, pose.hpp): the narrow phase (narrow_phase.hpp) turns the result into
/// contacts.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid {

/// What box_box_manifold found.
enum class BoxBoxStatus : std::uint8_t {
  apart,      ///< some axis separates the boxes by more than the margin: no contacts
  contacts,   ///< the manifold holds 1 to 8 points
  undecided,  ///< no axis separates them beyond the margin, but the picked face axis gives no
              ///< clipped point within it (boxes apart near an edge or corner): ask a distance query
};

/// Which kind of separating axis box_box_manifold picked.
enum class BoxBoxAxis : std::uint8_t {
  face_a,  ///< a face normal of A: A's face is the reference
  face_b,  ///< a face normal of B: B's face is the reference
  edge,    ///< the cross product of an edge direction of A and one of B
};

/// The manifold of two boxes: points midway between the surfaces, one normal from B towards A.
template <Scalar T>
struct BoxBoxManifold {
  /// At most this many points (a square clipped by a square).
  static constexpr int max_points = 8;
  /// Unit, from B towards A (docs/conventions.md, "The contact convention").
  Vec3<T> normal = Vec3<T>::UnitZ();
  /// The separating-axis test's separation along the picked axis (m, < 0 overlapping): a lower
  /// bound of the boxes' distance; minus the penetration depth when they overlap.
  T axis_separation = T(0);
  /// The kind of axis picked.
  BoxBoxAxis axis = BoxBoxAxis::face_a;
  /// The contact points, world frame, midway between the surfaces along the normal.
  std::array<Vec3<T>, max_points> points;
  /// Per point, the signed distance of the surfaces along the normal (m): < 0 overlapping.
  std::array<T, max_points> separations{};
  /// Per point, its feature key (see the file comment), never 0.
  std::array<std::uint32_t, max_points> features{};
  /// How many points are valid.
  int count = 0;
};

/// Edge axes whose edges make an angle with sine below this are skipped (nearly parallel edges:
/// their cross product is round-off). 1.5e-6 for double, 3.5e-2 for float.
template <Scalar T>
[[nodiscard]] T edge_axis_min_sine() {
  return std::max(T(1e-6), T(100) * std::sqrt(std::numeric_limits<T>::epsilon()));
}

namespace detail {

// A vertex of the clipped incident face in the reference face's frame: (x, y) along its side
// axes, h the height above the reference plane along its outward normal; `id` the point's
// feature (6 bits, see box_feature_*), `edge` the label of the polygon edge that starts here
// (0..3: an incident face edge; 4..7: a reference side plane).
template <Scalar T>
struct ClipVertex {
  T x, y, h;
  std::uint32_t id;
  std::uint32_t edge;
};

// Point ids inside a face contact (6 bits): an incident vertex v (0..3); incident edge e
// crossing side plane p; the reference corner between side planes p < q.
inline constexpr std::uint32_t box_point_vertex(std::uint32_t v) { return v; }
inline constexpr std::uint32_t box_point_crossing(std::uint32_t e, std::uint32_t p) { return 16u | (e << 2) | p; }
inline constexpr std::uint32_t box_point_corner(std::uint32_t p, std::uint32_t q) {
  return 32u | (std::min(p, q) << 2) | std::max(p, q);
}

// Clips `in` (convex, n points) by the half-plane d(x, y) <= 0 of side plane p (label 4 + p).
// A point exactly on the line is inside and creates no crossing.
template <Scalar T, typename D>
int clip_by_side(const std::array<ClipVertex<T>, 8>& in, int n, std::uint32_t p, D&& dist,
                 std::array<ClipVertex<T>, 8>& out) {
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const ClipVertex<T>& a = in[static_cast<std::size_t>(k)];
    const ClipVertex<T>& b = in[static_cast<std::size_t>((k + 1) % n)];
    const T da = dist(a), db = dist(b);
    if (da <= T(0)) {
      ClipVertex<T> keep = a;
      // Leaving through the line at a itself: the boundary from here on lies on plane p.
      if (da == T(0) && db > T(0)) keep.edge = 4u + p;
      if (m < 8) out[static_cast<std::size_t>(m++)] = keep;
    }
    if ((da < T(0) && db > T(0)) || (da > T(0) && db < T(0))) {
      const T t = da / (da - db);
      ClipVertex<T> c{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.h + t * (b.h - a.h), 0u, 0u};
      // Which features cross here: the edge a-b (an incident edge, or a side plane that an
      // earlier clip put there: then a reference corner).
      c.id = a.edge < 4u ? box_point_crossing(a.edge, p) : box_point_corner(a.edge - 4u, p);
      // Entering: the boundary continues along a-b; leaving: along plane p.
      c.edge = da > T(0) ? a.edge : 4u + p;
      if (m < 8) out[static_cast<std::size_t>(m++)] = c;
    }
  }
  return m;
}

// The face manifold: reference box r (pose pr, half extents hr) with its face along axis `ra`
// facing the incident box i, outward normal nr (unit, world); n_out is the pair's normal (B ->
// A) and `kind` 1 (A's face) or 2 (B's face).
template <Scalar T>
BoxBoxStatus box_face_manifold(const Vec3<T>& hr, const Pose<T>& pr, int ra, const Vec3<T>& nr, const Vec3<T>& hi,
                               const Pose<T>& pi, const Vec3<T>& n_out, std::uint32_t kind, T margin, T reach,
                               BoxBoxManifold<T>& out) {
  const int r1 = (ra + 1) % 3, r2 = (ra + 2) % 3;
  const Vec3<T> u = pr.rotation.col(r1), v = pr.rotation.col(r2);
  const T hu = hr[r1], hv = hr[r2];
  const Vec3<T> centre = pr.position + hr[ra] * nr;
  const bool ref_negative = pr.rotation.col(ra).dot(nr) < T(0);
  // The incident face: the face of i most anti-parallel to nr.
  const Vec3<T> cosines = pi.rotation.transpose() * nr;
  int k = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(cosines[c]) > std::abs(cosines[k])) k = c;
  const T toward = cosines[k] > T(0) ? T(-1) : T(1);  // the incident face's outward normal is toward * I_k
  const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
  const Vec3<T> ci = pi.position + toward * hi[k] * pi.rotation.col(k) - centre;
  const Vec3<T> e1 = hi[k1] * pi.rotation.col(k1), e2 = hi[k2] * pi.rotation.col(k2);
  // Its corners in cyclic order (+,+), (-,+), (-,-), (+,-) about I_k1, I_k2.
  constexpr std::array<std::array<int, 2>, 4> cycle{{{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}};
  std::array<ClipVertex<T>, 8> poly, next;
  for (std::uint32_t c = 0; c < 4; ++c) {
    const Vec3<T> w = ci + T(cycle[c][0]) * e1 + T(cycle[c][1]) * e2;
    poly[c] = {w.dot(u), w.dot(v), w.dot(nr), box_point_vertex(c), c};
  }
  int n = 4;
  n = clip_by_side(poly, n, 0u, [&](const ClipVertex<T>& q) { return q.x - hu; }, next);
  n = clip_by_side(next, n, 1u, [&](const ClipVertex<T>& q) { return q.y - hv; }, poly);
  n = clip_by_side(poly, n, 2u, [&](const ClipVertex<T>& q) { return -q.x - hu; }, next);
  n = clip_by_side(next, n, 3u, [&](const ClipVertex<T>& q) { return -q.y - hv; }, poly);
  bool touching = false;
  for (int c = 0; c < n; ++c) touching = touching || poly[static_cast<std::size_t>(c)].h <= margin;
  if (!touching) return BoxBoxStatus::undecided;
  const T keep = std::max(margin, reach);
  const std::uint32_t faces = kind | (std::uint32_t(ra * 2 + (ref_negative ? 1 : 0)) << 2) |
                              (std::uint32_t(k * 2 + (toward < T(0) ? 1 : 0)) << 5);
  out.count = 0;
  for (int c = 0; c < n; ++c) {
    const ClipVertex<T>& q = poly[static_cast<std::size_t>(c)];
    if (!(q.h <= keep)) continue;
    const auto s = static_cast<std::size_t>(out.count++);
    out.points[s] = centre + q.x * u + q.y * v + (q.h / T(2)) * nr;
    out.separations[s] = q.h;
    out.features[s] = faces | (q.id << 8);
  }
  out.normal = n_out;
  return BoxBoxStatus::contacts;
}

}  // namespace detail

/// The contact manifold of box a at pose pa (body A) and box b at pb (body B): normal from B
/// towards A, points midway between the surfaces, each with its separation (< 0 overlapping)
/// and feature key. Boxes within `margin` count as touching; with `reach` > margin, a touching
/// face pair also gives its clipped points up to `reach` apart (speculative, separation > 0).
/// Returns `apart` (nothing within the margin), `contacts`, or `undecided` (the boxes are within
/// the margin along every axis but the picked face gives no point within it: the caller falls
/// back to a distance query). Allocates nothing; no trigonometry.
template <Scalar T>
BoxBoxStatus box_box_manifold(const Box<T>& a, const Pose<T>& pa, const Box<T>& b, const Pose<T>& pb, T margin, T reach,
                              BoxBoxManifold<T>& out) {
  out.count = 0;
  const Vec3<T> ha = a.half_extents(), hb = b.half_extents();
  const Mat3<T>& Ra = pa.rotation;
  const Mat3<T>& Rb = pb.rotation;
  const Vec3<T> d = pa.position - pb.position;  // B -> A
  const Mat3<T> C = Ra.transpose() * Rb;         // C(i, j) = A_i . B_j
  const Mat3<T> absC = C.cwiseAbs();
  const Vec3<T> ta = Ra.transpose() * d;  // d in A's frame
  const Vec3<T> tb = C.transpose() * ta;  // d in B's frame
  // Face axes of A, then of B: separation |d . L| - r_a(L) - r_b(L).
  int best_a = 0, best_b = 0;
  T sep_a = -std::numeric_limits<T>::infinity(), sep_b = sep_a;
  for (int i = 0; i < 3; ++i) {
    const T s = std::abs(ta[i]) - ha[i] - absC.row(i).dot(hb);
    if (s > margin) return BoxBoxStatus::apart;
    if (s > sep_a) sep_a = s, best_a = i;
  }
  for (int j = 0; j < 3; ++j) {
    const T s = std::abs(tb[j]) - absC.col(j).dot(ha) - hb[j];
    if (s > margin) return BoxBoxStatus::apart;
    if (s > sep_b) sep_b = s, best_b = j;
  }
  // Edge axes A_i x B_j, in A's frame L = e_i x C_j (so L_i = 0), |L| = the sine of the edges'
  // angle; with B's axes orthonormal, L . C_k = e_i . (C_j x C_k) = +-C(i, l) (Gottschalk's
  // table), so each axis costs a few products.
  int best_ei = -1, best_ej = -1;
  T sep_e = -std::numeric_limits<T>::infinity();
  Vec3<T> best_l = Vec3<T>::Zero();
  const T min_sine = edge_axis_min_sine<T>();
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const T len = std::sqrt(C(i1, j) * C(i1, j) + C(i2, j) * C(i2, j));
      if (!(len > min_sine)) continue;
      const T dist = std::abs(ta[i2] * C(i1, j) - ta[i1] * C(i2, j));
      const T ra = ha[i1] * absC(i2, j) + ha[i2] * absC(i1, j);
      const T rb = hb[j1] * absC(i, j2) + hb[j2] * absC(i, j1);
      const T num = dist - ra - rb;  // the separation times len: divide only when it matters
      if (num > margin * len) return BoxBoxStatus::apart;
      if (num > sep_e * len) {
        sep_e = num / len, best_ei = i, best_ej = j;
        best_l[i] = T(0), best_l[i1] = -C(i2, j) / len, best_l[i2] = C(i1, j) / len;
      }
    }
  }
  // Prefer A's face, then a face over an edge, unless the other is better by the tolerance
  // (relative to the separation, plus a length far below any box's size).
  const T scale = std::max(ha.maxCoeff(), hb.maxCoeff());
  const T abs_tol = T(1e-5) * scale;
  const bool use_b = sep_b > sep_a + T(0.02) * std::abs(sep_a) + abs_tol;
  const T sep_f = use_b ? sep_b : sep_a;
  if (best_ei >= 0 && sep_e > sep_f + T(0.05) * std::abs(sep_f) + abs_tol) {
    // Edge against edge: the supporting edges, extreme along -n on A and +n on B.
    Vec3<T> n = Ra * best_l;
    if (n.dot(d) < T(0)) n = -n;
    const Vec3<T> na = Ra.transpose() * n, nb = Rb.transpose() * n;
    Vec3<T> ca = pa.position, cb = pb.position;
    std::uint32_t signs_a = 0, signs_b = 0;
    for (int k = 0, bit = 0; k < 3; ++k) {
      if (k == best_ei) continue;
      const T sg = na[k] > T(0) ? T(-1) : T(1);
      ca += sg * ha[k] * Ra.col(k);
      signs_a |= (sg < T(0) ? 1u : 0u) << bit++;
    }
    for (int k = 0, bit = 0; k < 3; ++k) {
      if (k == best_ej) continue;
      const T sg = nb[k] >= T(0) ? T(1) : T(-1);
      cb += sg * hb[k] * Rb.col(k);
      signs_b |= (sg < T(0) ? 1u : 0u) << bit++;
    }
    // Closest points of the lines ca + s A_i, cb + t B_j, clamped to the edges.
    const Vec3<T> ea = Ra.col(best_ei), eb = Rb.col(best_ej);
    const Vec3<T> r = ca - cb;
    const T cab = ea.dot(eb), da = ea.dot(r), db = eb.dot(r);
    const T den = T(1) - cab * cab;  // sine squared, > min_sine^2
    const T s = std::clamp((cab * db - da) / den, -ha[best_ei], ha[best_ei]);
    const T t = std::clamp(db + s * cab, -hb[best_ej], hb[best_ej]);
    const Vec3<T> on_a = ca + s * ea, on_b = cb + t * eb;
    out.normal = n;
    out.axis = BoxBoxAxis::edge;
    out.axis_separation = sep_e;
    out.points[0] = (on_a + on_b) / T(2);
    out.separations[0] = sep_e;
    out.features[0] = 3u | (std::uint32_t(best_ei) << 2) | (std::uint32_t(best_ej) << 4) | (signs_a << 6) | (signs_b << 8);
    out.count = 1;
    return BoxBoxStatus::contacts;
  }
  out.axis_separation = sep_f;
  if (use_b) {
    out.axis = BoxBoxAxis::face_b;
    const Vec3<T> n = tb[best_b] >= T(0) ? Vec3<T>(Rb.col(best_b)) : Vec3<T>(-Rb.col(best_b));
    return detail::box_face_manifold(hb, pb, best_b, n, ha, pa, n, 2u, margin, reach, out);
  }
  out.axis = BoxBoxAxis::face_a;
  const Vec3<T> n = ta[best_a] >= T(0) ? Vec3<T>(Ra.col(best_a)) : Vec3<T>(-Ra.col(best_a));
  return detail::box_face_manifold(ha, pa, best_a, Vec3<T>(-n), hb, pb, n, 1u, margin, reach, out);
}

}  // namespace rigid
