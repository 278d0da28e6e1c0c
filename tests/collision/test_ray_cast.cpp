// A ray against one shape at a pose, against closed forms: the distance to the surface along
// the ray and the face normal, for every shape, rotated poses, tangent and missing rays, a
// max distance short of the surface, rays from inside, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "rigid/collision/ray_cast.hpp"
#include "test_helpers.hpp"

using namespace rigid;

namespace {

template <Scalar T>
T tolerance() {
  // A thousand ulps of the unit lengths in these scenes: the slab and root formulas lose a
  // few digits at most (float: 1.2e-4, double: 2.3e-13). The scenes' numbers are double
  // literals (T(1.3)), so long double is held to double's figure.
  return T(1024) * std::max(std::numeric_limits<T>::epsilon(), T(std::numeric_limits<double>::epsilon()));
}

template <Scalar T>
Pose<T> at(T x, T y, T z, const Mat3<T>& R = Mat3<T>::Identity()) {
  return {Vec3<T>(x, y, z), R};
}

template <Scalar T>
Mat3<T> rotation(T angle, const Vec3<T>& axis) {
  return Eigen::AngleAxis<T>(angle, axis.normalized()).toRotationMatrix();
}

template <Scalar T>
void check_hit(const std::optional<ShapeRayHit<T>>& hit, std::type_identity_t<T> distance,
               const std::type_identity_t<Vec3<T>>& normal, std::type_identity_t<T> tol) {
  REQUIRE(hit);
  CHECK(std::abs(hit->distance - distance) <= tol);
  CHECK((hit->normal_world - normal).norm() <= tol);
}

}  // namespace

TEMPLATE_TEST_CASE("sphere: hit at |c - o| - r along the centre line, with the normal towards the origin", "[collision][ray]",
                   float, double, long double) {
  using T = TestType;
  const Shape<T> ball = Sphere<T>(T(0.5));
  const Pose<T> pose = at<T>(T(1), T(2), T(3));
  // From (1, 2, -2) up +z: the centre is 5 away, so the surface is at 5 - 0.5 = 4.5, point (1, 2, 2.5).
  const Vec3<T> o(T(1), T(2), T(-2));
  const auto hit = ray_cast(ball, pose, o, Vec3<T>::UnitZ(), T(10));
  check_hit(hit, T(4.5), Vec3<T>(-Vec3<T>::UnitZ()), tolerance<T>());
  CHECK((hit->point_world - Vec3<T>(T(1), T(2), T(2.5))).norm() <= tolerance<T>());
  // Off the centre line by b = 0.3: the chord's near end at d = 5 - sqrt(0.25 - 0.09) = 5 - 0.4 = 4.6,
  // the normal (0.3, 0, -0.4) / 0.5.
  const auto off = ray_cast(ball, pose, Vec3<T>(T(1.3), T(2), T(-2)), Vec3<T>::UnitZ(), T(10));
  check_hit(off, T(4.6), Vec3<T>(T(0.6), T(0), T(-0.8)), tolerance<T>());
  // Max distance short of the surface: none; exactly at it: the hit.
  CHECK_FALSE(ray_cast(ball, pose, o, Vec3<T>::UnitZ(), T(4.49)));
  CHECK(ray_cast(ball, pose, o, Vec3<T>::UnitZ(), T(4.5) + tolerance<T>()));
  // Pointing away, and passing 0.6 > r from the centre: misses.
  CHECK_FALSE(ray_cast(ball, pose, o, Vec3<T>(-Vec3<T>::UnitZ()), T(100)));
  CHECK_FALSE(ray_cast(ball, pose, Vec3<T>(T(1.6), T(2), T(-2)), Vec3<T>::UnitZ(), T(100)));
}

TEST_CASE("sphere: a tangent ray touches at the tangent point, just outside it misses", "[collision][ray]") {
  using T = double;
  const Shape<T> ball = Sphere<T>(1.0);
  // The line x = 1 touches the unit sphere at (1, 0, 0), 3 along the ray from (1, 0, -3).
  const auto touch = ray_cast(ball, Pose<T>{}, Vec3<T>(1, 0, -3), Vec3<T>::UnitZ(), 10.0);
  check_hit(touch, 3.0, Vec3<T>::UnitX(), 1e-12);
  CHECK_FALSE(ray_cast(ball, Pose<T>{}, Vec3<T>(1 + 1e-9, 0, -3), Vec3<T>::UnitZ(), 10.0));
  // 1e-9 inside: the chord's half-length is sqrt(2e-9) ~ 4.5e-5 (r^2 - b^2 = 2e-9 to first order).
  const auto graze = ray_cast(ball, Pose<T>{}, Vec3<T>(1 - 1e-9, 0, -3), Vec3<T>::UnitZ(), 10.0);
  REQUIRE(graze);
  CHECK(graze->distance == Approx(3 - std::sqrt(2e-9)).epsilon(1e-9));
}

TEMPLATE_TEST_CASE("box: the slab method hits the face the ray enters, at a rotated pose too", "[collision][ray]", float,
                   double, long double) {
  using T = TestType;
  const Shape<T> unit = Box<T>(T(1), T(2), T(4));  // half extents 0.5, 1, 2
  const Pose<T> pose = at<T>(T(3), T(0), T(0));
  // Along +x from the origin: the face x = 3 - 0.5 at distance 2.5, normal -x.
  check_hit(ray_cast(unit, pose, Vec3<T>::Zero(), Vec3<T>::UnitX(), T(10)), T(2.5), Vec3<T>(-Vec3<T>::UnitX()),
            tolerance<T>());
  // Down -z from above: the top face z = 2 from z = 5, distance 3, normal +z.
  check_hit(ray_cast(unit, pose, Vec3<T>(T(3.2), T(0.9), T(5)), Vec3<T>(-Vec3<T>::UnitZ()), T(10)), T(3),
            Vec3<T>(Vec3<T>::UnitZ()), tolerance<T>());
  // Just past the edge y = 1: misses; parallel to a face outside its slab: misses.
  CHECK_FALSE(ray_cast(unit, pose, Vec3<T>(T(3.2), T(1.01), T(5)), Vec3<T>(-Vec3<T>::UnitZ()), T(10)));
  CHECK_FALSE(ray_cast(unit, pose, Vec3<T>(T(0), T(0), T(2.5)), Vec3<T>::UnitX(), T(10)));
  // Max distance short of the face.
  CHECK_FALSE(ray_cast(unit, pose, Vec3<T>::Zero(), Vec3<T>::UnitX(), T(2.4)));
  // Turned 90 degrees about z: the half extent along world x is now 1 (the body y side), so the
  // face is at x = 2, distance 2, and its normal is still -x in the world.
  const Pose<T> turned = at<T>(T(3), T(0), T(0), rotation<T>(std::numbers::pi_v<T> / 2, Vec3<T>::UnitZ()));
  check_hit(ray_cast(unit, turned, Vec3<T>::Zero(), Vec3<T>::UnitX(), T(10)), T(2), Vec3<T>(-Vec3<T>::UnitX()),
            tolerance<T>());
}

TEST_CASE("box: a ray at a box turned 45 degrees enters the later of its two entering faces", "[collision][ray]") {
  using T = double;
  // A unit cube turned 45 degrees about z. In body coordinates the ray (x, y) = (-5 + t, y)
  // is R^T (x, y) = ((x + y), (y - x)) / sqrt 2: moving +x it enters the face x_b = -0.5 at
  // x = -0.5 sqrt 2 - y and the face y_b = +0.5 at x = y - 0.5 sqrt 2, the later of the two.
  const Shape<T> cube = Box<T>(1, 1, 1);
  const Pose<T> pose = at<T>(0, 0, 0, rotation<T>(std::numbers::pi / 4, Vec3<T>::UnitZ()));
  const double y = 0.1, x_face = y - 0.5 * std::sqrt(2.0);
  const auto hit = ray_cast(cube, pose, Vec3<T>(-5, y, 0), Vec3<T>::UnitX(), 10.0);
  REQUIRE(hit);
  CHECK(hit->distance == Approx(5 + x_face).epsilon(1e-14));
  // The face y_b = +0.5 has world normal R e_y = (-sin 45, cos 45, 0).
  CHECK((hit->normal_world - Vec3<T>(-std::sqrt(0.5), std::sqrt(0.5), 0)).norm() <= 1e-14);
}

TEMPLATE_TEST_CASE("capsule: the side between the end centres and the end spheres", "[collision][ray]", float, double,
                   long double) {
  using T = TestType;
  const Shape<T> pill = Capsule<T>(T(0.5), T(2));  // axis body z, ends at z = +-1
  // Side: along +x at z = 0.7 hits x = -0.5, distance 4.5 from x = -5, normal -x.
  check_hit(ray_cast(pill, Pose<T>{}, Vec3<T>(T(-5), T(0), T(0.7)), Vec3<T>::UnitX(), T(10)), T(4.5),
            Vec3<T>(-Vec3<T>::UnitX()), tolerance<T>());
  // End cap: down the axis from z = 5 meets the top of the upper sphere at z = 1.5: distance 3.5, +z.
  check_hit(ray_cast(pill, Pose<T>{}, Vec3<T>(T(0), T(0), T(5)), Vec3<T>(-Vec3<T>::UnitZ()), T(10)), T(3.5),
            Vec3<T>::UnitZ(), tolerance<T>());
  // Along x at z = 1.3 (above the cylinder part): the upper sphere's chord at height 0.3 has
  // half-length sqrt(0.25 - 0.09) = 0.4, so x = -0.4, distance 4.6, normal (-0.4, 0, 0.3) / 0.5.
  check_hit(ray_cast(pill, Pose<T>{}, Vec3<T>(T(-5), T(0), T(1.3)), Vec3<T>::UnitX(), T(10)), T(4.6),
            Vec3<T>(T(-0.8), T(0), T(0.6)), tolerance<T>());
  // Above z = 1.5: misses.
  CHECK_FALSE(ray_cast(pill, Pose<T>{}, Vec3<T>(T(-5), T(0), T(1.51)), Vec3<T>::UnitX(), T(10)));
  // Lying along world x (body z turned onto x by 90 degrees about y): down -z at x = 0.7 meets
  // the side at z = 0.5 from z = 5: distance 4.5, normal +z.
  const Pose<T> lying = at<T>(T(0), T(0), T(0), rotation<T>(std::numbers::pi_v<T> / 2, Vec3<T>::UnitY()));
  check_hit(ray_cast(pill, lying, Vec3<T>(T(0.7), T(0), T(5)), Vec3<T>(-Vec3<T>::UnitZ()), T(10)), T(4.5),
            Vec3<T>::UnitZ(), tolerance<T>());
}

TEMPLATE_TEST_CASE("cylinder: side and caps, a ray along the axis, one that slips past the rim", "[collision][ray]",
                   float, double, long double) {
  using T = TestType;
  const Shape<T> can = Cylinder<T>(T(0.5), T(2));  // axis body z, caps at z = +-1
  // Side from -x at z = 0.9: x = -0.5, distance 4.5.
  check_hit(ray_cast(can, Pose<T>{}, Vec3<T>(T(-5), T(0), T(0.9)), Vec3<T>::UnitX(), T(10)), T(4.5),
            Vec3<T>(-Vec3<T>::UnitX()), tolerance<T>());
  // Along the axis, off it by 0.3: the top cap z = 1 from z = 4, distance 3, normal +z.
  check_hit(ray_cast(can, Pose<T>{}, Vec3<T>(T(0.3), T(0), T(4)), Vec3<T>(-Vec3<T>::UnitZ()), T(10)), T(3),
            Vec3<T>::UnitZ(), tolerance<T>());
  // Outside the radius along the axis: misses; past the cap edge (z = 1.1 across): misses.
  CHECK_FALSE(ray_cast(can, Pose<T>{}, Vec3<T>(T(0.6), T(0), T(4)), Vec3<T>(-Vec3<T>::UnitZ()), T(10)));
  CHECK_FALSE(ray_cast(can, Pose<T>{}, Vec3<T>(T(-5), T(0), T(1.1)), Vec3<T>::UnitX(), T(10)));
  // A 45-degree ray down through the rim region: from (-3, 0, 3) along (1, 0, -1)/sqrt 2 it
  // reaches the cap plane z = 1 at x = -1 (outside the radius) and the side x = -0.5 at
  // z = 0.5: distance 2.5 sqrt 2, normal -x.
  const Vec3<T> down = Vec3<T>(T(1), T(0), T(-1)).normalized();
  check_hit(ray_cast(can, Pose<T>{}, Vec3<T>(T(-3), T(0), T(3)), down, T(10)), T(2.5) * std::sqrt(T(2)),
            Vec3<T>(-Vec3<T>::UnitX()), T(4) * tolerance<T>());
  // Rotated onto y (90 degrees about x) and moved to (0, 5, 0): the cap at y = 4 from the origin.
  const Pose<T> turned = at<T>(T(0), T(5), T(0), rotation<T>(std::numbers::pi_v<T> / 2, Vec3<T>::UnitX()));
  check_hit(ray_cast(can, turned, Vec3<T>::Zero(), Vec3<T>::UnitY(), T(10)), T(4), Vec3<T>(-Vec3<T>::UnitY()),
            tolerance<T>());
}

TEMPLATE_TEST_CASE("half-space: the plane crossed from outside at height / cos", "[collision][ray]", float, double,
                   long double) {
  using T = TestType;
  const Shape<T> ground = HalfSpace<T>(Vec3<T>::UnitZ(), T(1));  // z <= 1
  // From z = 3 at 60 degrees from the vertical: the plane is 2 below, so 2 / cos 60 = 4 along it.
  const T s = std::sqrt(T(3)) / 2;
  const Vec3<T> d(s, T(0), T(-0.5));
  check_hit(ray_cast(ground, Pose<T>{}, Vec3<T>(T(0), T(0), T(3)), d, T(10)), T(4), Vec3<T>::UnitZ(), tolerance<T>());
  // Parallel, or pointing away: none. From inside (below the plane): none.
  CHECK_FALSE(ray_cast(ground, Pose<T>{}, Vec3<T>(T(0), T(0), T(3)), Vec3<T>::UnitX(), T(10)));
  CHECK_FALSE(ray_cast(ground, Pose<T>{}, Vec3<T>(T(0), T(0), T(3)), Vec3<T>::UnitZ(), T(10)));
  CHECK_FALSE(ray_cast(ground, Pose<T>{}, Vec3<T>(T(0), T(0), T(0)), Vec3<T>(-Vec3<T>::UnitZ()), T(10)));
  // A posed half-space: z_b <= 1 with body z turned onto world x (90 degrees about y) and the
  // body at x = 2 is the wall x <= 3, outward normal +x: from x = 10 along -x it is 7 away.
  const Pose<T> wall = at<T>(T(2), T(0), T(0), rotation<T>(std::numbers::pi_v<T> / 2, Vec3<T>::UnitY()));
  check_hit(ray_cast(ground, wall, Vec3<T>(T(10), T(0), T(0)), Vec3<T>(-Vec3<T>::UnitX()), T(10)), T(7),
            Vec3<T>::UnitX(), T(8) * tolerance<T>());
}

TEMPLATE_TEST_CASE("convex hull and mesh of a box: the same distances and normals as the box", "[collision][ray]",
                   float, double) {
  using T = TestType;
  const Vec3<T> h(T(0.5), T(1), T(2));
  const Shape<T> box = Box<T>(T(2) * h);
  const Shape<T> hull = make_convex_hull(test::box_corners(h));
  const Shape<T> mesh = Mesh<T>(test::cube_mesh(h));
  std::mt19937 rng(7);
  std::uniform_real_distribution<T> u(T(-1), T(1));
  int hits = 0;
  for (int k = 0; k < 500; ++k) {
    // Rays from a shell of radius 6 aimed at random points near the box: the box's slab answer
    // is the closed form the hull's planes and the mesh's triangles must reproduce.
    const Pose<T> pose = at<T>(u(rng), u(rng), u(rng), rotation<T>(T(3) * u(rng), Vec3<T>(u(rng), u(rng), T(1))));
    const Vec3<T> o = Vec3<T>(u(rng), u(rng), u(rng)).normalized() * T(6);
    const Vec3<T> target = pose.position + Vec3<T>(u(rng), u(rng), u(rng)) * T(1.5);
    const Vec3<T> d = (target - o).normalized();
    const auto a = ray_cast(box, pose, o, d, T(20));
    const auto b = ray_cast(hull, pose, o, d, T(20));
    const auto c = ray_cast(mesh, pose, o, d, T(20));
    // A ray within round-off of an edge may be a hit for one and a miss for another.
    if (a.has_value() != b.has_value() || a.has_value() != c.has_value()) {
      const T edge_tol = std::is_same_v<T, float> ? T(1e-4) : T(1e-10);
      REQUIRE((a || b || c));
      const Vec3<T> p = pose.to_body((a ? a : b ? b : c)->point_world);
      const int on_faces = int(std::abs(std::abs(p.x()) - h.x()) <= edge_tol) +
                           int(std::abs(std::abs(p.y()) - h.y()) <= edge_tol) +
                           int(std::abs(std::abs(p.z()) - h.z()) <= edge_tol);
      CHECK(on_faces >= 2);
      continue;
    }
    if (!a) continue;
    ++hits;
    const T tol = std::is_same_v<T, float> ? T(2e-5) : T(1e-12);
    CHECK(std::abs(b->distance - a->distance) <= tol);
    CHECK(std::abs(c->distance - a->distance) <= tol);
    // The normal is ambiguous only at an edge, which random rays meet with probability 0.
    CHECK((b->normal_world - a->normal_world).norm() <= T(100) * tol);
    CHECK((c->normal_world - a->normal_world).norm() <= T(100) * tol);
  }
  // Rays aimed within 1.5 m of the centre meet the box about two times in three (326 of 500
  // for double on this seed, 335 for float): enough hits that the comparison means something.
  CHECK(hits > 250);
}

TEST_CASE("mesh: a non-convex mesh is hit on the face the ray meets first, from either side of the notch",
          "[collision][ray]") {
  using T = double;
  // The L-prism: the cube [-1, 1]^3 without its +x +z quarter. Down -z at x = 0.5 passes the
  // notch and meets the face z = 0 (distance 5 from z = 5); at x = -0.5 the top z = 1 (4).
  const Shape<T> ell = Mesh<T>(test::l_prism_mesh(1.0));
  check_hit(ray_cast(ell, Pose<T>{}, Vec3<T>(0.5, 0.2, 5), Vec3<T>(-Vec3<T>::UnitZ()), 10.0), 5.0, Vec3<T>::UnitZ(),
            1e-14);
  check_hit(ray_cast(ell, Pose<T>{}, Vec3<T>(-0.5, 0.2, 5), Vec3<T>(-Vec3<T>::UnitZ()), 10.0), 4.0, Vec3<T>::UnitZ(),
            1e-14);
  // Along -x at z = 0.5 from x = 5: through the notch to its wall x = 0 (distance 5), normal +x.
  check_hit(ray_cast(ell, Pose<T>{}, Vec3<T>(5, 0.2, 0.5), Vec3<T>(-Vec3<T>::UnitX()), 10.0), 5.0, Vec3<T>::UnitX(),
            1e-14);
}

TEMPLATE_TEST_CASE("a ray from inside a solid hits nothing, and from the surface inwards it hits at 0", "[collision][ray]",
                   float, double) {
  using T = TestType;
  const Vec3<T> h(T(0.5), T(0.5), T(0.5));
  const std::vector<Shape<T>> solids{Sphere<T>(T(0.5)),
                                     Box<T>(T(2) * h),
                                     Capsule<T>(T(0.25), T(0.5)),
                                     Cylinder<T>(T(0.5), T(1)),
                                     HalfSpace<T>(Vec3<T>::UnitZ(), T(0.5)),
                                     make_convex_hull(test::box_corners(h)),
                                     Mesh<T>(test::cube_mesh(h))};
  const Pose<T> pose = at<T>(T(1), T(-2), T(3));
  for (const Shape<T>& s : solids) {
    INFO(name(kind(s)));
    // From the centre, every way out: the surface is not entered, so no hit.
    for (const Vec3<T>& d : {Vec3<T>(Vec3<T>::UnitX()), Vec3<T>(-Vec3<T>::UnitZ()), Vec3<T>(Vec3<T>(1, 2, 3).normalized())})
      CHECK_FALSE(ray_cast(s, pose, pose.position, d, T(10)));
    // On the top (z = 0.5 for all seven) pointing down: distance 0, normal +z.
    const Vec3<T> top = pose.position + Vec3<T>(T(0), T(0), T(0.5));
    const auto hit = ray_cast(s, pose, top, Vec3<T>(-Vec3<T>::UnitZ()), T(10));
    check_hit(hit, T(0), Vec3<T>::UnitZ(), tolerance<T>());
    // From just above, pointing up: nothing.
    CHECK_FALSE(ray_cast(s, pose, Vec3<T>(top + Vec3<T>(T(0), T(0), T(0.01))), Vec3<T>::UnitZ(), T(10)));
    // max_distance 0 from just above: nothing; from the surface: the hit at 0.
    CHECK_FALSE(ray_cast(s, pose, Vec3<T>(top + Vec3<T>(T(0), T(0), T(0.01))), Vec3<T>(-Vec3<T>::UnitZ()), T(0)));
    CHECK(ray_cast(s, pose, top, Vec3<T>(-Vec3<T>::UnitZ()), T(0)));
  }
}

TEST_CASE("ray cast: an infinite max distance is allowed, and bad input is refused, naming the value", "[collision][ray]") {
  using T = double;
  using Catch::Matchers::Contains;
  const Shape<T> ball = Sphere<T>(1.0);
  const auto far = ray_cast(ball, at<T>(0, 0, 1e6), Vec3<T>::Zero(), Vec3<T>::UnitZ(), std::numeric_limits<T>::infinity());
  REQUIRE(far);
  CHECK(far->distance == Approx(1e6 - 1).epsilon(1e-15));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(ray_cast(ball, Pose<T>{}, Vec3<T>(nan, 0, 0), Vec3<T>::UnitZ(), 1.0), Contains("origin") && Contains("nan"));
  CHECK_THROWS_WITH(ray_cast(ball, Pose<T>{}, Vec3<T>::Zero(), Vec3<T>(0, 0, 2), 1.0),
                    Contains("unit") && Contains("length 2"));
  CHECK_THROWS_AS(ray_cast(ball, Pose<T>{}, Vec3<T>::Zero(), Vec3<T>::Zero(), 1.0), InvalidArgument);
  CHECK_THROWS_AS(ray_cast(ball, Pose<T>{}, Vec3<T>::Zero(), Vec3<T>(nan, 0, 0), 1.0), InvalidArgument);
  CHECK_THROWS_WITH(ray_cast(ball, Pose<T>{}, Vec3<T>::Zero(), Vec3<T>::UnitZ(), -1.0), Contains("-1"));
  CHECK_THROWS_WITH(ray_cast(ball, Pose<T>{}, Vec3<T>::Zero(), Vec3<T>::UnitZ(), nan), Contains("max distance"));
}
