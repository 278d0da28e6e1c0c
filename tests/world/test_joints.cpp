// Joints (rigid/joints/, stages/solve_joints.hpp): pendulums against the closed-form period,
// the RATTLE step's order, a chain against its constraints, limits, motors, springs, welds,
// reactions, sleeping, removal, the collision filter between jointed bodies and bad input.

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <optional>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/math/elliptic.hpp"
#include "rigid/world/collision_world.hpp"
#include "rigid/world/world.hpp"
#include "run_size.hpp"
#include "scenes/joints.hpp"

using namespace rigid;

namespace {

constexpr double pi = std::numbers::pi;

template <typename T>
WorldSettings<T> awake_settings() {
  WorldSettings<T> s;
  s.sleeping = false;
  return s;
}

// The exact period of scenes::pendulum (bob radius 1 cm): a physical pendulum for the hinge and
// the ball joint, a simple one for the distance joint (scenes/joints.hpp).
template <typename T>
T exact_period(scenes::PendulumJoint kind, T L, T amplitude) {
  const T r = T(0.01);
  const T inertia_over_mass = L * L + (kind == scenes::PendulumJoint::distance ? T(0) : T(0.4) * r * r);
  return scenes::pendulum_period(inertia_over_mass, L, T(9.81), amplitude, [](T m, T mc) { return elliptic_K(m, mc); });
}

template <typename T>
scenes::PendulumRun<T> swing(scenes::PendulumJoint kind, T amplitude_deg, T h, T time) {
  World<T> world(awake_settings<T>());
  const auto p = scenes::pendulum(world, kind, T(1), amplitude_deg * T(pi) / T(180));
  return scenes::measure_pendulum(world, p, T(1), h, time, [](const World<T>&) {});
}

// The mean period of z(t) = the ball's height above -1 m, from its upward zero crossings over
// `steps` steps of h (each crossing interpolated linearly within its step); 0 with fewer than 3.
double upward_period(World<double>& world, BodyId ball, double h, int steps) {
  double prev = world.state(ball).x_world.z() + 1, first = -1, last = -1;
  int ups = 0;
  for (int i = 0; i < steps; ++i) {
    const double t = world.time();
    world.step(h);
    const double z = world.state(ball).x_world.z() + 1;
    if (prev < 0 && z >= 0) {
      const double tc = t + h * (-prev) / (z - prev);
      if (first < 0) first = tc;
      last = tc, ++ups;
    }
    prev = z;
  }
  return ups >= 3 ? (last - first) / (ups - 1) : 0.0;
}

}  // namespace

// The targets (L = 1 m, h = 1/240, 100 s): period within 1e-4 of the closed form at 90
// and 170 degrees, energy within 1e-3, the joint within 1e-6 m. Measured (release): period
// -2.4e-5 / -2.0e-5, energy 6.4e-5 / 8.5e-5, joint 1.0e-12 m. The unoptimised build swings 10 s.
TEST_CASE("a pendulum keeps the closed-form period, its energy and its joint, for each joint type") {
  const double time = testing::scaled(100.0, 10.0);
  for (const auto kind : {scenes::PendulumJoint::hinge, scenes::PendulumJoint::ball, scenes::PendulumJoint::distance})
    for (const double amplitude : {90.0, 170.0}) {
      CAPTURE(int(kind), amplitude, time);
      const auto run = swing(kind, amplitude, 1.0 / 240, time);
      const double exact = exact_period(kind, 1.0, amplitude * pi / 180);
      REQUIRE(run.periods >= 1);
      CHECK(std::abs(run.period / exact - 1) <= 1e-4);
      CHECK(run.energy_drift <= 1e-3);
      CHECK(run.joint_error <= 1e-6);
      CHECK(run.joint_angle_error <= 1e-6);
    }
}

// RATTLE is second order: halving h quarters the period error (ratio 4 within 25 %). At steps
// of 1/120 and 1/240 no substeps are taken (the bob turns at most 0.037 rad a step).
TEST_CASE("the pendulum's period error falls as h^2") {
  const double time = testing::scaled(30.0, 6.0), exact = exact_period(scenes::PendulumJoint::hinge, 1.0, pi / 2);
  const double coarse = swing(scenes::PendulumJoint::hinge, 90.0, 1.0 / 120, time).period / exact - 1;
  const double fine = swing(scenes::PendulumJoint::hinge, 90.0, 1.0 / 240, time).period / exact - 1;
  CAPTURE(coarse, fine);
  CHECK(coarse / fine == Approx(4.0).epsilon(0.25));
}

TEMPLATE_TEST_CASE("a hinge pendulum holds its joint in every scalar", "", float, double, long double) {
  using T = TestType;
  const auto run = swing<T>(scenes::PendulumJoint::hinge, T(60), T(1) / T(240), T(3));
  // The projection stops at joint_tolerance: 1e-12 m, or 64 ulp of 1 for float (7.6e-6).
  const T tol = std::max(T(1e-12), T(64) * std::numeric_limits<T>::epsilon());
  CHECK(run.joint_error <= 4 * tol);
  CHECK(run.energy_drift <= T(1e-3));
}

// 20 links of 0.1 m at h = 1/60 for 10 s: the targets, joints within 1e-4 m, and
// within 1e-3 m with a 10 kg sphere at the end (mass ratio 100:1). Measured 1e-12 m for both
// (the tip turns up to 2 rad a step: the RATTLE islands take substeps of 0.05 rad).
TEST_CASE("a hanging chain of 20 hinged links keeps its joints, with and without a heavy end") {
  const int steps = testing::scaled(600, 20);
  for (const double end_mass : {0.0, 10.0}) {
    World<double> world(awake_settings<double>());
    scenes::chain(world, 20, 0.1, end_mass);
    double worst = 0;
    for (int i = 0; i < steps; ++i) {
      world.step(1.0 / 60);
      worst = std::max(worst, world.diagnostics().max_joint_error);
    }
    CAPTURE(end_mass, steps);
    CHECK(worst <= (end_mass > 0 ? 1e-3 : 1e-4));
    CHECK(world.diagnostics().joints == (end_mass > 0 ? 21u : 20u));
  }
}

// The heavy-ended chain at h = 1/240: the substeps chosen from the turn rates at a step's
// start were too few at 0.44 s, where the end mass whips the tip faster within the step, and
// the projection fell back after SHAKE stopped converging (9e-4 m left, the energy off by 17 %
// by the end). Such a step is now taken again in twice the substeps. Before any contact (the
// links first touch after 0.5 s) the chain is conservative: the energy error of a second-order
// symplectic step stays at O(h^2): measured 2e-4 of m g n L here.
TEST_CASE("a chain whose tip whips within a step still holds its joints and its energy") {
  World<double> world(awake_settings<double>());
  scenes::chain(world, 20, 0.1, 10.0);
  const auto energy = [&] { return world.kinetic_energy() + world.potential_energy(); };
  const double E0 = energy(), scale = 10.0 * 9.81 * 2.0;  // the end mass's fall to the bottom, m g n L
  double worst = 0, drift = 0;
  for (int i = 0; i < 120; ++i) {
    world.step(1.0 / 240);
    REQUIRE(world.diagnostics().contact_count == 0);
    worst = std::max(worst, world.diagnostics().max_joint_error);
    drift = std::max(drift, std::abs(energy() - E0) / scale);
  }
  CHECK(worst <= 1e-9);
  CHECK(drift <= 1e-3);
}

// A bob hanging at rest: the hinge holds its weight, m g up (1 kg), and no torque about the
// anchor; it stays where it is and falls asleep with sleeping on.
TEST_CASE("a pendulum at rest hangs still, its joint carrying its weight, and sleeps") {
  World<double> world;
  const auto p = scenes::pendulum(world, scenes::PendulumJoint::hinge, 1.0, 0.0);
  const Vec3<double> x0 = world.state(p.bob).x_world;
  for (int i = 0; i < 240; ++i) world.step(1.0 / 240);
  CHECK((world.state(p.bob).x_world - x0).norm() <= 1e-12);
  CHECK(world.sleeping(p.bob));
  World<double> awake(awake_settings<double>());
  const auto q = scenes::pendulum(awake, scenes::PendulumJoint::hinge, 1.0, 0.0);
  awake.step(1.0 / 240);
  awake.step(1.0 / 240);
  CHECK((awake.joint_reaction(q.joint).force - Vec3<double>(0, 0, 9.81)).norm() <= 1e-9);
  CHECK(awake.joint_reaction(q.joint).torque.norm() <= 1e-9);
}

// A bob at the bottom of a hinge moving at 3 m/s (unlimited it would swing to 1.0 rad) between
// limits of +-0.5 rad: the angle stays within them (to 1e-6 rad), and the stop (plastic) takes
// the swing's energy instead of adding any.
TEST_CASE("hinge limits stop the swing without adding energy") {
  World<double> world(awake_settings<double>());
  const Vec3<double> x(0, 0, -1);
  const BodyId bob = world.add_body(BodyDesc<double>{.shape = Shape<double>{Sphere<double>{0.01}},
                                                    .mass = MassProperties<double>::solid_sphere(1.0, 0.01),
                                                    .position = x,
                                                    .velocity = Vec3<double>(3, 0, 0)});
  const JointId hinge = world.add_joint(HingeJoint<double>{.body_a = bob, .anchor_a = -x, .axis_a = Vec3<double>::UnitY(),
                                                           .axis_b = Vec3<double>::UnitY(),
                                                           .limits = JointLimits<double>{-0.5, 0.5}});
  const double E0 = world.kinetic_energy() + world.potential_energy(), K0 = world.kinetic_energy();
  double widest = 0, highest = E0;
  for (int i = 0; i < 480; ++i) {
    world.step(1.0 / 240);
    widest = std::max(widest, std::abs(world.joint_coordinate(hinge)));
    highest = std::max(highest, world.kinetic_energy() + world.potential_energy());
  }
  // A limited hinge takes the symplectic Euler step, whose energy oscillates by O(h w) over a
  // swing (measured 0.6 % of the kinetic energy here); the stop itself is plastic.
  CHECK(highest <= E0 + 0.01 * K0);
  CHECK(world.kinetic_energy() + world.potential_energy() < E0 - 0.5 * K0);
  CHECK(widest <= 0.5 + 1e-6);
  CHECK(widest >= 0.45);  // it reached the limit (3 m/s swings it past 1 rad unlimited)
}

// A wheel on a vertical hinge (no gravity torque) driven by a motor: an unlimited motor reaches
// its speed in one step; one of 0.5 N m accelerates it at tau / I.
TEST_CASE("a hinge motor reaches its speed, or accelerates at its torque over the inertia") {
  for (const double max_torque : {std::numeric_limits<double>::infinity(), 0.5}) {
    World<double> world(awake_settings<double>());
    const BodyId wheel = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_sphere(2.0, 0.5)});
    world.add_joint(HingeJoint<double>{.body_a = wheel, .motor = JointMotor<double>{3.0, max_torque}});
    world.step(0.01);
    const double I = 0.4 * 2.0 * 0.25;
    CAPTURE(max_torque);
    CHECK(world.angular_velocity(wheel).z() == Approx(std::isfinite(max_torque) ? 0.01 * max_torque / I : 3.0).epsilon(1e-9));
    CHECK(world.angular_velocity(wheel).head<2>().norm() <= 1e-12);
  }
}

// A box on a vertical slider from the world with limits [-0.5, 0]: it falls along the axis only
// and comes to rest on the lower limit.
TEST_CASE("a slider lets a box fall along its axis to its lower limit") {
  World<double> world;
  const BodyId box = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_box(1.0, Vec3<double>(0.2, 0.2, 0.2))});
  const JointId slider = world.add_joint(SliderJoint<double>{.body_a = box, .axis_a = Vec3<double>::UnitZ(),
                                                             .axis_b = Vec3<double>::UnitZ(),
                                                             .limits = JointLimits<double>{-0.5, 0.0}});
  world.apply_force(box, Vec3<double>(5, 0, 0));  // across the axis: the slider takes it
  for (int i = 0; i < 480; ++i) world.step(1.0 / 240);
  CHECK(world.joint_coordinate(slider) == Approx(-0.5).margin(1e-6));
  CHECK(world.state(box).x_world.head<2>().norm() <= 1e-9);
  CHECK(world.joint_error(slider) <= 1e-9);
  CHECK(world.joint_angle_error(slider) <= 1e-9);
}

// A box welded to the world in a tilted pose stays in it, the weld carrying its weight.
TEST_CASE("a fixed joint holds a body where it was welded") {
  World<double> world(awake_settings<double>());
  const Mat3<double> R = so3_exp<double>(Vec3<double>(0.3, -0.2, 0.1));
  const BodyId box = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_box(3.0, Vec3<double>(0.1, 0.2, 0.3)),
                                                    .position = Vec3<double>(1, 2, 3),
                                                    .orientation = R});
  const JointId weld = world.add_joint(FixedJoint<double>{.body_a = box, .anchor_a = Vec3<double>(0.05, 0, 0),
                                                          .anchor_b = Vec3<double>(1, 2, 3) + R * Vec3<double>(0.05, 0, 0)});
  for (int i = 0; i < 120; ++i) world.step(1.0 / 60);
  CHECK((world.state(box).x_world - Vec3<double>(1, 2, 3)).norm() <= 1e-10);
  CHECK((world.state(box).orientation - R).norm() <= 1e-10);
  CHECK((world.joint_reaction(weld).force - Vec3<double>(0, 0, 3 * 9.81)).norm() <= 1e-8);
}

// A 1 kg body on an undamped distance spring of 4 Hz (gravity off), pulled 1 cm from its rest
// length: it oscillates at the spring's frequency; implicit in the step, the period is longer
// by O((w h)^2) and the amplitude decays, both small at h = 1/1000.
TEST_CASE("a distance spring oscillates at its frequency") {
  WorldSettings<double> s = awake_settings<double>();
  s.gravity.setZero();
  World<double> world(s);
  const BodyId ball = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_sphere(1.0, 0.05),
                                                     .position = Vec3<double>(0, 0, -1.01)});
  world.add_joint(DistanceJoint<double>{.body_a = ball, .length = 1.0, .spring = JointSpring<double>::from_frequency(4.0, 0.0)});
  const double period = upward_period(world, ball, 1e-3, 2000);
  REQUIRE(period > 0);
  CHECK(period == Approx(0.25).epsilon(0.01));
}

TEST_CASE("bad joints are refused before anything changes") {
  World<double> world;
  const BodyId a = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_sphere(1.0, 0.1)});
  const BodyId wall = world.add_body(BodyDesc<double>{.type = BodyType::fixed});
  const BodyId gone = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_sphere(1.0, 0.1)});
  world.remove_body(gone);
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(world.add_joint(HingeJoint<double>{.body_a = a, .axis_a = Vec3<double>::Zero()}),
                    Catch::Contains("axis_a is zero"));
  CHECK_THROWS_WITH(world.add_joint(HingeJoint<double>{.body_a = a, .limits = JointLimits<double>{0.5, -0.5}}),
                    Catch::Contains("lower limit 0.5 is above the upper limit -0.5"));
  CHECK_THROWS_WITH(world.add_joint(BallJoint<double>{.body_a = a, .anchor_a = Vec3<double>(inf, 0, 0)}),
                    Catch::Contains("anchor_a is not finite"));
  CHECK_THROWS_WITH(world.add_joint(BallJoint<double>{.body_a = a, .body_b = gone}), Catch::Contains("stale"));
  CHECK_THROWS_WITH(world.add_joint(BallJoint<double>{.body_a = a, .body_b = a}), Catch::Contains("itself"));
  CHECK_THROWS_WITH(world.add_joint(BallJoint<double>{.body_a = wall}), Catch::Contains("is dynamic"));
  CHECK_THROWS_WITH(world.add_joint(HingeJoint<double>{.body_a = a, .axis_a = Vec3<double>::UnitX(), .axis_b = Vec3<double>::UnitY()}),
                    Catch::Contains("must be parallel"));
  CHECK_THROWS_WITH(world.add_joint(DistanceJoint<double>{.body_a = a}), Catch::Contains("length must be finite and > 0"));
  CHECK_THROWS_WITH(world.add_joint(DistanceJoint<double>{.body_a = a, .length = 1.0, .spring = JointSpring<double>{0.0, 1.0}}),
                    Catch::Contains("stiffness must be finite and > 0"));
  CHECK_THROWS_WITH(world.add_joint(HingeJoint<double>{.body_a = a, .motor = JointMotor<double>{1.0, -2.0}}),
                    Catch::Contains("max_force must be >= 0"));
  CHECK(world.joint_count() == 0);
  CHECK(!world.sleeping(a));
}

TEST_CASE("joint ids go stale with remove_joint and with their body's removal") {
  World<double> world;
  const BodyId a = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_sphere(1.0, 0.1)});
  const BodyId b = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_sphere(1.0, 0.1), .position = Vec3<double>(1, 0, 0)});
  const JointId ab = world.add_joint(BallJoint<double>{.body_a = a, .body_b = b, .anchor_a = Vec3<double>(0.5, 0, 0),
                                                       .anchor_b = Vec3<double>(-0.5, 0, 0)});
  const JointId to_world = world.add_joint(DistanceJoint<double>{.body_a = a, .anchor_b = Vec3<double>(0, 0, 1)});
  CHECK_THROWS_WITH(world.add_joint(DistanceJoint<double>{.body_a = a, .anchor_b = world.state(a).x_world}),
                    Catch::Contains("length"));
  CHECK(world.joint_count() == 2);
  CHECK_THROWS_WITH(world.joint_coordinate(ab), Catch::Contains("neither a hinge nor a slider"));
  world.remove_joint(ab);
  CHECK(!world.contains(ab));
  CHECK_THROWS_WITH(world.joint_reaction(ab), Catch::Contains("stale"));
  CHECK_THROWS_WITH(world.remove_joint(ab), Catch::Contains("stale"));
  world.remove_body(a);
  CHECK(!world.contains(to_world));
  CHECK(world.joint_count() == 0);
  world.step(1.0 / 60);  // b alone, no joint left
  CHECK(world.diagnostics().joints == 0);
}

// Two overlapping boxes held by a ball joint: no contact between them unless the joint asks.
TEST_CASE("jointed bodies do not collide unless the joint says so") {
  for (const bool collide : {false, true}) {
    WorldSettings<double> s = awake_settings<double>();
    s.gravity.setZero();
    CollisionWorld<double> world(s);
    const auto box = [&](double x) {
      return world.add_body(BodyDesc<double>{.shape = Shape<double>{Box<double>{Vec3<double>(1, 1, 1)}},
                                             .mass = MassProperties<double>::solid_box(1.0, Vec3<double>(1, 1, 1)),
                                             .position = Vec3<double>(x, 0, 0)});
    };
    const BodyId a = box(0), b = box(0.8);
    world.add_joint(BallJoint<double>{.body_a = a, .body_b = b, .anchor_a = Vec3<double>(0.4, 0, 0),
                                      .anchor_b = Vec3<double>(-0.4, 0, 0), .collide = collide});
    world.step(1.0 / 60);
    CAPTURE(collide);
    CHECK(world.contacts().empty() == !collide);
  }
}

// scenes::door (a 20 kg panel, 1 m wide, 2 m high, 5 cm thick, on a vertical hinge at its
// edge), stops at +-0.5 rad, swung at 5 rad/s into the upper one: it overshoots by less than
// 0.5 degrees (the stop is plastic and exact to the joint tolerance).
TEST_CASE("a door swung into its hinge limit at 5 rad/s overshoots by less than half a degree") {
  World<double> world(awake_settings<double>());
  const scenes::Door door = scenes::door(world, 5.0, JointLimits<double>{-0.5, 0.5});
  double widest = 0;
  for (int i = 0; i < 120; ++i) {
    world.step(1.0 / 60);
    widest = std::max(widest, world.joint_coordinate(door.hinge));
  }
  CHECK(widest >= 0.5 - 1e-9);
  CHECK(widest - 0.5 <= 0.5 * pi / 180);
  CHECK(std::abs(world.angular_velocity(door.panel).z()) <= 1e-6);  // resting on the stop
}

// The motor target: a wheel driven at 10 rad/s with enough torque holds 10 rad/s within
// 1e-6 relative, step after step, while gravity pulls on its axle.
TEST_CASE("a motor holds a wheel at 10 rad/s within 1e-6") {
  World<double> world(awake_settings<double>());
  const BodyId wheel = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_cylinder(3.0, 0.3, 0.1)});
  world.add_joint(HingeJoint<double>{.body_a = wheel, .motor = JointMotor<double>{10.0, 100.0}});
  world.step(1.0 / 60);
  for (int i = 0; i < 120; ++i) {
    world.step(1.0 / 60);
    CHECK(std::abs(world.angular_velocity(wheel).z() / 10 - 1) <= 1e-6);
  }
}

// The weld target: a cantilever of five 1 kg boxes of 0.2 m welded end to end and to a
// wall, under gravity at 1/60: the tip sags less than 1 mm (the welds hold to their tolerance,
// so the measured sag is round-off).
TEST_CASE("a cantilever of five welded boxes sags less than a millimetre") {
  World<double> world(awake_settings<double>());
  const Vec3<double> sides(0.2, 0.2, 0.2), half(0.1, 0, 0);
  std::optional<BodyId> previous;
  BodyId tip;
  for (int i = 0; i < 5; ++i) {
    tip = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_box(1.0, sides),
                                         .position = Vec3<double>(0.1 + 0.2 * i, 0, 1)});
    world.add_joint(FixedJoint<double>{.body_a = tip, .body_b = previous, .anchor_a = -half,
                                       .anchor_b = previous ? half : Vec3<double>(0, 0, 1)});
    previous = tip;
  }
  for (int i = 0; i < 120; ++i) world.step(1.0 / 60);
  CHECK(std::abs(world.state(tip).x_world.z() - 1) <= 1e-3);
  CHECK(world.diagnostics().max_joint_error <= 1e-9);
}

// A 1 kg ball on a distance spring (gravity off) released 1 cm from its rest length: against
// the closed-form damped oscillator x(t) = A exp(-zeta w t) cos(w_d t), w = 2 pi f. The spring
// is implicit in the step, which damps by about w^2 h / 2 more and lengthens the period by
// O((w h)^2): at h = 1e-4 both within 1 % for f = 2 Hz.
TEST_CASE("a damped distance spring follows the closed-form damped oscillator") {
  for (const double zeta : {0.0, 0.1}) {
    WorldSettings<double> s = awake_settings<double>();
    s.gravity.setZero();
    World<double> world(s);
    const BodyId ball = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_sphere(1.0, 0.05),
                                                       .position = Vec3<double>(0, 0, -1.01)});
    world.add_joint(DistanceJoint<double>{.body_a = ball, .length = 1.0, .spring = JointSpring<double>::from_frequency(2.0, zeta)});
    const double w = 2 * pi * 2, wd = w * std::sqrt(1 - zeta * zeta), h = 1e-4;
    double peak = 0;  // the largest |x| over the last period before t = 1 s (the window)
    for (int i = 0; i < 10000; ++i) {
      world.step(h);
      if (world.time() > 1 - 2 * pi / wd) peak = std::max(peak, std::abs(world.state(ball).x_world.z() + 1));
    }
    // Released at rest, |x| peaks at t_k = k pi / w_d with A exp(-zeta w t_k): the first such
    // peak in the window is the largest.
    const double t_k = std::ceil((1 - 2 * pi / wd) * wd / pi) * pi / wd;
    const double expected = 0.01 * std::exp(-zeta * w * t_k);
    CAPTURE(zeta, peak, expected);
    CHECK(peak == Approx(expected).epsilon(0.02));
  }
}

// A spring in physical units: k = 100 N/m on 1 kg oscillates at 2 pi sqrt(m / k) = 0.6283 s.
TEST_CASE("a distance spring of 100 N/m on 1 kg has the period 2 pi sqrt(m / k)") {
  WorldSettings<double> s = awake_settings<double>();
  s.gravity.setZero();
  World<double> world(s);
  const BodyId ball = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_sphere(1.0, 0.05),
                                                     .position = Vec3<double>(0, 0, -1.01)});
  world.add_joint(DistanceJoint<double>{.body_a = ball, .length = 1.0, .spring = JointSpring<double>{100.0, 0.0}});
  const double period = upward_period(world, ball, 1e-4, 30000);
  REQUIRE(period > 0);
  CHECK(period == Approx(2 * pi / 10).epsilon(0.002));
}

// A slider motor lifts a 2 kg box along a vertical axis at 0.5 m/s against gravity (its force
// of 100 N exceeds m g), and the slider's reaction at rest on its lower limit is m g (statics).
TEST_CASE("a slider motor lifts at its speed, and a slider at rest on its limit carries the weight") {
  World<double> world(awake_settings<double>());
  const BodyId box = world.add_body(BodyDesc<double>{.mass = MassProperties<double>::solid_box(2.0, Vec3<double>(0.2, 0.2, 0.2))});
  const JointId slider = world.add_joint(SliderJoint<double>{.body_a = box, .axis_a = Vec3<double>::UnitZ(),
                                                             .axis_b = Vec3<double>::UnitZ(),
                                                             .limits = JointLimits<double>{-0.3, 1.0},
                                                             .motor = JointMotor<double>{0.5, 100.0}});
  for (int i = 0; i < 30; ++i) world.step(1.0 / 240);
  CHECK(world.velocity(box).z() == Approx(0.5).epsilon(1e-9));
  world.set_joint_motor(slider, std::nullopt);
  for (int i = 0; i < 480; ++i) world.step(1.0 / 240);
  CHECK(world.joint_coordinate(slider) == Approx(-0.3).margin(1e-6));
  CHECK((world.joint_reaction(slider).force - Vec3<double>(0, 0, 2 * 9.81)).norm() <= 1e-6);
}
