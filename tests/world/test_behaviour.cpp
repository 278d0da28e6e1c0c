// World behaviour with contacts: conservation in two-body collisions, energy in a closed box,
// determinism, sleeping, fixed and kinematic bodies, failure and rollback.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "scenes/scenes.hpp"

using namespace rigid;


TEMPLATE_TEST_CASE("two spheres: momentum conserved, v_rel+ = -e v_rel-, energy kept at e = 1", "[world][collision]",
                   float, double) {
  using T = TestType;
  for (const T e : {T(1), T(0.5), T(0)}) {
    WorldSettings<T> s;
    s.gravity.setZero();
    CollisionWorld<T> w(s);
    const Material<T> m{e, T(0)};
    // Masses 1 and 3, head-on along a tilted line so that the normal is not an axis.
    const Vec3<T> dir = Vec3<T>(T(1), T(0.3), T(-0.2)).normalized();
    const BodyId a = scenes::sphere(w, T(0.5), T(1), Vec3<T>(-T(1.2) * dir), m, Vec3<T>(T(2) * dir));
    const BodyId b = scenes::sphere(w, T(0.5), T(3), Vec3<T>(T(1.2) * dir), m, Vec3<T>(-T(1) * dir));
    const Vec3<T> p0 = w.state(a).p_world + w.state(b).p_world;
    const T ke0 = w.kinetic_energy();
    const T vrel0 = (w.velocity(a) - w.velocity(b)).dot(dir);
    for (int i = 0; i < 240; ++i) w.step(T(1) / T(240));
    const T tol = T(200) * std::numeric_limits<T>::epsilon();
    INFO("e = " << e);
    CHECK((w.state(a).p_world + w.state(b).p_world - p0).norm() < tol * T(5));
    // The normal is the line of centres: a -> b is -dir, so n (b to a) = -dir.
    const T vrel1 = (w.velocity(a) - w.velocity(b)).dot(dir);
    CHECK(std::abs(vrel1 + e * vrel0) < tol * T(10));
    if (e == T(1)) CHECK(std::abs(w.kinetic_energy() - ke0) < tol * T(10) * ke0);
    else CHECK(w.kinetic_energy() < ke0);
  }
}

TEST_CASE("a closed box of bouncing balls with e <= 1 never gains energy", "[world][energy]") {
  // Six static walls, 27 balls with pseudo-random velocities, gravity, friction. Free flight
  // under semi-implicit Euler loses exactly m g^2 h^2 / 2 a step, impulses with e <= 1 and
  // friction within the cone cannot add kinetic energy, and the position projection only
  // undoes penetration the step itself created. Bound: the initial energy plus round-off.
  for (const double e : {1.0, 0.5}) {
    CollisionWorld<double> w;
    const double L = 1.0;
    auto wall = [&](const Vec3<double>& n) {
      // {-n.r <= -L}: outside the box face
      w.add_body(fixed_body(HalfSpace<double>{Vec3<double>(-n), -L}).with({e, 0.3}));
    };
    for (int k = 0; k < 3; ++k) wall(Vec3<double>::Unit(k)), wall(Vec3<double>(-Vec3<double>::Unit(k)));
    std::uint64_t rng = 7;
    for (int i = 0; i < 27; ++i) {
      const Vec3<double> x(-0.6 + 0.6 * (i % 3), -0.6 + 0.6 * ((i / 3) % 3), -0.6 + 0.6 * (i / 9));
      const Vec3<double> v(3 * scenes::unit_noise(rng), 3 * scenes::unit_noise(rng), 3 * scenes::unit_noise(rng));
      scenes::sphere(w, 0.15, 1.0, x, Material<double>{e, 0.3}, v);
    }
    const double e0 = w.kinetic_energy() + w.potential_energy();
    double worst = -1e300;
    for (int i = 0; i < 1200; ++i) {
      w.step(1.0 / 240.0);
      worst = std::max(worst, w.diagnostics().total_energy() - e0);
    }
    INFO("e = " << e << ", largest excess over the initial energy " << worst);
    CHECK(worst <= 1e-9 * std::abs(e0));
    // Nothing left the box.
    for (const BodyId id : w.body_ids())
      if (id.index >= 6) CHECK(w.state(id).x_world.cwiseAbs().maxCoeff() < L);  // the balls, after the six walls
  }
}

TEST_CASE("determinism: the same scene twice gives bit-identical states", "[world][determinism]") {
  auto run = [] {
    CollisionWorld<double> w;
    scenes::pile(w, scenes::PileShape::box, 3);
    for (int i = 0; i < 200; ++i) w.step(1.0 / 240.0);
    return state_hash(w);
  };
  auto run_spheres = [] {
    CollisionWorld<double> w;
    scenes::pile(w, scenes::PileShape::sphere, 3);
    for (int i = 0; i < 200; ++i) w.step(1.0 / 240.0);
    return state_hash(w);
  };
  CHECK(run() == run());
  CHECK(run_spheres() == run_spheres());
}

TEST_CASE("sleeping: a resting box sleeps, is not integrated, wakes on a force or a hit", "[world][sleep]") {
  CollisionWorld<double> w;
  scenes::ground(w);
  const BodyId box = scenes::cube(w, 0.5, 1.0, Vec3<double>(0, 0, 0.25), Material<double>{0, 0.5});
  for (int i = 0; i < 60; ++i) w.step(1.0 / 60.0);  // 1 s > time_to_sleep
  REQUIRE(w.sleeping(box));
  const auto asleep = w.state(box);
  for (int i = 0; i < 30; ++i) w.step(1.0 / 60.0);
  CHECK(w.state(box) == asleep);  // not integrated
  CHECK(w.diagnostics().awake_bodies == 0);
  w.apply_force(box, Vec3<double>(100, 0, 0));
  CHECK_FALSE(w.sleeping(box));
  w.step(1.0 / 60.0);
  CHECK(w.velocity(box).x() > 0);
  // Asleep again, then a falling ball wakes it.
  for (int i = 0; i < 120; ++i) w.step(1.0 / 60.0);
  REQUIRE(w.sleeping(box));
  const BodyId ball = scenes::sphere(w, 0.1, 1.0, Vec3<double>(w.state(box).x_world.x(), 0, 1.0), Material<double>{0, 0.5});
  bool woke = false;
  for (int i = 0; i < 60 && !woke; ++i) {
    w.step(1.0 / 60.0);
    woke = !w.sleeping(box);
  }
  CHECK(woke);
  CHECK(w.state(ball).x_world.z() > 0.5);  // it landed on the box, not through it
}

TEST_CASE("fixed bodies are never integrated, kinematic bodies move at their set velocity", "[world][types]") {
  CollisionWorld<double> w;
  const BodyId ground = scenes::ground(w);
  BodyDesc<double> k;
  k.type = BodyType::kinematic;
  k.shape.emplace(Box<double>{2.0, 2.0, 0.2});
  k.position = Vec3<double>(0, 0, 0.5);
  k.velocity = Vec3<double>(0.5, 0, 0);
  const BodyId paddle = w.add_body(k);
  const BodyId box = scenes::cube(w, 0.2, 1.0, Vec3<double>(0, 0, 0.7), Material<double>{0, 0.8});
  const auto g0 = w.state(ground);
  for (int i = 0; i < 60; ++i) w.step(1.0 / 60.0);
  CHECK(w.state(ground) == g0);
  CHECK(w.state(paddle).x_world.x() == Approx(0.5).epsilon(1e-12));
  // The box rides on the paddle (friction 0.8 > the acceleration needed): it moves with it.
  CHECK(w.velocity(box).x() == Approx(0.5).epsilon(1e-6));
  CHECK(w.state(box).x_world.z() == Approx(0.7).margin(1e-4));
  CHECK_THROWS_AS(w.apply_force(ground, Vec3<double>::UnitX()), InvalidArgument);
}

TEST_CASE("a failed step with contacts restores every state", "[world][rollback]") {
  CollisionWorld<double> w;
  const auto ids = scenes::stack(w, 3);
  for (int i = 0; i < 10; ++i) w.step(1.0 / 60.0);
  const auto h0 = state_hash(w);
  w.apply_force(ids[1], Vec3<double>(0, 0, 1e308));
  CHECK_THROWS_AS(w.step(1e10), NumericalError);
  CHECK(state_hash(w) == h0);
  CHECK_THROWS_AS(w.step(-1.0), InvalidArgument);
  CHECK(state_hash(w) == h0);
}

TEST_CASE("world settings out of range are refused, naming the setting", "[world][bad-input]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto refused = [](const WorldSettings<double>& s, const std::string& name) {
    CHECK_THROWS_WITH(CollisionWorld<double>(s), Catch::Contains(name));
  };
  WorldSettings<double> s;
  s.solver.shock_mass_ratio = -1;
  refused(s, "shock_mass_ratio");
  s.solver.shock_mass_ratio = nan;
  refused(s, "shock_mass_ratio");
  s = {};
  s.solver.max_correction = nan;
  refused(s, "max_correction");
  s = {};
  s.solver.baumgarte = 1.5;
  refused(s, "baumgarte");
  s = {};
  s.speculative_distance = -0.1;
  refused(s, "speculative_distance");
  s = {};
  s.friction_anchor_distance = -1e-3;
  refused(s, "friction_anchor_distance");
  s.friction_anchor_distance = nan;
  refused(s, "friction_anchor_distance");
}

TEST_CASE("round bodies rolling at 5 m/s stay on the ground (contacts anchored on their core)", "[world][rolling]") {
  // A sphere, a capsule and a cylinder (r = 0.1 m, axes along x) rolling without slipping along
  // y at v = 5 m/s, w = -v / r about x, h = 1/60, starting 1 cm deep (as after a landing): a
  // step turns them by w h = 0.83 rad. Anchored on a material surface point, the position
  // pass would see that point lifted by r (1 - cos(w h)) = 3.3 cm, more than the depth, and
  // leave the sphere and the capsule 1 cm deep for good (measured); anchored on the centre or
  // axis they see the true separation. The cylinder's side contacts are rim points, which the
  // detection re-picks every step, so it never had the problem. Criterion: after 1 s the geometric penetration (the narrow phase's,
  // measure_contacts) within 1e-4 m, 50 times the slop (2e-6 m).
  const double r = 0.1, v = 5, h = 1.0 / 60.0;
  const Mat3<double> axis_x = so3_exp<double>(Vec3<double>(0, M_PI / 2, 0));  // body z to world x
  for (int kind = 0; kind < 3; ++kind) {
    WorldSettings<double> settings;
    settings.sleeping = false;
    CollisionWorld<double> w(settings);
    scenes::ground(w);
    BodyDesc<double> d;
    d.shape = kind == 0 ? Shape<double>{Sphere<double>(r)}
              : kind == 1 ? Shape<double>{Capsule<double>(r, 0.3)}
                          : Shape<double>{Cylinder<double>(r, 0.3)};
    d.mass = kind == 0 ? MassProperties<double>::solid_sphere(1, r)
             : kind == 1 ? MassProperties<double>::solid_capsule(1, r, 0.3)
                         : MassProperties<double>::solid_cylinder(1, r, 0.3);
    d.position = Vec3<double>(0, 0, r - 0.01);
    d.orientation = axis_x;
    d.velocity = Vec3<double>(0, v, 0);
    d.angular_velocity_world = Vec3<double>(-v / r, 0, 0);
    d.material = {0, 0.5};
    w.add_body(d);
    for (int i = 0; i < 60; ++i) w.step(h);
    CAPTURE(kind);
    CHECK(w.measure_contacts().max_penetration <= 1e-4);
  }
}

TEST_CASE("friction anchors go with a rolling contact and with a body moved by hand", "[world][friction]") {
  // A sphere (r = 0.1 m) rolling without slipping at 0.3 m/s, h = 1/60: its contact moves 5 mm
  // over both surfaces a step with no slip. An anchor kept at the first material points would
  // read that as slip and pull back (the anchor drops when the contact travels beyond
  // friction_anchor_distance). Rolling on flat ground keeps v and w exactly: measured
  // 0.3 m/s to 12 digits, x = v t to 1e-9 m.
  WorldSettings<double> settings;
  settings.sleeping = false;
  {
    CollisionWorld<double> w(settings);
    scenes::ground(w);
    const double r = 0.1, v = 0.3;
    BodyDesc<double> d;
    d.shape.emplace(Sphere<double>(r));
    d.mass = MassProperties<double>::solid_sphere(1, r);
    d.position = Vec3<double>(0, 0, r);
    d.velocity = Vec3<double>(v, 0, 0);
    d.angular_velocity_world = Vec3<double>(0, v / r, 0);
    d.material = {0, 0.5};
    const BodyId ball = w.add_body(d);
    for (int i = 0; i < 120; ++i) {
      w.step(1.0 / 60.0);
      REQUIRE(std::abs(w.velocity(ball).x() - v) <= 1e-9);
    }
    CHECK(std::abs(w.state(ball).x_world.x() - 2 * v) <= 1e-9);
  }
  // A box at rest, moved 0.5 mm sideways by set_pose (less than the 1 mm anchor distance): it
  // stays where it was put instead of being pulled back to its old anchor.
  CollisionWorld<double> w(settings);
  scenes::ground(w);
  const BodyId box = scenes::cube(w, 1.0, 1.0, Vec3<double>(0, 0, 0.5), Material<double>{0, 0.5});
  for (int i = 0; i < 30; ++i) w.step(1.0 / 60.0);
  w.set_pose(box, Vec3<double>(5e-4, 0, 0.5), Mat3<double>::Identity());
  for (int i = 0; i < 60; ++i) w.step(1.0 / 60.0);
  CHECK(std::abs(w.state(box).x_world.x() - 5e-4) <= 1e-9);
}

TEST_CASE("diagnostics: energy, momentum, contacts, penetration", "[world][diagnostics]") {
  WorldSettings<double> settings;
  settings.sleeping = false;  // a sleeping body's contact with the ground is not tested
  CollisionWorld<double> w(settings);
  const BodyId ball = scenes::bounce(w, 0.1, 1.0, 0.0);
  w.step(1.0 / 240.0);
  const auto& d = w.diagnostics();
  CHECK(d.contact_count == 0);
  CHECK(d.kinetic_energy == Approx(0.5 * std::pow(9.81 / 240.0, 2)));
  CHECK(d.potential_energy == Approx(9.81 * w.state(ball).x_world.z()));
  CHECK(d.linear_momentum.z() == Approx(-9.81 / 240.0));
  for (int i = 0; i < 400; ++i) w.step(1.0 / 240.0);
  CHECK(w.diagnostics().contact_count == 1);
  CHECK(w.diagnostics().max_penetration < 1e-5);
}

TEST_CASE("speculative contacts: a fast plastic sphere stops at the ground instead of inside it", "[world][speculative]") {
  // A sphere (r = 0.1 m) thrown down at 10 m/s onto a plastic ground at dt = 1/60 s travels
  // 17 cm a step. Without speculative contacts it is first seen inside the ground, up to one
  // step's travel deep (v h + g h^2 = 0.17 m); with them the contact appears a step early with
  // its gap s and limits the approach to s / h, so the sphere arrives exactly at the surface:
  // the deepest penetration is round-off (1e-9 m allows for it), and before that step the
  // flight is untouched (the velocity follows v0 + g t exactly in semi-implicit Euler).
  // Exact impact times are off (the fast settings): with them the sphere would meet the ground
  // at its impact time either way, and the control case would show nothing.
  auto run = [](bool speculative, double& deepest, double& last_free_error) {
    WorldSettings<double> s = WorldSettings<double>::fast();
    s.speculative_contacts = speculative;
    CollisionWorld<double> w(s);
    scenes::ground(w, 0.0, 0.0);
    const BodyId ball = scenes::sphere(w, 0.1, 1.0, Vec3<double>(0, 0, 1.0), Material<double>{0.0, 0.0},
                                       Vec3<double>(0, 0, -10.0));
    deepest = 0;
    last_free_error = 0;
    const double h = 1.0 / 60.0;
    bool touched = false;
    for (int i = 0; i < 30; ++i) {
      w.step(h);
      deepest = std::max(deepest, 0.1 - w.state(ball).x_world.z());
      touched = touched || !w.contacts().empty();
      if (!touched) last_free_error = std::max(last_free_error, std::abs(w.velocity(ball).z() - (-10.0 - 9.81 * w.time())));
    }
    // At rest on the ground, within the position pass's slop.
    CHECK(std::abs(w.state(ball).x_world.z() - 0.1) <= s.solver.linear_slop + 1e-9);
  };
  double with = 0, without = 0, free_with = 0, free_without = 0;
  run(true, with, free_with);
  run(false, without, free_without);
  CHECK(with <= 1e-9);
  CHECK(without > 0.05);  // the failure speculative contacts remove: centimetres deep
  CHECK(free_with <= 1e-12);
  CHECK(free_without <= 1e-12);
}
