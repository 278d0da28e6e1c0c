// The World's body store: ids that know when they are stale, bodies removed and added between
// steps, and sleeping islands that wake as a whole.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "scenes/scenes.hpp"

using namespace rigid;
using Catch::Matchers::Contains;

namespace {

// Steps until every dynamic body sleeps (at most `limit` steps); returns the steps taken.
template <typename W>
int settle(W& w, double h, int limit) {
  for (int i = 0; i < limit; ++i) {
    w.step(h);
    if (w.diagnostics().awake_bodies == 0) return i + 1;
  }
  return limit;
}

}  // namespace

TEST_CASE("a removed body's id is stale: refused everywhere, even once its slot holds a new body", "[world][bodies]") {
  CollisionWorld<double> w;
  const BodyId a = scenes::sphere(w, 0.1, 1.0, Vec3<double>(0, 0, 1), Material<double>{});
  const BodyId b = scenes::sphere(w, 0.1, 1.0, Vec3<double>(1, 0, 1), Material<double>{});
  const BodyId c = scenes::sphere(w, 0.1, 1.0, Vec3<double>(2, 0, 1), Material<double>{});
  CHECK(w.body_count() == 3);
  w.remove_body(b);
  CHECK(w.body_count() == 2);
  CHECK_FALSE(w.contains(b));
  CHECK(w.body_ids() == std::vector<BodyId>{a, c});
  CHECK_THROWS_WITH(w.state(b), Contains("stale"));
  CHECK_THROWS_AS(w.apply_force(b, Vec3<double>::UnitX()), InvalidArgument);
  CHECK_THROWS_AS(w.set_pose(b, Vec3<double>::Zero(), Mat3<double>::Identity()), InvalidArgument);
  CHECK_THROWS_AS(w.set_velocity(b, Vec3<double>::Zero(), Vec3<double>::Zero()), InvalidArgument);
  CHECK_THROWS_AS(w.wake(b), InvalidArgument);
  CHECK_THROWS_AS(w.remove_body(b), InvalidArgument);
  // The next body takes the freed slot with the next generation; the old id still refers to
  // nothing, never to the new body's data.
  const BodyId d = scenes::sphere(w, 0.2, 3.0, Vec3<double>(5, 0, 1), Material<double>{});
  CHECK(d.index == b.index);
  CHECK(d.generation == b.generation + 1);
  CHECK(w.contains(d));
  CHECK_FALSE(w.contains(b));
  CHECK_THROWS_WITH(w.state(b), Contains("stale") && Contains("now holds"));
  CHECK(w.state(d).x_world == Vec3<double>(5, 0, 1));
  CHECK(w.mass_properties(d).mass() == 3.0);
  CHECK(w.id(d.index) == d);
  CHECK(w.body_ids() == std::vector<BodyId>{a, d, c});  // slot order
  // An id that never existed.
  CHECK_THROWS_WITH(w.state(BodyId{17, 0}), Contains("unknown body id 17"));
  CHECK_THROWS_AS(w.state(BodyId{}), InvalidArgument);
}

TEST_CASE("a refused removal changes nothing", "[world][bodies]") {
  CollisionWorld<double> w;
  scenes::ground(w);
  const BodyId ball = scenes::sphere(w, 0.1, 1.0, Vec3<double>(0, 0, 0.5), Material<double>{});
  for (int i = 0; i < 10; ++i) w.step(1.0 / 240);
  const std::uint64_t before = state_hash(w);
  CHECK_THROWS_AS(w.remove_body(BodyId{ball.index, ball.generation + 1}), InvalidArgument);
  CHECK_THROWS_AS(w.remove_body(BodyId{99, 0}), InvalidArgument);
  CHECK(state_hash(w) == before);
  CHECK(w.body_count() == 2);
}

TEST_CASE("removing the support wakes what rested on it, which falls to the ground", "[world][bodies]") {
  // Two unit cubes stacked on the ground fall asleep as one island; removing the lower one
  // wakes the upper one, which falls 1 m and comes to rest on the ground, its centre at 0.5 m
  // (within the speculative contacts' micrometres).
  CollisionWorld<double> w;
  const std::vector<BodyId> stack = scenes::stack(w, 2);  // with the ground
  const double h = 1.0 / 60;
  REQUIRE(settle(w, h, 600) < 600);
  CHECK(w.sleeping(stack[0]));
  CHECK(w.sleeping(stack[1]));
  const double z_top = w.state(stack[1]).x_world.z();
  CHECK(z_top == Approx(1.5).margin(1e-4));
  w.remove_body(stack[0]);
  CHECK_FALSE(w.sleeping(stack[1]));
  CHECK(w.body_count() == 2);
  for (int i = 0; i < 240; ++i) w.step(h);
  CHECK(w.state(stack[1]).x_world.z() == Approx(0.5).margin(1e-4));
  // Nothing of the removed body is left in the contacts.
  for (const auto& c : w.contacts()) {
    CHECK(c.body_a != stack[0].index);
    CHECK(c.body_b != stack[0].index);
  }
}

TEST_CASE("a sleeping stack pushed at the top wakes entirely in the same step", "[world][bodies]") {
  CollisionWorld<double> w;
  const std::vector<BodyId> stack = scenes::stack(w, 5);  // with the ground
  const double h = 1.0 / 60;
  REQUIRE(settle(w, h, 900) < 900);
  for (const BodyId id : stack) CHECK(w.sleeping(id));
  w.apply_force(stack.back(), Vec3<double>(1, 0, 0));
  for (const BodyId id : stack) CHECK_FALSE(w.sleeping(id));  // the whole island at once
  w.step(h);
  CHECK(w.diagnostics().awake_bodies == 5);
  // Woken with its supports: no box sank or moved up by more than the solver's slop in that step.
  for (std::size_t k = 0; k < stack.size(); ++k)
    CHECK(w.state(stack[k]).x_world.z() == Approx(0.5 + double(k)).margin(1e-4));
}

TEST_CASE("a falling body that touches a sleeping island wakes it with its ground contacts", "[world][bodies]") {
  // A cube asleep on the ground is hit from above by a ball. In the step it wakes, the cube
  // is solved against the ground too (its contacts are found in that same step), so it does
  // not fall into the ground for a step (g h^2 = 2.7 mm at 1/60 s).
  CollisionWorld<double> w;
  scenes::ground(w);
  const BodyId cube = scenes::cube(w, 1.0, 1.0, Vec3<double>(0, 0, 0.5), Material<double>{});
  const double h = 1.0 / 60;
  REQUIRE(settle(w, h, 600) < 600);
  const BodyId ball = scenes::sphere(w, 0.2, 0.5, Vec3<double>(0, 0, 1.25), Material<double>{});
  w.set_velocity(ball, Vec3<double>(0, 0, -1), Vec3<double>::Zero());
  double lowest = w.state(cube).x_world.z();
  bool woke = false;
  for (int i = 0; i < 30; ++i) {
    w.step(h);
    woke = woke || !w.sleeping(cube);
    lowest = std::min(lowest, w.state(cube).x_world.z());
  }
  CHECK(woke);
  CHECK(lowest > 0.5 - 1e-4);
}

TEST_CASE("a world asleep does not change from step to step", "[world][bodies]") {
  CollisionWorld<double> w;
  scenes::pile(w, scenes::PileShape::box, 2);  // 8 boxes, with the ground
  REQUIRE(settle(w, 1.0 / 240, 4800) < 4800);
  const std::uint64_t before = state_hash(w);
  const double energy = w.diagnostics().total_energy();
  for (int i = 0; i < 100; ++i) w.step(1.0 / 240);
  CHECK(state_hash(w) == before);
  CHECK(w.diagnostics().awake_bodies == 0);
  CHECK(w.diagnostics().total_energy() == energy);
  CHECK(w.potential_energy() == Approx(energy).epsilon(1e-12));
}

TEST_CASE("a failed step puts back to sleep the island it woke", "[world][bodies]") {
  // A ball placed against a sleeping cube wakes it in stage 1; a load that makes the step's
  // result non-finite then fails the step, which must leave the cube asleep where it was.
  CollisionWorld<double> w;
  scenes::ground(w);
  const BodyId cube = scenes::cube(w, 1.0, 1.0, Vec3<double>(0, 0, 0.5), Material<double>{});
  REQUIRE(settle(w, 1.0 / 60, 600) < 600);
  const BodyId ball = scenes::sphere(w, 0.2, 1.0, Vec3<double>(0.7, 0, 0.5), Material<double>{});
  w.set_velocity(ball, Vec3<double>(-1, 0, 0), Vec3<double>::Zero());
  const auto cube_before = w.state(cube);
  const auto ball_before = w.state(ball);
  w.apply_force(ball, Vec3<double>(0, 0, 1e308));
  CHECK_THROWS_AS(w.step(1e10), NumericalError);
  CHECK(w.sleeping(cube));
  CHECK(w.state(cube) == cube_before);
  CHECK(w.state(ball) == ball_before);
  // The loads stay pending after a failed step (as documented): without the ball, the world
  // steps on, the cube still asleep.
  w.remove_body(ball);
  w.step(1.0 / 60);
  CHECK(w.sleeping(cube));
  CHECK(w.state(cube) == cube_before);
}

TEST_CASE("bodies removed and added while others move keep contacts consistent", "[world][bodies]") {
  // A pile of 8 boxes; every 20 steps one box is removed and a new one dropped in its slot.
  // The world must keep stepping with every contact naming live bodies, no penetration
  // beyond a millimetre, and end at rest (boxes sleep; spheres, which do not roll to rest on
  // a pile, would not).
  CollisionWorld<double> w;
  std::vector<BodyId> ids = scenes::pile(w, scenes::PileShape::box, 2);  // with the ground
  const double h = 1.0 / 60;
  for (int round = 0; round < 4; ++round) {
    for (int i = 0; i < 20; ++i) w.step(h);
    const BodyId gone = ids[std::size_t(round * 2)];
    w.remove_body(gone);
    const BodyId added = scenes::cube(w, 0.2, 1.0, Vec3<double>(0.05 * round, 0, 3), Material<double>{});
    CHECK(added.index == gone.index);
    ids[std::size_t(round * 2)] = added;
    for (const auto& c : w.contacts()) {
      CHECK(w.contains(w.id(c.body_a)));
      CHECK(w.contains(w.id(c.body_b)));
    }
  }
  settle(w, h, 1200);
  CHECK(w.diagnostics().awake_bodies == 0);
  CHECK(w.measure_max_penetration() < 1e-3);
}
