// The narrow phase against answers known in advance: every pair of shape kinds stacked along z
// (A above B) separated, touching and penetrating; the special manifolds (box on an edge,
// cylinder on its side, capsules side by side, sphere in a concave corner); the B -> A normal
// and its swap symmetry; invariance under rigid motions of the whole scene; bad input.
#include <catch2/catch.hpp>

#include <map>
#include <string>

#include "test_helpers.hpp"

using namespace rigid;

namespace {

template <Scalar T>
struct Kind {
  std::string name;
  Collider<T> collider;
  T half_height;   // extent along z below and above the origin at rest
  bool flat;       // its top and bottom are faces (a manifold of >= 3 points when two meet)
  T half_width;    // the footprint is inside [-w, w]^2
};

template <Scalar T>
std::vector<Kind<T>> kinds() {
  std::vector<Vec3<T>> cloud = test::box_corners<T>(Vec3<T>(T(0.55), T(0.45), T(0.5)));
  cloud.push_back(Vec3<T>(T(0.1), T(0.2), T(0.3)));  // an interior point, dropped by the hull
  std::vector<Kind<T>> k;
  k.push_back({"sphere", Collider<T>(Sphere<T>(T(0.5))), T(0.5), false, T(0.5)});
  k.push_back({"box", Collider<T>(Box<T>(T(1.2), T(1.0), T(1.0))), T(0.5), true, T(0.6)});
  k.push_back({"capsule", Collider<T>(Capsule<T>(T(0.25), T(0.5))), T(0.5), false, T(0.25)});
  k.push_back({"cylinder", Collider<T>(Cylinder<T>(T(0.5), T(1.0))), T(0.5), true, T(0.5)});
  k.push_back({"hull", Collider<T>(make_convex_hull(cloud)), T(0.5), true, T(0.55)});
  k.push_back({"convex mesh", Collider<T>(Mesh<T>(test::cube_mesh<T>(Vec3<T>(T(0.45), T(0.55), T(0.5))))), T(0.5), true, T(0.55)});
  k.push_back({"L mesh", Collider<T>(Mesh<T>(test::l_prism_mesh<T>(T(0.5)))), T(0.5), true, T(0.5)});
  return k;
}

template <Scalar T>
Pose<T> at(T x, T y, T z, const Mat3<T>& R = Mat3<T>::Identity()) {
  return {Vec3<T>(x, y, z), R};
}

template <Scalar T>
T max_depth(const std::vector<Contact<T>>& cs) {
  T d = 0;
  for (const auto& c : cs) d = std::max(d, c.depth);
  return d;
}

// Every contact of `expected` (moved by `motion`) has a match in `got`: same point and normal
// within tol, same depth within tol.
template <Scalar T>
bool same_set(const std::vector<Contact<T>>& expected, const std::vector<Contact<T>>& got, const Pose<T>& motion, T tol,
              bool negate = false) {
  if (expected.size() != got.size()) return false;
  for (const auto& e : expected) {
    const Vec3<T> p = motion.rotation * e.point_world + motion.position;
    const Vec3<T> n = (negate ? T(-1) : T(1)) * (motion.rotation * e.normal_world);
    bool found = false;
    for (const auto& g : got)
      found = found || ((g.point_world - p).norm() <= tol && (g.normal_world - n).norm() <= tol &&
                        std::abs(g.depth - e.depth) <= tol);
    if (!found) return false;
  }
  return true;
}

template <Scalar T>
void check_well_formed(const std::vector<Contact<T>>& cs, BodyIndex a, BodyIndex b) {
  for (const auto& c : cs) {
    CHECK(c.body_a == a);
    CHECK(c.body_b == b);
    CHECK(c.point_world.allFinite());
    CHECK(std::abs(c.normal_world.norm() - T(1)) <= T(1e-4));
    CHECK(c.depth >= T(0));
  }
}

}  // namespace

TEST_CASE("every pair of shape kinds stacked along z", "[collision][narrow]") {
  using T = double;
  const auto ks = kinds<T>();
  const Collider<T> ground(HalfSpace<T>(Vec3<T>::UnitZ(), T(0)));
  const T pen = 0.04;
  for (const auto& a : ks) {
    // B: every kind, and the ground (top at z = 0) as the last one.
    for (std::size_t j = 0; j <= ks.size(); ++j) {
      const bool is_ground = j == ks.size();
      const Collider<T>& cb = is_ground ? ground : ks[j].collider;
      const T top_b = is_ground ? T(0) : ks[j].half_height;
      const std::string bname = is_ground ? "ground" : ks[j].name;
      const bool flat_pair = a.flat && (is_ground || ks[j].flat);
      const T width = std::min(a.half_width, is_ground ? T(1e9) : ks[j].half_width);
      DYNAMIC_SECTION(a.name << " on " << bname) {
        const Pose<T> pb{};
        const T z0 = top_b + a.half_height;
        // Separated by 0.05: nothing.
        CHECK(contacts(a.collider, at<T>(0, 0, z0 + 0.05), cb, pb, 3, 7).empty());
        // Touching: contacts of depth ~0 on the plane z = top_b.
        const auto touch = contacts(a.collider, at<T>(0, 0, z0), cb, pb, 3, 7);
        // (FCL's BVH does not report a capsule's tip exactly touching a triangle: a known gap
        // for a non-convex mesh against a round end, documented in narrow_phase.hpp.)
        const bool l_mesh = a.name == "L mesh" || bname == "L mesh";
        if (!l_mesh || flat_pair) CHECK(!touch.empty());
        check_well_formed(touch, 3, 7);
        CHECK(max_depth(touch) <= 1e-5);
        for (const auto& c : touch) {
          CHECK(c.normal_world.z() >= 1 - 1e-4);
          CHECK(std::abs(c.point_world.z() - top_b) <= 1e-4);
        }
        // Penetrating by 0.04: depth 0.04 (FCL's EPA to its tolerance), normal +z (B to A),
        // points midway (z = top_b - 0.02) inside both footprints.
        const auto cs = contacts(a.collider, at<T>(0, 0, z0 - pen), cb, pb, 3, 7);
        CHECK(!cs.empty());
        check_well_formed(cs, 3, 7);
        CHECK(std::abs(max_depth(cs) - pen) <= 2e-3);
        for (const auto& c : cs) {
          CHECK(c.normal_world.z() >= 1 - 1e-3);
          CHECK(std::abs(c.point_world.z() - (top_b - pen / 2)) <= 2e-3);
          CHECK(std::abs(c.point_world.x()) <= width + 1e-6);
          CHECK(std::abs(c.point_world.y()) <= width + 1e-6);
        }
        if (flat_pair) CHECK(cs.size() >= 3);
        else CHECK(cs.size() == 1);
        // Swapping A and B: the same contacts with the normal reversed.
        const auto swapped = contacts(cb, pb, a.collider, at<T>(0, 0, z0 - pen), 7, 3);
        CHECK(same_set(cs, swapped, Pose<T>{}, 1e-5, true));
      }
    }
  }
}

TEST_CASE("manifold sizes where faces meet", "[collision][narrow]") {
  using T = double;
  const auto ks = kinds<T>();
  const Collider<T> ground(HalfSpace<T>{});
  auto count = [&](std::size_t a, std::size_t b) {
    const Collider<T>& cb = b < ks.size() ? ks[b].collider : ground;
    const T top = b < ks.size() ? ks[b].half_height : 0;
    return contacts(ks[a].collider, at<T>(0, 0, top + ks[a].half_height - 0.04), cb, Pose<T>{}).size();
  };
  const std::size_t box = 1, cyl = 3, hull = 4, cmesh = 5, g = ks.size();
  CHECK(count(box, g) == 4);       // box flat on the ground: its 4 corners
  CHECK(count(box, box) == 4);     // box on box: the clipped face
  CHECK(count(cyl, g) == 8);       // cylinder on its cap: the rim polygon (8 points by default)
  CHECK(count(cyl, box) == 8);     // the cap lies inside the box face
  CHECK(count(hull, g) == 4);
  CHECK(count(hull, box) == 4);
  CHECK(count(cmesh, g) == 4);
  CHECK(count(cmesh, hull) == 4);
  ContactOptions<T> six;
  six.cylinder_rim_points = 6;
  CHECK(contacts(ks[cyl].collider, at<T>(0, 0, 0.49), ground, Pose<T>{}, 0, 1, six).size() == 6);
}

TEMPLATE_TEST_CASE("box on an edge and on a corner, analytic against the ground", "[collision][narrow]", float, double,
                   long double) {
  using T = TestType;
  const T tol = std::is_same_v<T, float> ? T(2e-6) : T(1e-12);
  const Collider<T> box(Box<T>(T(1), T(2), T(1))), ground(HalfSpace<T>{});
  // Turned 45 degrees about y: the edge along y is lowest, at z = c - sqrt(2)/2.
  const Mat3<T> R = Eigen::AngleAxis<T>(std::numbers::pi_v<T> / 4, Vec3<T>::UnitY()).toRotationMatrix();
  const T d = T(0.01);
  const T c = std::sqrt(T(2)) / 2 - d;
  const auto edge = contacts(box, at<T>(T(0), T(0), c, R), ground, Pose<T>{});
  REQUIRE(edge.size() == 2);
  for (const auto& k : edge) {
    CHECK(std::abs(k.depth - d) <= tol);
    CHECK(std::abs(std::abs(k.point_world.y()) - T(1)) <= tol);
    CHECK(std::abs(k.point_world.z() + d / 2) <= tol);
    CHECK((k.normal_world - Vec3<T>::UnitZ()).norm() <= tol);
  }
  // A corner down: the box turned so that its diagonal (1, 1, 1)/sqrt(3) points down.
  const Box<T> cube(T(1), T(1), T(1));
  const Vec3<T> diag = Vec3<T>::Ones().normalized();
  const Mat3<T> Rc = Quat<T>::FromTwoVectors(-diag, Vec3<T>(T(0), T(0), T(-1))).toRotationMatrix();
  const T half_diag = std::sqrt(T(3)) / 2;
  const auto corner = contacts(Collider<T>(cube), at<T>(T(1), T(2), half_diag - d, Rc), ground, Pose<T>{});
  REQUIRE(corner.size() == 1);
  CHECK(std::abs(corner[0].depth - d) <= T(4) * tol);
  CHECK((corner[0].point_world - Vec3<T>(T(1), T(2), -d / 2)).norm() <= T(4) * tol);
}

TEST_CASE("a face tilted by 1 mrad: the touching edge, and with a manifold reach the whole face", "[collision][narrow]") {
  // A unit cube turned by theta about y, its lowest edge (body x = +0.5) d deep in the top of a
  // unit cube below (or in the ground). Without a reach the narrow phase reports the touching
  // edge only (the cube rests on a hinge); with a reach beyond the far edge's gap, the far edge
  // too, its gap as the separation. On the ground the far edge is the face's: sin(theta) - d
  // above, exactly. On the cube below, the tilted face overhangs the top face's far edge
  // (x = -0.5) by 0.5 (cos + sin - 1) = 5e-4 m, so the clipped points are there, where the
  // face's plane is zA + (sin(theta) / 2 - 1/2) / cos(theta); the normal may be either face's
  // (FCL's axis of least penetration), which scales the gap by cos(theta) = 1 - 5e-7, hence
  // 1e-6 relative there.
  using T = double;
  const T theta = 1e-3, d = 1e-5;
  const Mat3<T> R = Eigen::AngleAxisd(theta, Vec3<T>::UnitY()).toRotationMatrix();
  const Collider<T> cube(Box<T>(1, 1, 1)), ground(HalfSpace<T>{});
  // The lowest corners (body (0.5, +-0.5, -0.5)) at height top - d.
  const T z_over = -d + 0.5 * std::sin(theta) + 0.5 * std::cos(theta);
  const T gap_ground = std::sin(theta) - d;
  const T gap_cube = z_over + (0.5 * std::sin(theta) - 0.5) / std::cos(theta);
  struct Below {
    const Collider<T>& collider;
    T top, gap, tol;
  };
  for (const Below& below : {Below{ground, 0, gap_ground, 1e-12}, Below{cube, 0.5, gap_cube, 1e-6}}) {
    const T gap = below.gap;
    const Pose<T> pa = at<T>(0, 0, below.top + z_over, R), pb{};  // the cube below at the origin
    const auto edge = contacts(cube, pa, below.collider, pb);
    REQUIRE(edge.size() == 2);
    for (const auto& k : edge) CHECK(k.depth == Approx(d).epsilon(1e-6));
    ContactOptions<T> reach;
    reach.manifold_reach = 0.02;
    const auto face = contacts(cube, pa, below.collider, pb, 0, 1, reach);
    REQUIRE(face.size() == 4);
    int near = 0, far = 0;
    for (const auto& k : face) {
      if (k.depth > 0) {
        ++near;
        CHECK(k.separation == Approx(-d).epsilon(1e-6));
      } else {
        ++far;
        CHECK(std::abs(k.separation - gap) <= below.tol * gap);
      }
    }
    CHECK(near == 2);
    CHECK(far == 2);
    // A reach short of the gap keeps the hinge.
    reach.manifold_reach = 0.5 * gap;
    CHECK(contacts(cube, pa, below.collider, pb, 0, 1, reach).size() == 2);
    // Nothing touching: a reach adds nothing (the cube lifted 1 mm clear).
    reach.manifold_reach = 0.02;
    const Pose<T> lifted = at<T>(0, 0, below.top + z_over + 1e-3, R);
    CHECK(contacts(cube, lifted, below.collider, pb, 0, 1, reach).empty());
  }
}

TEST_CASE("box on an edge on another box gives two points", "[collision][narrow]") {
  using T = double;
  const Collider<T> box(Box<T>(1, 2, 1));
  const Mat3<T> R = Eigen::AngleAxisd(std::numbers::pi / 4, Vec3<T>::UnitY()).toRotationMatrix();
  const auto cs = contacts(box, at<T>(0, 0, 0.5 + std::sqrt(2.0) / 2 - 0.01, R), box, Pose<T>{});
  REQUIRE(cs.size() == 2);
  for (const auto& k : cs) {
    CHECK(std::abs(k.depth - 0.01) <= 1e-6);
    CHECK(k.normal_world.z() >= 1 - 1e-6);
    CHECK(std::abs(std::abs(k.point_world.y()) - 1) <= 1e-6);
  }
}

TEMPLATE_TEST_CASE("lying capsules and cylinders give line manifolds", "[collision][narrow]", float, double, long double) {
  using T = TestType;
  const T tol = std::is_same_v<T, float> ? T(1e-5) : T(1e-10);
  const Mat3<T> lie = Eigen::AngleAxis<T>(std::numbers::pi_v<T> / 2, Vec3<T>::UnitX()).toRotationMatrix();  // axis along -y
  const Collider<T> cap(Capsule<T>(T(0.25), T(1))), ground(HalfSpace<T>{});
  const auto on_ground = contacts(cap, at<T>(T(0), T(0), T(0.24), lie), ground, Pose<T>{});
  REQUIRE(on_ground.size() == 2);
  for (const auto& k : on_ground) {
    CHECK(std::abs(k.depth - T(0.01)) <= tol);
    CHECK(std::abs(std::abs(k.point_world.y()) - T(0.5)) <= tol);
  }
  // Two parallel capsules side by side along x, overlapping by 0.01, shifted along y by 0.3:
  // the overlap of the segments is y in [-0.2, 0.5].
  const auto side = contacts(cap, at<T>(T(0.49), T(0.3), T(0), lie), cap, at<T>(T(0), T(0), T(0), lie));
  REQUIRE(side.size() == 2);
  std::vector<T> ys;
  for (const auto& k : side) {
    CHECK(std::abs(k.depth - T(0.01)) <= tol);
    CHECK((k.normal_world - Vec3<T>::UnitX()).norm() <= tol);
    ys.push_back(k.point_world.y());
  }
  std::sort(ys.begin(), ys.end());
  CHECK(std::abs(ys[0] + T(0.2)) <= tol);
  CHECK(std::abs(ys[1] - T(0.5)) <= tol);
  // Crossed at right angles: one point, the closest points' midpoint.
  const Mat3<T> along_x = Eigen::AngleAxis<T>(std::numbers::pi_v<T> / 2, Vec3<T>::UnitY()).toRotationMatrix();
  const auto crossed = contacts(cap, at<T>(T(0), T(0), T(0.48), along_x), cap, at<T>(T(0), T(0), T(0), lie));
  REQUIRE(crossed.size() == 1);
  CHECK(std::abs(crossed[0].depth - T(0.02)) <= tol);
  CHECK((crossed[0].point_world - Vec3<T>(T(0), T(0), T(0.24))).norm() <= tol);
  // A cylinder on its side on the ground: the two ends of its lowest line.
  const Collider<T> cyl(Cylinder<T>(T(0.5), T(2)));
  const auto rolled = contacts(cyl, at<T>(T(0), T(0), T(0.49), lie), ground, Pose<T>{});
  REQUIRE(rolled.size() == 2);
  for (const auto& k : rolled) CHECK(std::abs(std::abs(k.point_world.y()) - T(1)) <= tol);
}

TEST_CASE("cylinder on its side on a box and a box on a cylinder's side", "[collision][narrow]") {
  using T = double;
  const Mat3<T> lie = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3<T>::UnitX()).toRotationMatrix();
  const Collider<T> cyl(Cylinder<T>(0.5, 2)), box(Box<T>(4, 4, 1));
  const auto cs = contacts(cyl, at<T>(0, 0, 0.99, lie), box, Pose<T>{});
  REQUIRE(cs.size() == 2);
  for (const auto& k : cs) {
    CHECK(std::abs(k.depth - 0.01) <= 1e-6);
    CHECK(k.normal_world.z() >= 1 - 1e-6);
    CHECK(std::abs(std::abs(k.point_world.y()) - 1) <= 1e-6);
  }
  const auto flipped = contacts(box, at<T>(0, 0, 0.99), cyl, at<T>(0, 0, 0, lie));
  REQUIRE(flipped.size() == 2);
  for (const auto& k : flipped) CHECK(k.normal_world.z() >= 1 - 1e-6);
}

TEMPLATE_TEST_CASE("sphere against a box, outside and with its centre inside", "[collision][narrow]", float, double,
                   long double) {
  using T = TestType;
  const T tol = std::is_same_v<T, float> ? T(1e-6) : T(1e-12);
  const Collider<T> s(Sphere<T>(T(0.5))), b(Box<T>(T(2), T(2), T(2)));
  // Near the edge (x, z) = (1, 1): the closest point is on the edge, the normal diagonal.
  const T r = T(0.5) - T(0.1);
  const Vec3<T> dir = Vec3<T>(T(1), T(0), T(1)).normalized();
  const auto edge = contacts(s, at<T>(T(1) + r * dir.x(), T(0.3), T(1) + r * dir.z()), b, Pose<T>{});
  REQUIRE(edge.size() == 1);
  CHECK(std::abs(edge[0].depth - T(0.1)) <= tol);
  CHECK((edge[0].normal_world - dir).norm() <= T(10) * tol);
  // Centre inside, nearest face +y at distance 0.2: depth r + 0.2, normal +y.
  const auto inside = contacts(s, at<T>(T(0.1), T(0.8), T(-0.3)), b, Pose<T>{});
  REQUIRE(inside.size() == 1);
  CHECK(std::abs(inside[0].depth - T(0.7)) <= tol);
  CHECK((inside[0].normal_world - Vec3<T>::UnitY()).norm() <= tol);
}

TEST_CASE("sphere against a non-convex mesh: one contact on a flat face, one per wall in a corner",
          "[collision][narrow]") {
  using T = double;
  const Collider<T> l(Mesh<T>(test::l_prism_mesh<T>(0.5))), s(Sphere<T>(0.25));
  // Under the bottom face (two triangles; the contact point is off their shared diagonal).
  const auto below = contacts(s, at<T>(0.2, -0.1, -0.5 - 0.25 + 0.01), l, Pose<T>{});
  REQUIRE(below.size() == 1);
  CHECK(std::abs(below[0].depth - 0.01) <= 1e-12);
  CHECK((below[0].normal_world + Vec3<T>::UnitZ()).norm() <= 1e-12);
  // In the concave corner: 0.01 into the floor z = 0 and the wall x = 0 of the notch.
  const auto corner = contacts(s, at<T>(0.24, 0.0, 0.24), l, Pose<T>{});
  REQUIRE(corner.size() == 2);
  bool up = false, side = false;
  for (const auto& k : corner) {
    CHECK(std::abs(k.depth - 0.01) <= 1e-12);
    up = up || (k.normal_world - Vec3<T>::UnitZ()).norm() <= 1e-12;
    side = side || (k.normal_world - Vec3<T>::UnitX()).norm() <= 1e-12;
  }
  CHECK(up);
  CHECK(side);
}

TEST_CASE("contacts move with a rigid motion of the whole scene", "[collision][narrow]") {
  using T = double;
  const auto ks = kinds<T>();
  const Collider<T> ground(HalfSpace<T>{});
  std::mt19937_64 rng(42);
  for (const auto& a : ks) {
    for (std::size_t j = 0; j <= ks.size(); ++j) {
      const bool is_ground = j == ks.size();
      if (!is_ground && ks[j].name == "L mesh") continue;  // FCL's triangle contacts: not rotation-exact
      if (a.name == "L mesh") continue;
      const Collider<T>& cb = is_ground ? ground : ks[j].collider;
      const T top = is_ground ? T(0) : ks[j].half_height;
      // A slightly tilted and shifted so that the configuration is generic.
      const Mat3<T> tilt = Eigen::AngleAxisd(0.2, Vec3<T>(1, 2, 0).normalized()).toRotationMatrix();
      const Pose<T> pa = at<T>(0.05, -0.03, top + a.half_height - 0.05, tilt), pb{};
      const auto base = contacts(a.collider, pa, cb, pb);
      const std::string bn = is_ground ? "ground" : ks[j].name;
      auto polyhedral_or_round = [](const std::string& k) {
        return k == "sphere" || k == "box" || k == "capsule" || k == "hull" || k == "convex mesh";
      };
      const bool analytic = is_ground || (a.name == "box" && bn == "box") || (a.name == "capsule" && bn == "capsule") ||
                            (a.name == "sphere" && polyhedral_or_round(bn)) || (bn == "sphere" && polyhedral_or_round(a.name));
      DYNAMIC_SECTION(a.name << " on " << (is_ground ? std::string("ground") : ks[j].name)) {
        REQUIRE(!base.empty());
        for (int trial = 0; trial < 5; ++trial) {
          const Pose<T> m = test::random_pose<T>(rng, 10.0);
          const auto moved = contacts(a.collider, pa.moved_by(m), cb, pb.moved_by(m));
          // Analytic pairs (and FCL's box-box, which is analytic too) to round-off of
          // coordinates ~10; the GJK/EPA pairs to EPA's tolerance: libccd's EPA normal for a
          // 0.15-deep overlap varies by ~5e-3 with the frame it is computed in (measured).
          INFO("trial " << trial);
          CHECK(same_set(base, moved, m, analytic ? 1e-9 : 1e-2));
        }
      }
    }
  }
}

TEST_CASE("bad input is an error, degenerate pairs give nothing", "[collision][narrow]") {
  using T = double;
  const Collider<T> s(Sphere<T>(1)), g(HalfSpace<T>{});
  CHECK_THROWS_AS(contacts(s, Pose<T>{}, s, Pose<T>{}, 4, 4), InvalidArgument);  // a body with itself
  Pose<T> bad{};
  bad.position.x() = std::numeric_limits<T>::quiet_NaN();
  CHECK_THROWS_AS(contacts(s, bad, s, Pose<T>{}, 0, 1), InvalidArgument);
  CHECK_THROWS_AS(contacts(s, Pose<T>{}, s, bad, 0, 1), InvalidArgument);
  Pose<T> sheared{};
  sheared.rotation(0, 1) = 0.5;
  CHECK_THROWS_WITH(contacts(s, sheared, s, Pose<T>{}, 0, 1), Catch::Contains("SO(3)"));
  CHECK(contacts(g, Pose<T>{}, g, Pose<T>{}, 0, 1).empty());  // two half-spaces
  // Concentric spheres: a well-defined (if arbitrary) normal, no NaN.
  const auto same_place = contacts(s, Pose<T>{}, s, Pose<T>{}, 0, 1);
  REQUIRE(same_place.size() == 1);
  CHECK(same_place[0].normal_world.allFinite());
  CHECK(same_place[0].depth == 2);
}

TEST_CASE("random poses of every pair never give malformed contacts", "[collision][narrow]") {
  using T = double;
  const auto ks = kinds<T>();
  std::mt19937_64 rng(11);
  std::vector<Contact<T>> out;
  int with_contacts = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto& a = ks[trial % ks.size()];
    const auto& b = ks[(trial / ks.size()) % ks.size()];
    out.clear();
    append_contacts(a.collider, test::random_pose<T>(rng, 0.6), 0, b.collider, test::random_pose<T>(rng, 0.6), 1, out);
    with_contacts += !out.empty();
    check_well_formed(out, 0, 1);
  }
  CHECK(with_contacts > 100);
}

TEMPLATE_TEST_CASE("analytic pairs in every scalar type", "[collision][narrow]", float, double, long double) {
  using T = TestType;
  const T tol = std::is_same_v<T, float> ? T(1e-5) : T(1e-12);
  const Collider<T> s(Sphere<T>(T(0.5))), g(HalfSpace<T>(Vec3<T>::UnitZ(), T(1))), b(Box<T>(T(1), T(1), T(1)));
  const auto ss = contacts(s, at<T>(T(0.9), T(0), T(0)), s, Pose<T>{});
  REQUIRE(ss.size() == 1);
  CHECK(std::abs(ss[0].depth - T(0.1)) <= tol);
  CHECK((ss[0].normal_world - Vec3<T>::UnitX()).norm() <= tol);
  CHECK((ss[0].point_world - Vec3<T>(T(0.45), T(0), T(0))).norm() <= tol);
  const auto sg = contacts(s, at<T>(T(3), T(4), T(1.45)), g, Pose<T>{});
  REQUIRE(sg.size() == 1);
  CHECK(std::abs(sg[0].depth - T(0.05)) <= tol);
  const auto bg = contacts(b, at<T>(T(0), T(0), T(1.5)), g, Pose<T>{});  // exactly touching
  CHECK(bg.size() == 4);
  CHECK(max_depth(bg) == T(0));
}

TEST_CASE("a tilted cube on a bumpy terrain mesh", "[collision][narrow]") {
  using T = double;
  const Collider<T> terrain(Mesh<T>(test::terrain_mesh<T>(16, 4.0))), cube(Box<T>(1, 1, 1));
  REQUIRE_FALSE(terrain.convex());
  const Pose<T> p{Vec3<T>(0.05, 0.02, 0.48), Eigen::AngleAxisd(0.05, Vec3<T>(1, 1, 0).normalized()).toRotationMatrix()};
  const auto cs = contacts(cube, p, terrain, Pose<T>{});
  REQUIRE(cs.size() >= 3);
  check_well_formed(cs, 0, 1);
  // Every cube corner below the terrain surface shows up as a contact (the surface is within
  // 0.05 of z = 0 here, its normals within 6 degrees of z).
  const Vec3<T> h(0.5, 0.5, 0.5);
  for (const auto& c : test::box_corners<T>(h)) {
    const Vec3<T> w = p.to_world(c);
    const T surface = 0.05 * std::sin(3 * w.x()) * std::cos(2 * w.y());
    if (w.z() > surface - 0.01) continue;  // clearly below only (the grid is piecewise flat)
    bool found = false;
    for (const auto& k : cs) found = found || (k.point_world.head<2>() - w.head<2>()).norm() <= 0.01;
    CHECK(found);
  }
  for (const auto& k : cs) {
    CHECK(k.normal_world.z() >= std::cos(0.11));
    CHECK(k.depth <= 0.1);
  }
}
