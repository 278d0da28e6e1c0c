// Box against box in closed form (box_box.hpp, dispatched by the narrow phase): the manifolds
// whose answers are known exactly (a box flat on a box, turned 45 degrees, tilted by 1e-6 rad,
// edge on edge, a corner into a face, apart beyond and within the margin, the manifold reach),
// the agreement with the FCL + clipping path it replaced on random poses, and the feature keys.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "run_size.hpp"
#include "test_helpers.hpp"

using namespace rigid;

namespace {

template <Scalar T>
Pose<T> at(T x, T y, T z, const Mat3<T>& R = Mat3<T>::Identity()) {
  return {Vec3<T>(x, y, z), R};
}

template <Scalar T>
T tol_for() {
  return std::is_same_v<T, float> ? T(4e-6) : T(1e-12);
}

// The contact of cs nearest p.
template <Scalar T>
const Contact<T>& nearest(const std::vector<Contact<T>>& cs, const Vec3<T>& p) {
  return *std::min_element(cs.begin(), cs.end(), [&](const Contact<T>& x, const Contact<T>& y) {
    return (x.point_world - p).norm() < (y.point_world - p).norm();
  });
}

template <Scalar T>
void check_features_unique(const std::vector<Contact<T>>& cs) {
  std::set<std::uint32_t> seen;
  for (const auto& c : cs) {
    CHECK(c.feature != 0u);
    seen.insert(c.feature);
  }
  CHECK(seen.size() == cs.size());
}

}  // namespace

TEMPLATE_TEST_CASE("a box resting flat on a box: its 4 corners, depth and normal exact", "[collision][box_box]", float,
                   double) {
  using T = TestType;
  const T tol = tol_for<T>();
  const Collider<T> a(Box<T>(T(1), T(1), T(1))), b(Box<T>(T(2), T(3), T(1)));
  const T d = T(0.01);
  const auto cs = contacts(a, at<T>(T(0.1), T(-0.2), T(1) - d), b, Pose<T>{});
  REQUIRE(cs.size() == 4);
  for (const auto& c : cs) {
    CHECK(std::abs(c.depth - d) <= tol);
    CHECK(std::abs(c.separation + d) <= tol);
    CHECK(c.normal_world == Vec3<T>::UnitZ());
    CHECK(std::abs(std::abs(c.point_world.x() - T(0.1)) - T(0.5)) <= tol);
    CHECK(std::abs(std::abs(c.point_world.y() + T(0.2)) - T(0.5)) <= tol);
    CHECK(std::abs(c.point_world.z() - (T(0.5) - d / 2)) <= tol);
  }
  check_features_unique(cs);
  // Swapped: the same points, the normal reversed.
  const auto sw = contacts(b, Pose<T>{}, a, at<T>(T(0.1), T(-0.2), T(1) - d));
  REQUIRE(sw.size() == 4);
  for (const auto& c : sw) {
    CHECK(c.normal_world == Vec3<T>(-Vec3<T>::UnitZ()));
    CHECK((nearest(cs, c.point_world).point_world - c.point_world).norm() <= tol);
  }
}

TEMPLATE_TEST_CASE("a box turned 45 degrees on an equal box: the 8 points of the octagon", "[collision][box_box]", float,
                   double) {
  using T = TestType;
  const T tol = tol_for<T>();
  const Collider<T> cube(Box<T>(T(1), T(1), T(1)));
  const Mat3<T> R = Eigen::AngleAxis<T>(std::numbers::pi_v<T> / 4, Vec3<T>::UnitZ()).toRotationMatrix();
  const T d = T(0.02);
  const auto cs = contacts(cube, at<T>(T(0), T(0), T(1) - d, R), cube, Pose<T>{});
  REQUIRE(cs.size() == 8);
  // The square |x|, |y| <= 1/2 cut by the diamond |x| + |y| <= sqrt(2)/2.
  const T w = std::sqrt(T(2)) / 2 - T(0.5);
  std::vector<Vec3<T>> expected;
  for (T sx : {T(-1), T(1)})
    for (T sy : {T(-1), T(1)}) {
      expected.emplace_back(sx * T(0.5), sy * w, T(0.5) - d / 2);
      expected.emplace_back(sx * w, sy * T(0.5), T(0.5) - d / 2);
    }
  for (const auto& e : expected) {
    const auto& c = nearest(cs, e);
    CHECK((c.point_world - e).norm() <= T(4) * tol);
    CHECK(std::abs(c.depth - d) <= tol);
    CHECK((c.normal_world - Vec3<T>::UnitZ()).norm() <= tol);
  }
  check_features_unique(cs);
}

TEMPLATE_TEST_CASE("a box tilted by 1e-6 rad keeps its 4 points", "[collision][box_box]", float, double) {
  using T = TestType;
  const Collider<T> a(Box<T>(T(1), T(1), T(1))), b(Box<T>(T(3), T(3), T(1)));
  const T theta = T(1e-6), d = T(1e-3);
  const Mat3<T> R = Eigen::AngleAxis<T>(theta, Vec3<T>::UnitY()).toRotationMatrix();
  const auto cs = contacts(a, at<T>(T(0), T(0), T(1) - d, R), b, Pose<T>{});
  REQUIRE(cs.size() == 4);
  for (const auto& c : cs) {
    CHECK(std::abs(c.depth - d) <= T(1e-6) + T(10) * tol_for<T>());
    CHECK((c.normal_world - Vec3<T>::UnitZ()).norm() <= T(2e-6));
  }
  check_features_unique(cs);
}

TEMPLATE_TEST_CASE("crossed edges: one point at the closest points of the edges", "[collision][box_box]", float, double) {
  using T = TestType;
  const T tol = tol_for<T>();
  const T q = std::numbers::pi_v<T> / 4;
  // A's lowest edge along x, B's highest along y, both at sqrt(2)/2 from their centres.
  const Mat3<T> Ra = Eigen::AngleAxis<T>(q, Vec3<T>::UnitX()).toRotationMatrix();
  const Mat3<T> Rb = Eigen::AngleAxis<T>(q, Vec3<T>::UnitY()).toRotationMatrix();
  const Collider<T> cube(Box<T>(T(1), T(1), T(1))), bar(Box<T>(T(1), T(3), T(1)));
  const T d = T(0.01), r = std::sqrt(T(2)) / 2;
  const T x = T(0.1), y = T(-0.15);  // where the edges cross (A's edge at y, B's at x)
  const auto cs = contacts(cube, at<T>(T(0), y, T(2) * r - d, Ra), bar, at<T>(x, T(0), T(0), Rb));
  REQUIRE(cs.size() == 1);
  CHECK(std::abs(cs[0].depth - d) <= T(4) * tol);
  CHECK((cs[0].normal_world - Vec3<T>::UnitZ()).norm() <= T(4) * tol);
  CHECK((cs[0].point_world - Vec3<T>(x, y, r - d / 2)).norm() <= T(4) * tol);
  CHECK(cs[0].feature != 0u);
  // The routine itself names the axis.
  BoxBoxManifold<T> m;
  CHECK(box_box_manifold(Box<T>(T(1), T(1), T(1)), at<T>(T(0), y, T(2) * r - d, Ra), Box<T>(T(1), T(3), T(1)),
                         at<T>(x, T(0), T(0), Rb), T(1e-6), T(0), m) == BoxBoxStatus::contacts);
  CHECK(m.axis == BoxBoxAxis::edge);
  CHECK(std::abs(m.axis_separation + d) <= T(4) * tol);
}

TEMPLATE_TEST_CASE("a corner into a face: one point at the corner", "[collision][box_box]", float, double) {
  using T = TestType;
  const T tol = tol_for<T>();
  const Vec3<T> diag = Vec3<T>::Ones().normalized();
  const Mat3<T> Rc = Quat<T>::FromTwoVectors(-diag, Vec3<T>(T(0), T(0), T(-1))).toRotationMatrix();
  const T d = T(0.01), half_diag = std::sqrt(T(3)) / 2;
  const Collider<T> cube(Box<T>(T(1), T(1), T(1))), slab(Box<T>(T(4), T(4), T(1)));
  const auto cs = contacts(cube, at<T>(T(0.3), T(-0.4), T(0.5) + half_diag - d, Rc), slab, Pose<T>{});
  REQUIRE(cs.size() == 1);
  CHECK(std::abs(cs[0].depth - d) <= T(8) * tol);
  CHECK(cs[0].normal_world == Vec3<T>::UnitZ());
  CHECK((cs[0].point_world - Vec3<T>(T(0.3), T(-0.4), T(0.5) - d / 2)).norm() <= T(8) * tol);
}

TEMPLATE_TEST_CASE("apart beyond the margin: nothing, and within it: depth-0 contacts with their gap", "[collision][box_box]",
                   float, double) {
  using T = TestType;
  const Collider<T> a(Box<T>(T(1), T(1), T(1))), b(Box<T>(T(2), T(2), T(1)));
  ContactOptions<T> o;
  o.margin = T(1e-3);
  CHECK(contacts(a, at<T>(T(0), T(0), T(1) + T(2e-3)), b, Pose<T>{}, 0, 1, o).empty());
  CHECK(contacts(a, at<T>(T(0), T(0), T(1.5)), b, Pose<T>{}).empty());
  const T gap = T(5e-4);
  const auto cs = contacts(a, at<T>(T(0), T(0), T(1) + gap), b, Pose<T>{}, 0, 1, o);
  REQUIRE(cs.size() == 4);
  for (const auto& c : cs) {
    CHECK(c.depth == T(0));
    CHECK(std::abs(c.separation - gap) <= T(10) * tol_for<T>());
    CHECK(std::abs(c.point_world.z() - (T(0.5) + gap / 2)) <= T(10) * tol_for<T>());
  }
  // Exactly touching with the default margin (1e-6): depth 0.
  const auto touch = contacts(a, at<T>(T(0), T(0), T(1)), b, Pose<T>{});
  REQUIRE(touch.size() == 4);
  for (const auto& c : touch) CHECK(std::abs(c.separation) <= T(10) * tol_for<T>());
  // Apart along an edge axis (crossed edges 2 mm apart): nothing with the default margin.
  const T q = std::numbers::pi_v<T> / 4, r = std::sqrt(T(2)) / 2;
  const Mat3<T> Ra = Eigen::AngleAxis<T>(q, Vec3<T>::UnitX()).toRotationMatrix();
  const Mat3<T> Rb = Eigen::AngleAxis<T>(q, Vec3<T>::UnitY()).toRotationMatrix();
  CHECK(contacts(a, at<T>(T(0), T(0), T(2) * r + T(2e-3), Ra), a, at<T>(T(0), T(0), T(0), Rb)).empty());
  const auto edge = contacts(a, at<T>(T(0), T(0), T(2) * r + T(5e-4), Ra), a, at<T>(T(0), T(0), T(0), Rb), 0, 1, o);
  REQUIRE(edge.size() == 1);
  CHECK(std::abs(edge[0].separation - T(5e-4)) <= T(10) * tol_for<T>());
}

TEMPLATE_TEST_CASE("a manifold reach gives a tilted face's far corners with their exact gaps", "[collision][box_box]",
                   float, double) {
  using T = TestType;
  // A unit cube turned by theta about y, its lowest edge (body x = +1/2) d deep in a 4 x 4 slab:
  // its far edge is sin(theta) - d above the slab's top, exactly.
  const T theta = T(1e-3), d = T(1e-5);
  const T s = std::sin(theta), c = std::cos(theta);
  const Mat3<T> R = Eigen::AngleAxis<T>(theta, Vec3<T>::UnitY()).toRotationMatrix();
  const Collider<T> cube(Box<T>(T(1), T(1), T(1))), slab(Box<T>(T(4), T(4), T(1)));
  const Pose<T> pa = at<T>(T(0), T(0), T(0.5) - d + (s + c) / 2, R);
  const auto hinge = contacts(cube, pa, slab, Pose<T>{});
  REQUIRE(hinge.size() == 2);
  ContactOptions<T> o;
  o.manifold_reach = T(0.01);
  const auto cs = contacts(cube, pa, slab, Pose<T>{}, 0, 1, o);
  REQUIRE(cs.size() == 4);
  const T tol = std::is_same_v<T, float> ? T(2e-6) : T(1e-12);
  int far = 0;
  for (const auto& k : cs) {
    CHECK(k.normal_world == Vec3<T>::UnitZ());
    if (k.separation > T(0)) {
      ++far;
      CHECK(std::abs(k.separation - (s - d)) <= tol);
      CHECK(k.depth == T(0));
      CHECK(std::abs(k.point_world.z() - (T(0.5) + (s - d) / 2)) <= tol);
    } else {
      CHECK(std::abs(k.depth - d) <= tol);
    }
  }
  CHECK(far == 2);
  check_features_unique(cs);
  // A reach shorter than the far gap: the hinge only.
  o.manifold_reach = (s - d) / 2;
  CHECK(contacts(cube, pa, slab, Pose<T>{}, 0, 1, o).size() == 2);
}

TEMPLATE_TEST_CASE("feature keys are stable while the same features touch", "[collision][box_box]", float, double) {
  using T = TestType;
  const Collider<T> a(Box<T>(T(1), T(1), T(1))), b(Box<T>(T(2), T(2), T(1)));
  const Mat3<T> R45 = Eigen::AngleAxis<T>(std::numbers::pi_v<T> / 4, Vec3<T>::UnitZ()).toRotationMatrix();
  const Mat3<T> tilt = Eigen::AngleAxis<T>(T(0.01), Vec3<T>(T(1), T(2), T(0)).normalized()).toRotationMatrix();
  for (const Mat3<T>& R : {Mat3<T>(Mat3<T>::Identity()), R45, Mat3<T>(tilt * R45)}) {
    ContactOptions<T> o;
    o.manifold_reach = T(0.05);
    const Pose<T> p0 = at<T>(T(0.2), T(0.1), T(0.99), R);
    const auto c0 = contacts(a, p0, b, Pose<T>{}, 0, 1, o);
    REQUIRE(c0.size() >= 4);
    check_features_unique(c0);
    const Vec3<T> shift(T(1e-4), T(-2e-4), T(1e-4));
    const auto c1 = contacts(a, Pose<T>{p0.position + shift, R}, b, Pose<T>{}, 0, 1, o);
    REQUIRE(c1.size() == c0.size());
    for (const auto& k : c0) CHECK(nearest(c1, Vec3<T>(k.point_world + shift)).feature == k.feature);
  }
  // The same with B's face as the reference (a small box under a large one).
  const Pose<T> p0 = at<T>(T(0), T(0), T(-0.99));
  const auto c0 = contacts(a, p0, b, Pose<T>{});
  const auto c1 = contacts(a, Pose<T>{p0.position + Vec3<T>(T(1e-4), T(1e-4), T(0)), p0.rotation}, b, Pose<T>{});
  REQUIRE(c0.size() == 4);
  REQUIRE(c1.size() == 4);
  for (const auto& k : c0) CHECK(nearest(c1, k.point_world).feature == k.feature);
}

TEST_CASE("half-space and sphere kernels give feature keys", "[collision][box_box]") {
  using T = double;
  const Collider<T> box(Box<T>(1, 1, 1)), ground(HalfSpace<T>{}), ball(Sphere<T>(0.5));
  ContactOptions<T> o;
  o.manifold_reach = 0.05;
  const Mat3<T> R = Eigen::AngleAxisd(0.01, Vec3<T>::UnitY()).toRotationMatrix();
  const auto c0 = contacts(box, at<T>(0, 0, 0.5, R), ground, Pose<T>{}, 0, 1, o);
  REQUIRE(c0.size() == 4);
  check_features_unique(c0);
  const auto c1 = contacts(box, at<T>(1e-4, 0, 0.5 + 1e-5, R), ground, Pose<T>{}, 0, 1, o);
  REQUIRE(c1.size() == 4);
  for (const auto& k : c0) CHECK(nearest(c1, k.point_world).feature == k.feature);
  const auto s = contacts(ball, at<T>(0, 0, 0.49), box, at<T>(0, 0, -0.5));
  REQUIRE(s.size() == 1);
  CHECK(s[0].feature == 1u);
}

namespace {

// Every axis's separation, independently of box_box.hpp: the face normals and the normalised
// cross products of edge directions whose sine exceeds 1e-3.
struct Axis {
  Vec3<double> l;
  double s;
};
std::vector<Axis> all_axes(const Vec3<double>& ha, const Pose<double>& pa, const Vec3<double>& hb, const Pose<double>& pb) {
  std::vector<Vec3<double>> ls;
  for (int i = 0; i < 3; ++i) ls.push_back(pa.rotation.col(i)), ls.push_back(pb.rotation.col(i));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vec3<double> l = pa.rotation.col(i).cross(pb.rotation.col(j));
      if (l.norm() > 1e-3) ls.push_back(l.normalized());
    }
  std::vector<Axis> out;
  for (const auto& l : ls) {
    const double ra = (pa.rotation.transpose() * l).cwiseAbs().dot(ha);
    const double rb = (pb.rotation.transpose() * l).cwiseAbs().dot(hb);
    out.push_back({l, std::abs((pa.position - pb.position).dot(l)) - ra - rb});
  }
  std::sort(out.begin(), out.end(), [](const Axis& x, const Axis& y) { return x.s > y.s; });
  return out;
}

}  // namespace

TEST_CASE("agrees with the FCL + clipping path on random poses", "[collision][box_box]") {
  // Both paths take the axis of least penetration (FCL's box-box is ODE's separating-axis
  // test), so where that axis is unambiguous (every other axis at least 10 % deeper, and
  // 1 mm) their normals agree to round-off (1e-6 rad asked) and their deepest depths to 1e-9
  // relative (both are heights of a vertex above a face plane, or the axis's separation).
  // Where the new manifold's points are all vertices of the incident face, the old path's
  // points are among them (same positions and depths): the old path clipped the extreme vertex
  // (or edge) of the incident box alone, so the new one may have more (another vertex of the
  // incident face below the reference face, or, where that face crosses the reference face's
  // sides, the crossings; there only the deepest point is compared).
  using T = double;
  std::mt19937_64 rng(2101);
  std::uniform_real_distribution<double> size(0.3, 2.0), dir(-1, 1);
  int compared = 0, same_sets = 0, edges = 0, faces = 0;
  // 3 000 poses; 600 in an unoptimised (sanitizer) build, where the counts below still hold.
  for (int trial = 0; trial < testing::scaled(3000, 600); ++trial) {
    const Vec3<T> sa(size(rng), size(rng), size(rng)), sb(size(rng), size(rng), size(rng));
    const Box<T> ba(sa), bb(sb);
    const Collider<T> a(ba), b(bb);
    const Pose<T> pb{Vec3<T>::Zero(), test::random_rotation<T>(rng)};
    Vec3<T> u(dir(rng), dir(rng), dir(rng));
    if (!(u.norm() > 0.1)) continue;
    u.normalize();
    // Along u, from touching (bisected on the axes' separation) to 1 % .. 10 % of the smaller box in.
    Pose<T> pa{Vec3<T>::Zero(), test::random_rotation<T>(rng)};
    double lo = 0, hi = 10;
    for (int k = 0; k < 60; ++k) {
      const double mid = (lo + hi) / 2;
      pa.position = mid * u;
      (all_axes(ba.half_extents(), pa, bb.half_extents(), pb)[0].s > 0 ? hi : lo) = mid;
    }
    const double pen = std::uniform_real_distribution<double>(0.01, 0.1)(rng) * std::min(sa.minCoeff(), sb.minCoeff());
    pa.position = (lo - pen) * u;
    const auto axes = all_axes(ba.half_extents(), pa, bb.half_extents(), pb);
    const Axis& best = axes[0];
    bool clear = true;
    for (std::size_t k = 1; k < axes.size() && clear; ++k)
      if (std::abs(axes[k].l.dot(best.l)) < 1 - 1e-12)  // the same axis twice (a face normal as an edge axis)
        clear = axes[k].s < best.s - std::max(0.1 * std::abs(best.s), 1e-3);
    if (!clear || !(best.s < -1e-4)) continue;
    std::vector<Contact<T>> fresh, old;
    append_contacts(a, pa, 0, b, pb, 1, fresh);
    detail::append_contacts_fcl(a, pa, 0, b, pb, 1, old);
    REQUIRE(!fresh.empty());
    REQUIRE(!old.empty());
    BoxBoxManifold<T> m;
    REQUIRE(box_box_manifold(ba, pa, bb, pb, T(1e-6), T(0), m) == BoxBoxStatus::contacts);
    ++compared;
    (m.axis == BoxBoxAxis::edge ? edges : faces)++;
    check_features_unique(fresh);
    const auto deepest = [](const std::vector<Contact<T>>& cs) {
      return *std::max_element(cs.begin(), cs.end(), [](const Contact<T>& x, const Contact<T>& y) { return x.depth < y.depth; });
    };
    const Contact<T> df = deepest(fresh), dold = deepest(old);
    const double angle = std::atan2(df.normal_world.cross(dold.normal_world).norm(), df.normal_world.dot(dold.normal_world));
    CHECK(angle <= 1e-6);
    CHECK(std::abs(df.depth - dold.depth) <= 1e-9 * dold.depth);
    // The deepest point is the axis's depth unless it lies outside the reference face.
    CHECK(df.depth <= -best.s * (1 + 1e-9));
    bool all_vertices = m.axis != BoxBoxAxis::edge;
    for (int k = 0; k < m.count; ++k) all_vertices = all_vertices && ((m.features[std::size_t(k)] >> 8) & 48u) == 0u;
    if (m.axis == BoxBoxAxis::edge || all_vertices) {
      CHECK(std::abs(df.depth + best.s) <= 1e-9 * df.depth);
      CHECK((df.point_world - dold.point_world).norm() <= 1e-9 * (1 + sa.norm()));
    }
    if (all_vertices) {
      // The old path's points are the new one's, which may add incident vertices that the old
      // one's extreme feature (one vertex unless an edge or face is within 1.1 degrees of the
      // face) left out: a second vertex of a tilted incident face below the reference face.
      same_sets += fresh.size() == old.size();
      CHECK(fresh.size() >= old.size());
      for (const auto& c : old) {
        const auto& f = nearest(fresh, c.point_world);
        CHECK((f.point_world - c.point_world).norm() <= 1e-9);
        CHECK(std::abs(f.depth - c.depth) <= 1e-9 * (1 + c.depth));
      }
    }
  }
  INFO("compared " << compared << ", same sets " << same_sets << ", edge axes " << edges << ", face axes " << faces);
  CHECK(compared >= 300);
  CHECK(same_sets >= 100);
  CHECK(edges >= 20);
  CHECK(faces >= 100);
}

TEST_CASE("random box pairs: well-formed contacts, unique features, swap symmetric", "[collision][box_box]") {
  using T = double;
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> size(0.2, 1.5);
  int with_contacts = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Collider<T> a(Box<T>(size(rng), size(rng), size(rng))), b(Box<T>(size(rng), size(rng), size(rng)));
    const Pose<T> pa = test::random_pose<T>(rng, 0.8), pb = test::random_pose<T>(rng, 0.8);
    ContactOptions<T> o;
    o.margin = 1e-3;
    o.manifold_reach = 0.02;
    const auto cs = contacts(a, pa, b, pb, 0, 1, o);
    const auto sw = contacts(b, pb, a, pa, 1, 0, o);
    with_contacts += !cs.empty();
    for (const auto& c : cs) {
      CHECK(c.point_world.allFinite());
      CHECK(std::abs(c.normal_world.norm() - 1) <= 1e-12);
      CHECK(c.depth >= 0);
      CHECK(c.separation <= o.manifold_reach + 1e-12);
      if (c.feature != 0u) CHECK(c.normal_world.dot(pa.position - pb.position) >= -1e-12);  // box-box's own
    }
    if (!cs.empty() && cs[0].feature != 0u) check_features_unique(cs);
    // Swapped: the same deepest depth and the opposite normal (the reference face may differ
    // on a near tie, so the point sets are not compared).
    REQUIRE(cs.empty() == sw.empty());
    if (cs.empty()) continue;
    T dc = 0, ds = 0;
    for (const auto& c : cs) dc = std::max(dc, c.depth);
    for (const auto& c : sw) ds = std::max(ds, c.depth);
    CHECK(std::abs(dc - ds) <= 1e-9 + 0.06 * dc);
  }
  CHECK(with_contacts >= 200);
}

TEST_CASE("boxes apart within the margin corner to corner: the true distance, through FCL", "[collision][box_box]") {
  // Two unit cubes side by side, offset by 1 + g along x and y: their nearest features are two
  // vertical edges g sqrt(2) apart, while every axis separates them by g at most. The face
  // axis's clipped faces do not overlap, so the closed form leaves the pair to FCL's distance
  // (undecided), which measures g sqrt(2): in the margin below it, nothing.
  using T = double;
  const Box<T> unit(1, 1, 1);
  const Collider<T> cube(unit);
  const T g = 5e-4;
  const Pose<T> pa = at<T>(1 + g, 1 + g, 0);
  BoxBoxManifold<T> m;
  CHECK(box_box_manifold(unit, pa, unit, Pose<T>{}, T(1e-3), T(0), m) == BoxBoxStatus::undecided);
  ContactOptions<T> o;
  o.margin = 1e-3;
  const auto cs = contacts(cube, pa, cube, Pose<T>{}, 0, 1, o);
  REQUIRE(!cs.empty());
  for (const auto& c : cs) CHECK(c.separation >= g * std::sqrt(2.0) - 1e-6);
  o.margin = 6e-4;  // above g, below g sqrt(2)
  CHECK(contacts(cube, pa, cube, Pose<T>{}, 0, 1, o).empty());
}
