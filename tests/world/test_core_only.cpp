// A world without collision needs rigid::core alone: this program links nothing else, and
// the check below fails the build if a world header pulled in FCL.
#include <catch2/catch.hpp>

#include <cmath>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/world/all.hpp"

#if defined(FCL_FCL_H_) || defined(FCL_CONFIG_H_)
#error "a collision-free world included FCL headers"
#endif

using namespace rigid;

TEMPLATE_TEST_CASE("free bodies in a collision-free world follow the projectile solution", "[world][core]", float,
                   double, long double) {
  using T = TestType;
  // The default integrator (exact free flight between half kicks of gravity) integrates the
  // quadratic x0 + v0 t + g t^2 / 2 exactly, and the spin about a principal axis too; the
  // tolerance is round-off over 100 steps, relative to the 50 m travelled. World<T> is the
  // suite's shared instance (tests/support/worlds.hpp): another integrator would instantiate
  // the whole step again in this file for each scalar.
  World<T> world;
  BodyDesc<T> d;
  d.mass = MassProperties<T>::solid_box(T(2), Vec3<T>(T(1), T(2), T(3)));
  d.position = Vec3<T>(T(1), T(2), T(3));
  d.velocity = Vec3<T>(T(3), T(-1), T(10));
  d.angular_velocity_world = Vec3<T>(T(0), T(0), T(1));
  d.shape.emplace(Box<T>{T(1), T(2), T(3)});  // stored, never tested (no detector)
  const BodyId id = world.add_body(d);
  BodyDesc<T> s;
  s.type = BodyType::fixed;
  const BodyId fixed = world.add_body(s);
  const auto fixed_state = world.state(fixed);
  const T h = T(0.01);
  for (int i = 0; i < 100; ++i) world.step(h);
  const T t = world.time();
  const Vec3<T> g(T(0), T(0), T(-9.81));
  const Vec3<T> expected = d.position + d.velocity * t + T(0.5) * g * t * t;
  const T tol = T(200) * std::numeric_limits<T>::epsilon() * T(50);
  CHECK((world.state(id).x_world - expected).norm() < tol);
  CHECK(world.diagnostics().contact_count == 0);
  CHECK(world.state(fixed) == fixed_state);  // static: never integrated
  // Free flight under gravity conserves E = T + V, the flight being exact for the quadratic.
  const T e0 = T(0.5) * T(2) * d.velocity.squaredNorm() - T(2) * g.dot(d.position) +
               T(0.5) * d.angular_velocity_world.dot(d.mass->I_body() * d.angular_velocity_world);
  CHECK(std::abs(world.diagnostics().total_energy() - e0) < T(1e-3) * e0 + tol * e0);
}

TEST_CASE("a collision-free world rejects bad input before changing anything", "[world][core]") {
  World<double> world;
  BodyDesc<double> d;
  d.mass = MassProperties<double>::solid_sphere(1.0, 0.5);
  const BodyId id = world.add_body(d);
  const auto before = world.state(id);
  CHECK_THROWS_AS(world.step(0.0), InvalidArgument);
  CHECK_THROWS_AS(world.step(-1.0), InvalidArgument);
  CHECK_THROWS_AS(world.step(std::nan("")), InvalidArgument);
  CHECK_THROWS_AS(world.apply_force(BodyId{id.index + 7, 0}, Vec3<double>::UnitX()), InvalidArgument);
  CHECK_THROWS_AS(world.apply_force(id, Vec3<double>(std::nan(""), 0, 0)), InvalidArgument);
  CHECK_THROWS_AS(world.state(BodyId{42, 0}), InvalidArgument);
  CHECK_THROWS_AS(world.state(BodyId{}), InvalidArgument);  // no body
  BodyDesc<double> no_mass;
  CHECK_THROWS_AS(world.add_body(no_mass), InvalidArgument);
  CHECK(world.state(id) == before);
  CHECK(world.time() == 0.0);
}

TEST_CASE("a step that overflows throws, names the body and leaves the world as it was", "[world][core]") {
  World<double> world;
  BodyDesc<double> d;
  d.mass = MassProperties<double>::solid_sphere(1.0, 0.5);
  const BodyId first = world.add_body(d);
  const BodyId id = world.add_body(d);
  world.step(0.01);
  const auto s0 = world.state(first), s1 = world.state(id);
  const double t0 = world.time();
  world.apply_force(id, Vec3<double>(1e308, 0, 0));
  try {
    world.step(1e10);  // v = 1e318: not finite
    FAIL("no exception");
  } catch (const NumericalError& e) {
    CHECK(std::string(e.what()).find("body 1") != std::string::npos);
  }
  CHECK(world.state(first) == s0);
  CHECK(world.state(id) == s1);
  CHECK(world.time() == t0);
}
