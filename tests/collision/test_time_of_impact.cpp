// Time of impact against the analytic time: a fast small sphere through a thin box (which a
// discrete test at the step's ends misses entirely) and onto a half-space, by conservative
// advancement and by bisection; meshes; a turning body; bad input.
#include <catch2/catch.hpp>

#include "test_helpers.hpp"

using namespace rigid;

namespace {
template <Scalar T>
Pose<T> at(T x, T y, T z, const Mat3<T>& R = Mat3<T>::Identity()) {
  return {Vec3<T>(x, y, z), R};
}
}  // namespace

TEMPLATE_TEST_CASE("fast sphere onto a half-space", "[collision][toi]", float, double, long double) {
  using T = TestType;
  const Collider<T> s(Sphere<T>(T(0.5))), g(HalfSpace<T>{});
  // From z = 10 to z = -10 in one step: the surface touches z = 0 at s = 9.5 / 20.
  const T exact = T(0.475);
  const T tol = std::is_same_v<T, float> ? T(1e-5) : T(1e-7);
  const auto ca = conservative_advancement(s, at<T>(T(1), T(2), T(10)), at<T>(T(1), T(2), T(-10)), g, Pose<T>{}, Pose<T>{});
  CHECK(ca.hit);
  CHECK(ca.time <= exact + tol);
  CHECK(ca.time >= exact - tol);
  CHECK(ca.iterations <= 3);  // a translation along the normal: exact in one advance
  const auto bi = bisection(s, at<T>(T(1), T(2), T(10)), at<T>(T(1), T(2), T(-10)), g, Pose<T>{}, Pose<T>{});
  CHECK(bi.hit);
  CHECK(bi.time <= exact + tol);
  CHECK(bi.upper >= exact - tol);
  CHECK(bi.upper - bi.time <= T(1e-4));
}

TEST_CASE("fast sphere through a thin box: no tunnelling", "[collision][toi]") {
  using T = double;
  const Collider<T> s(Sphere<T>(0.1)), wall(Box<T>(0.01, 2, 2));
  const Pose<T> a0 = at<T>(-5, 0.3, -0.2), a1 = at<T>(5, 0.3, -0.2), b{};
  // A discrete test at the ends of the step sees nothing.
  CHECK(contacts(s, a0, wall, b).empty());
  CHECK(contacts(s, a1, wall, b).empty());
  // The sphere's surface meets the face x = -0.005 when its centre is at x = -0.105.
  const double exact = (-0.105 + 5) / 10;
  const auto ca = conservative_advancement(s, a0, a1, wall, b, b);
  REQUIRE(ca.hit);
  CHECK(ca.time <= exact + 1e-9);
  CHECK(ca.time >= exact - 2e-7);  // stops within distance_tolerance (1e-6) / speed (10)
  const auto bi = bisection(s, a0, a1, wall, b, b);
  REQUIRE(bi.hit);
  CHECK(bi.time <= exact);
  CHECK(bi.upper >= exact - 2e-7);
  CHECK(bi.upper - bi.time <= 1e-8);
  // Passing beside the wall: no hit.
  CHECK_FALSE(conservative_advancement(s, at<T>(-5, 1.2, 0), at<T>(5, 1.2, 0), wall, b, b).hit);
  CHECK_FALSE(bisection(s, at<T>(-5, 1.2, 0), at<T>(5, 1.2, 0), wall, b, b).hit);
  // Both moving: the same relative motion gives the same time.
  const auto both = conservative_advancement(s, at<T>(-2.5, 0.3, -0.2), at<T>(2.5, 0.3, -0.2), wall, at<T>(2.5, 0, 0),
                                             at<T>(-2.5, 0, 0));
  REQUIRE(both.hit);
  CHECK(std::abs(both.time - exact) <= 2e-7);
}

TEST_CASE("time of impact against meshes", "[collision][toi]") {
  using T = double;
  const Collider<T> s(Sphere<T>(0.1)), cube(Mesh<T>(test::cube_mesh<T>(Vec3<T>(0.005, 1, 1)))),
      l(Mesh<T>(test::l_prism_mesh<T>(0.5)));
  const double exact = (-0.105 + 5) / 10;
  // A thin convex mesh plate (it collides as a polyhedron).
  const auto ca = conservative_advancement(s, at<T>(-5, 0.3, 0.1), at<T>(5, 0.3, 0.1), cube, Pose<T>{}, Pose<T>{});
  REQUIRE(ca.hit);
  CHECK(std::abs(ca.time - exact) <= 2e-7);
  // The non-convex L: falling onto its top (z = 0.5, over x < 0) from z = 5.
  const double exact_l = (5 - 0.6) / 10;
  const auto cl = conservative_advancement(s, at<T>(-0.25, 0, 5), at<T>(-0.25, 0, -5), l, Pose<T>{}, Pose<T>{});
  REQUIRE(cl.hit);
  CHECK(std::abs(cl.time - exact_l) <= 2e-7);
  // Into the notch (x > 0): the floor is at z = 0.
  const auto notch = conservative_advancement(s, at<T>(0.25, 0, 5), at<T>(0.25, 0, -5), l, Pose<T>{}, Pose<T>{});
  REQUIRE(notch.hit);
  CHECK(std::abs(notch.time - (5 - 0.1) / 10) <= 2e-7);
  // Bisection on a mesh needs an explicit sample count (a mesh has no inner radius).
  CHECK_THROWS_AS(bisection(s, at<T>(-0.25, 0, 5), at<T>(-0.25, 0, -5), l, Pose<T>{}, Pose<T>{}), InvalidArgument);
  TimeOfImpactOptions<T> opt;
  opt.samples = 100;
  const auto bl = bisection(s, at<T>(-0.25, 0, 5), at<T>(-0.25, 0, -5), l, Pose<T>{}, Pose<T>{}, opt);
  REQUIRE(bl.hit);
  CHECK(bl.time <= exact_l);
  CHECK(bl.upper >= exact_l - 1e-7);
}

TEST_CASE("a turning bar: conservative advancement stops at the first contact", "[collision][toi]") {
  using T = double;
  // A bar along x, 2 long, turning by 90 degrees about z in the step; a sphere at (0.2, 0.8).
  // The bar's end sweeps y = r sin(theta): the first contact is where the bar's side
  // (half-width 0.05) reaches the sphere (radius 0.1) — no closed form needed: check that the
  // reported time is touching and that no earlier time overlaps.
  const Collider<T> bar(Box<T>(2, 0.1, 0.1)), s(Sphere<T>(0.1));
  const Pose<T> b0{}, b1{Vec3<T>::Zero(), Eigen::AngleAxisd(std::numbers::pi / 2, Vec3<T>::UnitZ()).toRotationMatrix()};
  const Pose<T> sp = at<T>(0.2, 0.8, 0);
  const auto r = conservative_advancement(bar, b0, b1, s, sp, sp);
  REQUIRE(r.hit);
  const double d = detail::separation(bar, interpolate(b0, b1, r.time), s, sp);
  CHECK(d >= 0);
  CHECK(d <= 1e-6);
  for (int k = 0; k < 200; ++k) {
    const double t = r.time * k / 200;
    CHECK(detail::separation(bar, interpolate(b0, b1, t), s, sp) > 0);
  }
  // The bar's side line through the sphere centre: angle atan2(0.8, 0.2) minus the angle the
  // half-widths subtend, asin(0.15 / |c|); as a fraction of pi/2.
  const double c = std::hypot(0.2, 0.8);
  const double exact = (std::atan2(0.8, 0.2) - std::asin(0.15 / c)) / (std::numbers::pi / 2);
  CHECK(std::abs(r.time - exact) <= 1e-5);
  const auto bi = bisection(bar, b0, b1, s, sp, sp);
  REQUIRE(bi.hit);
  CHECK(bi.time <= exact + 1e-6);
  CHECK(bi.upper >= exact - 1e-6);
}

TEST_CASE("time of impact rejects bad motions", "[collision][toi]") {
  using T = double;
  const Collider<T> s(Sphere<T>(0.1)), g(HalfSpace<T>{});
  Pose<T> bad{};
  bad.position.x() = std::numeric_limits<T>::quiet_NaN();
  CHECK_THROWS_AS(conservative_advancement(s, bad, Pose<T>{}, g, Pose<T>{}, Pose<T>{}), InvalidArgument);
  CHECK_THROWS_AS(bisection(s, Pose<T>{}, bad, g, Pose<T>{}, Pose<T>{}), InvalidArgument);
  const Pose<T> turned{Vec3<T>::Zero(), Eigen::AngleAxisd(0.1, Vec3<T>::UnitX()).toRotationMatrix()};
  CHECK_THROWS_AS(conservative_advancement(s, at<T>(0, 0, 5), at<T>(0, 0, 4), g, Pose<T>{}, turned), InvalidArgument);
  // Already touching at the start: time 0.
  const auto r = conservative_advancement(s, at<T>(0, 0, 0.1), at<T>(0, 0, 5), g, Pose<T>{}, Pose<T>{});
  CHECK(r.hit);
  CHECK(r.time == 0);
}
