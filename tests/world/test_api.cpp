// The World's API as a user meets it: one-line bodies, materials with named fields and combine
// rules, one word for fixed bodies, angular velocity in either frame, the world's settings.
#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/collision/convex_hull.hpp"
#include "rigid/integrate/all.hpp"
#include "scenes/scenes.hpp"

using namespace rigid;

TEST_CASE("a dynamic body in one line: mass properties exactly those of its shape", "[world][api]") {
  // The closed forms of MassProperties: a solid sphere's I = 2/5 m r^2, a box's m/12 (b^2 + c^2).
  const BodyDesc<double> ball = dynamic_body(Sphere{0.1}, TotalMass{2.0});
  REQUIRE(ball.mass);
  CHECK(ball.type == BodyType::dynamic);
  CHECK(ball.mass->mass() == 2.0);
  CHECK((ball.mass->I_body() - MassProperties<double>::solid_sphere(2.0, 0.1).I_body()).norm() == 0.0);
  const BodyDesc<double> box = dynamic_body(Box{0.2, 0.4, 0.6}, Density{1000.0});
  CHECK(box.mass->mass() == Approx(1000.0 * 0.2 * 0.4 * 0.6).epsilon(1e-15));
  CHECK((box.mass->I_body() - MassProperties<double>::solid_box(box.mass->mass(), Vec3<double>(0.2, 0.4, 0.6)).I_body())
            .norm() <= 1e-15);
  CHECK(std::holds_alternative<Box<double>>(*box.shape));
  // A half-space has no mass.
  CHECK_THROWS_AS(dynamic_body(HalfSpace<double>{}, TotalMass{1.0}), InvalidArgument);
  CHECK_THROWS_AS(dynamic_body(Sphere{0.1}, TotalMass{-1.0}), InvalidArgument);
}

TEST_CASE("a hull off its centre of mass is recentred by the one-line body", "[world][api]") {
  // A unit cube's corners shifted by (1, 2, 3): its centre of mass is (1.5, 2.5, 3.5) in the
  // points' frame; the body's shape is the cube about the origin, I = m/6 E.
  std::vector<Vec3<double>> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back(Vec3<double>(1 + (i & 1), 2 + ((i >> 1) & 1), 3 + ((i >> 2) & 1)));
  const BodyDesc<double> d = dynamic_body(make_convex_hull(corners), TotalMass{6.0});
  const auto& hull = std::get<ConvexHull<double>>(*d.shape);
  Vec3<double> lo = hull.data->vertices[0], hi = lo;
  for (const auto& v : hull.data->vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  CHECK((lo - Vec3<double>::Constant(-0.5)).norm() <= 1e-14);
  CHECK((hi - Vec3<double>::Constant(0.5)).norm() <= 1e-14);
  CHECK((d.mass->I_body() - Mat3<double>::Identity()).norm() <= 1e-13);  // m/6 = 1
}

TEST_CASE("fluent setters place, orient and start the body, with angular velocity in either frame", "[world][api]") {
  const Mat3<double> R = so3_exp<double>(Vec3<double>(0.3, -0.4, 0.5));
  const Vec3<double> w_body(1, -2, 0.5);
  CollisionWorld<double> w;
  const BodyId ground = w.add_body(fixed_body(HalfSpace<double>{}));
  const BodyId a = w.add_body(
      dynamic_body(Box{1.0, 2.0, 3.0}, TotalMass{2.0}).at({0, 0, 5}).oriented(R).moving({1, 0, 0}).spinning_body(w_body));
  const BodyId b = w.add_body(dynamic_body(Box{1.0, 2.0, 3.0}, TotalMass{2.0})
                                  .at({4, 0, 5})
                                  .oriented(R)
                                  .moving({1, 0, 0})
                                  .spinning_world(R * w_body)
                                  .with(Material<double>{.restitution = 0.5, .friction = 0.2}));
  CHECK(w.type(ground) == BodyType::fixed);
  CHECK(w.state(a).x_world == Vec3<double>(0, 0, 5));
  CHECK(w.velocity(a) == Vec3<double>(1, 0, 0));
  // The same world angular velocity either way: L = R I0 R^T w_world.
  CHECK((w.angular_velocity(a) - R * w_body).norm() <= 1e-14);
  CHECK((w.state(a).L_world - w.state(b).L_world).norm() <= 1e-14);
  CHECK(w.material(b).restitution == 0.5);
  CHECK(w.material(b).friction == 0.2);
  // Both frames at once is ambiguous: refused, naming both, and nothing is added.
  BodyDesc<double> both = dynamic_body(Sphere{0.1}, TotalMass{1.0}).spinning_world({1, 0, 0}).spinning_body({0, 1, 0});
  const std::size_t before = w.body_count();
  try {
    w.add_body(both);
    FAIL("accepted an angular velocity in both frames");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("both frames") != std::string::npos);
  }
  CHECK(w.body_count() == before);
}

TEST_CASE("fixed is the one word for a body that never moves", "[world][api]") {
  CHECK(std::string(name(BodyType::fixed)) == "fixed");
  CollisionWorld<double> w;
  const BodyId ground = w.add_body(fixed_body(HalfSpace<double>{}));
  try {
    w.set_velocity(ground, Vec3<double>(1, 0, 0), Vec3<double>::Zero());
    FAIL("a fixed body was given a velocity");
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    CHECK(what.find("fixed") != std::string::npos);
    CHECK(what.find("static") == std::string::npos);
  }
  CHECK(kinematic_body(Sphere{0.5}).type == BodyType::kinematic);
}

TEST_CASE("materials combine by the rule they name: the later rule wins, the default is sqrt and max",
          "[world][api][material]") {
  using M = Material<double>;
  const M a{.restitution = 0.2, .friction = 0.4};
  const M b{.restitution = 0.6, .friction = 0.9};
  // The library default: mu = sqrt(0.4 * 0.9) = 0.6, e = max(0.2, 0.6).
  CHECK(combine_friction(a, b) == Approx(0.6).epsilon(1e-15));
  CHECK(combine_restitution(a, b) == 0.6);
  struct Case {
    Combine rule;
    double mu, e;
  };
  for (const Case& c : {Case{Combine::average, 0.65, 0.4}, Case{Combine::geometric, 0.6, std::sqrt(0.12)},
                        Case{Combine::min, 0.4, 0.2}, Case{Combine::multiply, 0.36, 0.12}, Case{Combine::max, 0.9, 0.6}}) {
    M x = a;
    x.friction_combine = x.restitution_combine = c.rule;
    INFO("rule " << static_cast<int>(c.rule));
    // Named by one material, it applies; and symmetrically.
    CHECK(combine_friction(x, b) == Approx(c.mu).epsilon(1e-15));
    CHECK(combine_friction(b, x) == Approx(c.mu).epsilon(1e-15));
    CHECK(combine_restitution(x, b) == Approx(c.e).epsilon(1e-15));
    CHECK(combine_restitution(b, x) == Approx(c.e).epsilon(1e-15));
  }
  // Two rules: the later in Combine wins (average < geometric < min < multiply < max).
  M avg = a, mul = b;
  avg.friction_combine = Combine::average;
  mul.friction_combine = Combine::multiply;
  CHECK(combine_friction(avg, mul) == Approx(0.36).epsilon(1e-15));
  CHECK(combine_friction(mul, avg) == Approx(0.36).epsilon(1e-15));
  // The world uses them: a box on a frictionless floor whose rule is max slides with mu = 0.5.
  M floor{.restitution = 0, .friction = 0, .friction_combine = Combine::max};
  CollisionWorld<double> w;
  w.add_body(fixed_body(HalfSpace<double>{}).with(floor));
  const BodyId box = w.add_body(dynamic_body(Box{0.5, 0.5, 0.5}, TotalMass{1.0}).at({0, 0, 0.25}).moving({2, 0, 0}));
  for (int i = 0; i < 24; ++i) w.step(1.0 / 240);
  // Sliding deceleration mu g = 4.905 m/s^2 for 0.1 s: 2 - 0.4905.
  CHECK(w.velocity(box).x() == Approx(2 - 0.5 * 9.81 * 0.1).epsilon(1e-6));
  CHECK_THROWS_AS(w.set_material(box, M{.restitution = 0, .friction = 0.5, .friction_combine = Combine(42)}),
                  InvalidArgument);
}

TEST_CASE("cylinder_rim_points is a world setting", "[world][api]") {
  // A cylinder standing on its cap gets its rim polygon as contacts: 3 or 12 points.
  for (const int rim : {3, 12}) {
    WorldSettings<double> s;
    s.cylinder_rim_points = rim;
    CollisionWorld<double> w(s);
    w.add_body(fixed_body(HalfSpace<double>{}));
    w.add_body(dynamic_body(Cylinder{0.2, 0.1}, TotalMass{1.0}).at({0, 0, 0.05}));
    w.step(1.0 / 240);
    CHECK(w.diagnostics().touching_contacts == std::size_t(rim));
  }
  for (const int bad : {2, 33}) {
    WorldSettings<double> s;
    s.cylinder_rim_points = bad;
    CHECK_THROWS_AS(CollisionWorld<double>(s), InvalidArgument);
  }
}

TEST_CASE("an integrator is chosen without spelling the detector", "[world][api]") {
  // CollisionWorld<T, I>: RK4 is exact for the ballistic quadratic, as the default is.
  CollisionWorld<double, RungeKutta4> w;
  const BodyId ball = w.add_body(dynamic_body(Sphere{0.1}, TotalMass{1.0}).at({0, 0, 10}).moving({1, 0, 0}));
  for (int i = 0; i < 60; ++i) w.step(1.0 / 60);
  CHECK(w.state(ball).x_world.z() == Approx(10 - 0.5 * 9.81).epsilon(1e-13));
  CHECK(w.state(ball).x_world.x() == Approx(1.0).epsilon(1e-13));
}

TEST_CASE("state_hash is FNV-1a over x, R row-major, p, L in double, in id order", "[world][api]") {
  // FNV-1a 64 (offset basis 0xcbf29ce484222325, prime 0x100000001b3) computed here over the
  // same numbers listed by hand, as 8-byte little- or big-endian doubles alike (the bytes in
  // memory order, as the hash reads them).
  WorldSettings<double> s;
  s.gravity.setZero();
  World<double> w(s);
  const Mat3<double> R = so3_exp<double>(Vec3<double>(0.1, 0.2, 0.3));
  const BodyId box = w.add_body(dynamic_body(Box{1.0, 2.0, 3.0}, TotalMass{2.0}).at({1, 2, 3}).oriented(R).moving({0.5, 0, 0}));
  const BodyId ball = w.add_body(dynamic_body(Sphere{0.5}, TotalMass{1.0}).at({-1, 0, 0}).spinning_world({0, 0, 2}));
  std::vector<double> numbers;
  for (const BodyId id : {box, ball}) {
    const auto& st = w.state(id);
    for (int k = 0; k < 3; ++k) numbers.push_back(st.x_world[k]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) numbers.push_back(st.orientation(r, c));
    for (int k = 0; k < 3; ++k) numbers.push_back(st.p_world[k]);
    for (int k = 0; k < 3; ++k) numbers.push_back(st.L_world[k]);
  }
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const double x : numbers) {
    const auto bytes = std::bit_cast<std::array<unsigned char, 8>>(x);
    for (const unsigned char b : bytes) h = (h ^ b) * 0x100000001b3ull;
  }
  CHECK(state_hash(w) == h);
  CHECK(hex16(0x00ab0000000000ffull) == "00ab0000000000ff");
  CHECK(hex16(h).size() == 16);
  // One ulp in one component changes it.
  const std::uint64_t before = state_hash(w);
  const Vec3<double> x = w.state(ball).x_world;
  w.set_pose(ball, Vec3<double>(std::nextafter(x.x(), 1.0), x.y(), x.z()), Mat3<double>::Identity());
  CHECK(state_hash(w) != before);
}

TEST_CASE("collision filters: bodies whose groups and masks do not accept each other pass through",
          "[world][api][filter]") {
  // Group 2 does not collide with group 4: a ball in group 2 whose mask leaves out 4 falls
  // through a box in group 4 as if it were not there (free fall: z = 2 - g t^2 / 2 exactly),
  // and lands on the ground (group 1, which its mask has). A ball in group 1 stops on the box.
  CollisionWorld<double> w;
  w.add_body(fixed_body(HalfSpace<double>{}));
  w.add_body(fixed_body(Box{4.0, 4.0, 0.2}).at({0, 0, 1}).filtered({.group = 4, .mask = ~0u}));
  const BodyId ghost = w.add_body(dynamic_body(Sphere{0.1}, TotalMass{1.0}).at({-1, 0, 2}).filtered({.group = 2, .mask = 1u | 2u}));
  const BodyId solid = w.add_body(dynamic_body(Sphere{0.1}, TotalMass{1.0}).at({1, 0, 2}));
  for (int i = 0; i < 120; ++i) w.step(1.0 / 240);  // 0.5 s: both still above the box's top (1.1 m + r)
  CHECK(w.state(ghost).x_world.z() == Approx(2 - 0.5 * 9.81 * 0.25).epsilon(1e-12));
  for (int i = 0; i < 360; ++i) w.step(1.0 / 240);  // 2 s in all
  CHECK(w.state(solid).x_world.z() == Approx(1.2).margin(1e-5));  // on the box
  CHECK(w.state(ghost).x_world.z() == Approx(0.1).margin(1e-5));  // through it, on the ground
  CHECK(w.state(ghost).x_world.x() == Approx(-1.0).margin(1e-9));
}
