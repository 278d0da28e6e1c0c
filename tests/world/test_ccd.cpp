// Continuous collision between moving bodies (WorldSettings::continuous_collision): impacts of
// swept bodies with other moving bodies at their exact times, against closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "scenes/scenes.hpp"

using namespace rigid;

namespace {

constexpr double dt = 1.0 / 60.0;

// The first impact of bodies a and b the world recorded, if any.
template <typename W>
std::optional<Impact<double>> impact_between(const W& w, BodyId a, BodyId b) {
  for (const auto& im : w.impacts())
    if ((im.body == a && im.other == b) || (im.body == b && im.other == a)) return im;
  return std::nullopt;
}

struct ShotOutcome {
  std::optional<double> impact_time;
  bool passed = false;                 // the sphere's centre got past the plate's far face
  double deepest = 0;                  // m, over the step ends: sphere radius minus its distance to the plate
  Vec3<double> momentum_before, momentum_after;
  double closing_before = 0, closing_after = 0;  // relative velocity along x (sphere minus plate)
};

// The shoot scene (scenes::shoot: gap 1 m, radius 5 mm), stepped for 6 steps at 1/60 s.
ShotOutcome shoot(double speed, double target_speed, double restitution, const WorldSettings<double>& settings = {}) {
  CollisionWorld<double> w(settings);
  const auto bodies = scenes::shoot(w, speed, target_speed, 0.005, 1.0, restitution);
  const BodyId bullet = bodies.bullet, plate = bodies.plate;  // named, not bound: the lambda below captures them
  const double half_thickness = 0.005;
  ShotOutcome out;
  const auto momentum = [&] {
    return Vec3<double>(w.state(bullet).p_world + w.state(plate).p_world);
  };
  out.momentum_before = momentum();
  out.closing_before = w.velocity(bullet).x() - w.velocity(plate).x();
  for (int i = 0; i < 6; ++i) {
    w.step(dt);
    if (!out.impact_time)
      if (const auto im = impact_between(w, bullet, plate)) out.impact_time = im->time;
    const double x_rel = w.state(bullet).x_world.x() - w.state(plate).x_world.x();
    if (x_rel > half_thickness) out.passed = true;
    out.deepest = std::max(out.deepest, 0.005 - (-x_rel - half_thickness));
  }
  out.momentum_after = momentum();
  out.closing_after = w.velocity(bullet).x() - w.velocity(plate).x();
  return out;
}

}  // namespace

TEST_CASE("a 1 cm sphere at up to 1000 m/s hits a thin plate moving towards it at its exact time", "[world][ccd]") {
  // The sphere's surface is 1 m from the plate and they close at V + U, so they meet at
  // t = 1 / (V + U) (both fall alike: the relative motion is a straight line).
  for (const double speed : {100.0, 500.0, 1000.0}) {
    for (const double e : {0.0, 0.5}) {
      CAPTURE(speed, e);
      const ShotOutcome shot = shoot(speed, 20.0, e);
      CHECK_FALSE(shot.passed);
      REQUIRE(shot.impact_time);
      CHECK(*shot.impact_time == Approx(1.0 / (speed + 20.0)).epsilon(1e-12));
      // The bound is 1 mm; the impact is resolved touching (to the 1e-6 m tolerance).
      CHECK(shot.deepest < 2e-6);
    }
  }
}

TEST_CASE("an impact between two moving bodies conserves momentum and returns -e times the approach", "[world][ccd]") {
  // Newton's law of restitution for a head-on impact of two free bodies: the relative velocity
  // along the normal leaves at -e times its approach; the total momentum is unchanged (no
  // external impulse: gravity acts alike on both over the same steps and is added back).
  for (const double e : {0.0, 0.3, 1.0}) {
    CAPTURE(e);
    const ShotOutcome shot = shoot(500.0, 20.0, e);
    REQUIRE(shot.impact_time);
    // Gravity adds m g t to each body's momentum; along x it adds nothing.
    CHECK(shot.momentum_after.x() == Approx(shot.momentum_before.x()).epsilon(1e-12));
    // Plastic: they move together after (closing 0); elastic: -e times 520 m/s. A plastic pair
    // stays in contact and the solver holds it at 0.
    CHECK(shot.closing_after == Approx(-e * shot.closing_before).margin(1e-9 * shot.closing_before));
  }
}

TEST_CASE("two equal spheres in a head-on elastic impact exchange their velocities", "[world][ccd]") {
  // Equal masses, e = 1, along the line of centres: v1' = v2, v2' = v1 (the textbook result).
  // 300 m/s against -200 m/s at dt = 1/60: each moves further in a step than its size.
  WorldSettings<double> settings;
  settings.gravity.setZero();
  CollisionWorld<double> w(settings);
  const Material<double> m{1.0, 0.0};
  const BodyId a = scenes::sphere(w, 0.01, 0.1, Vec3<double>(0, 0, 0), m, Vec3<double>(300, 0, 0));
  const BodyId b = scenes::sphere(w, 0.01, 0.1, Vec3<double>(3, 0, 0), m, Vec3<double>(-200, 0, 0));
  w.step(dt);
  const auto im = impact_between(w, a, b);
  REQUIRE(im);
  // The surfaces are 2.98 m apart and close at 500 m/s.
  CHECK(im->time == Approx(2.98 / 500.0).epsilon(1e-12));
  CHECK(w.velocity(a).x() == Approx(-200.0).epsilon(1e-12));
  CHECK(w.velocity(b).x() == Approx(300.0).epsilon(1e-12));
  // After the impact each moves on at its new velocity for the rest of the step.
  const double rest = dt - im->time;
  CHECK(w.state(a).x_world.x() == Approx(300.0 * im->time - 200.0 * rest).epsilon(1e-12));
  CHECK(w.state(b).x_world.x() == Approx(3.0 - 200.0 * im->time + 300.0 * rest).epsilon(1e-12));
}

TEST_CASE("without continuous collision the fast sphere passes through the moving plate", "[world][ccd]") {
  // The reason the sweep exists: one step carries the sphere 8 m, far past a 1 cm plate.
  WorldSettings<double> settings;
  settings.continuous_collision = false;
  settings.speculative_contacts = false;
  settings.exact_toi = false;
  const ShotOutcome shot = shoot(500.0, 20.0, 0.5, settings);
  CHECK(shot.passed);
  CHECK_FALSE(shot.impact_time);
}

TEST_CASE("a bullet wakes the sleeping box it hits and pushes it", "[world][ccd]") {
  // A 10 g sphere at 400 m/s into a 1 kg box asleep on the ground, plastic: the box takes the
  // momentum 0.01 * 400 = 4 N s (less what the ground's friction takes in the same step).
  CollisionWorld<double> w;
  scenes::ground(w, 0.0);
  const BodyId box = scenes::cube(w, 0.2, 1.0, Vec3<double>(0, 0, 0.1), Material<double>{0.0, 0.0});
  for (int i = 0; i < 200 && !w.sleeping(box); ++i) w.step(dt);
  REQUIRE(w.sleeping(box));
  const BodyId bullet = scenes::sphere(w, 0.005, 0.01, Vec3<double>(-3, 0, 0.1), Material<double>{0.0, 0.0},
                                       Vec3<double>(400, 0, 0));
  w.step(dt);
  REQUIRE(impact_between(w, bullet, box));
  CHECK_FALSE(w.sleeping(box));
  // Frictionless ground: the pair conserves its momentum along x, and a plastic impact leaves
  // them moving together at 4 / 1.01 m/s. Not exactly: the bullet is in the solver this step
  // (a speculative contact with the ground), whose step drops it g h^2 = 2.7 mm, so it strikes
  // that far below the box's centre and part of the impulse spins the box: (r_z^2 / I) / (1 / m)
  // = 0.0027^2 / (0.2^2 / 6) = 1e-3 of it at most.
  CHECK(0.01 * w.velocity(bullet).x() + 1.0 * w.velocity(box).x() == Approx(4.0).epsilon(1e-12));
  CHECK(w.velocity(box).x() == Approx(4.0 / 1.01).epsilon(1e-3));
  CHECK(w.state(bullet).x_world.x() < w.state(box).x_world.x() - 0.1);
}

TEST_CASE("a slow scene sweeps nothing and a bullet flag sweeps a slow body", "[world][ccd]") {
  // A sphere falling 1 m onto another moves 4.4 mm a step at 1/240 s at impact: under half its
  // 0.1 m radius, so no sweep, no recorded impact (the contact solver has it). Flagged as a
  // bullet, the same sphere is swept, and its impact is recorded at the ballistic time:
  // free fall through 1 m takes sqrt(2 / 9.81) s, at sqrt(2 9.81) m/s. The advancement stops
  // within its 1e-6 m distance tolerance of the contact: at most 1e-6 / 4.43 = 2.3e-7 s early.
  for (const bool bullet : {false, true}) {
    CAPTURE(bullet);
    CollisionWorld<double> w;
    auto desc = dynamic_body(Sphere<double>{0.1}, TotalMass<double>{1.0}).at(Vec3<double>(0, 0, 1.2));
    desc.bullet = bullet;
    desc.material = Material<double>{0.5, 0.0};
    const BodyId top = w.add_body(desc);
    const BodyId low = w.add_body(BodyDesc<double>{.type = BodyType::kinematic,
                                                   .shape = Shape<double>{Sphere<double>{0.1}},
                                                   .material = Material<double>{0.5, 0.0}});
    std::optional<Impact<double>> im;
    for (int i = 0; i < 240 && !im; ++i) {
      w.step(1.0 / 240.0);
      im = impact_between(w, top, low);
    }
    if (!bullet) {
      CHECK_FALSE(im);
    } else {
      REQUIRE(im);
      CHECK(im->time == Approx(std::sqrt(2.0 / 9.81)).margin(2.5e-7));
      CHECK(im->normal_speed == Approx(std::sqrt(2.0 * 9.81)).margin(9.81 * 2.5e-7));
    }
  }
}

TEST_CASE("a negative continuous fraction is refused, naming the setting", "[world][ccd]") {
  WorldSettings<double> settings;
  settings.continuous_fraction = -0.5;
  CHECK_THROWS_WITH(CollisionWorld<double>(settings), Catch::Matchers::Contains("continuous_fraction"));
}
