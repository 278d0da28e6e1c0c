#pragma once
// The jointed scenes of the examples, tests and benchmarks, defined once: a pendulum, a
// hanging chain, a door on a hinge with stops and a ragdoll. Each adds bodies and joints to a
// world (with or without a detector; the ragdoll needs one to land) and returns what a caller
// measures. SI units, z up, gravity along -z.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>
#include <vector>

#include "rigid/body/mass_properties.hpp"
#include "rigid/error.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/joints/ball.hpp"
#include "rigid/joints/distance.hpp"
#include "rigid/joints/hinge.hpp"
#include "rigid/joints/joint_row.hpp"
#include "rigid/world/body.hpp"
#include "rigid/world/joint_store.hpp"

namespace rigid::scenes {

// Which joint holds the pendulum's bob to its pivot.
enum class PendulumJoint { hinge, ball, distance };

struct Pendulum {
  BodyId bob;
  JointId joint;
};

// pendulum: a solid sphere of mass 1 kg and radius r on a massless link of length L (pivot to
// the bob's centre) from a fixed pivot at the origin, released at rest at `amplitude` rad from
// the vertical, swinging in the x-z plane (hinge axis y). The hinge and the ball joint hold
// the bob by a point of its own frame at the pivot, so the bob turns with the link (a physical
// pendulum, moment of inertia m L^2 + 2/5 m r^2 about the pivot); the distance joint holds its
// centre, so it swings without turning (a simple pendulum).
template <typename W>
Pendulum pendulum(W& world, PendulumJoint kind, typename W::Scalar length, typename W::Scalar amplitude,
                  typename W::Scalar radius = 0.01) {
  using T = typename W::Scalar;
  const Vec3<T> x(length * std::sin(amplitude), T(0), -length * std::cos(amplitude));
  const BodyId bob = world.add_body(BodyDesc<T>{.shape = Shape<T>{Sphere<T>{radius}},
                                                .mass = MassProperties<T>::solid_sphere(T(1), radius),
                                                .position = x});
  const Vec3<T> pivot_in_bob = -x;  // the bob's frame is the world's, shifted to its centre
  switch (kind) {
    case PendulumJoint::hinge:
      return {bob, world.add_joint(HingeJoint<T>{.body_a = bob, .anchor_a = pivot_in_bob, .axis_a = Vec3<T>::UnitY(),
                                                 .axis_b = Vec3<T>::UnitY()})};
    case PendulumJoint::ball:
      return {bob, world.add_joint(BallJoint<T>{.body_a = bob, .anchor_a = pivot_in_bob})};
    case PendulumJoint::distance:
      return {bob, world.add_joint(DistanceJoint<T>{.body_a = bob, .length = length})};
  }
  return {};
}

// The joint called `name` on the command lines: "hinge", "ball" or "distance".
inline PendulumJoint pendulum_joint_named(std::string_view name) {
  if (name == "hinge") return PendulumJoint::hinge;
  if (name == "ball") return PendulumJoint::ball;
  if (name == "distance") return PendulumJoint::distance;
  throw InvalidArgument(detail::concat("no pendulum joint is called '", name, "' (hinge, ball, distance)"));
}

// The pendulum's moment of inertia about its pivot over its mass, I / m: L^2 + 2/5 r^2 where the
// bob turns with the link (hinge, ball: a physical pendulum), L^2 where it does not (a rod).
template <typename T>
T pendulum_inertia_over_mass(PendulumJoint kind, T length, T radius) {
  return length * length + (kind == PendulumJoint::distance ? T(0) : T(2) / T(5) * radius * radius);
}

// The pendulum's exact period: 4 sqrt(I / (m g d)) K(sin^2(amplitude / 2)) for a rigid body of
// mass m turning about a fixed axis at distance d from its centre of mass with moment of
// inertia I about it (a point mass: I = m d^2, 4 sqrt(d / g) K), released at rest.
template <typename T, typename K>
T pendulum_period(T inertia_over_mass, T distance, T g, T amplitude, K&& elliptic_k) {
  const T s = std::sin(amplitude / 2), c = std::cos(amplitude / 2);
  return 4 * std::sqrt(inertia_over_mass / (g * distance)) * elliptic_k(s * s, c * c);
}

// What measure_pendulum finds over a run.
template <typename T>
struct PendulumRun {
  T period{};            // mean time between passes through the lowest point towards +x (s)
  long long periods = 0;  // how many periods that mean is over
  T energy_drift{};      // max |E - E0| / E0, E = kinetic + m g (z + L): zero at rest at the bottom
  T joint_error{};       // largest position-constraint violation after any step (m)
  T joint_angle_error{};  // the same for angle rows (rad)
};

// Steps the pendulum p (length L, bob mass 1 kg) by h for `time` and measures it; each pass
// through x = 0 is interpolated linearly within its step. after_step(world) runs after each.
template <typename W, typename F>
PendulumRun<typename W::Scalar> measure_pendulum(W& world, const Pendulum& p, typename W::Scalar L,
                                                 typename W::Scalar h, typename W::Scalar time, F&& after_step) {
  using T = typename W::Scalar;
  const T g = -world.settings().gravity.z();
  const auto energy = [&] { return world.kinetic_energy() + g * (world.state(p.bob).x_world.z() + L); };
  const T E0 = energy();
  PendulumRun<T> run;
  T first = -1, last = -1, prev_x = world.state(p.bob).x_world.x();
  long long passes = 0;
  const auto steps = static_cast<long long>(std::llround(time / h));
  for (long long i = 0; i < steps; ++i) {
    const T t_start = world.time();
    world.step(h);
    const T x = world.state(p.bob).x_world.x();
    if (prev_x < 0 && x >= 0) {
      const T t = t_start + h * (-prev_x) / (x - prev_x);
      if (first < 0) first = t;
      last = t;
      ++passes;
    }
    prev_x = x;
    run.energy_drift = std::max(run.energy_drift, std::abs(energy() - E0) / E0);
    run.joint_error = std::max(run.joint_error, world.diagnostics().max_joint_error);
    run.joint_angle_error = std::max(run.joint_angle_error, world.diagnostics().max_joint_angle_error);
    after_step(world);
  }
  run.periods = passes - 1;
  run.period = passes >= 2 ? (last - first) / T(passes - 1) : T(0);
  return run;
}

struct Chain {
  std::vector<BodyId> links;  // from the pivot down
  std::vector<JointId> joints;  // joints[0] holds links[0] to the pivot; the last the end mass, if any
  BodyId end_mass{};            // none unless an end mass was asked for
};

// The chain's potential energy hanging straight down at rest, -m g z summed with the pivot at
// z = 0 (scenes::chain's masses: link i's centre (i + 1/2) L below the pivot, the end mass's
// n L below it): the energy the chain's measure of drift starts from.
template <typename T>
T chain_hanging_energy(int n, T link_length, T end_mass, T g) {
  T e = 0;
  for (int i = 0; i < n; ++i) e -= T(0.1) * g * (T(i) + T(0.5)) * link_length;
  return e - end_mass * g * T(n) * link_length;
}

// chain: n capsule links of mass 0.1 kg, each `link_length` from hinge to hinge (radius a tenth
// of it, the hinges at its tips), hinged end to end about y and to a fixed pivot at the origin,
// laid out horizontally along +x at rest; with end_mass > 0 a solid sphere of that mass
// (radius a fifth of a link) hinged at its centre to the last link's free tip.
template <typename W>
Chain chain(W& world, int n, typename W::Scalar link_length, typename W::Scalar end_mass = 0) {
  using T = typename W::Scalar;
  const T r = link_length / 10;
  Mat3<T> R;  // the capsule's axis (body z) along world x
  R << T(0), T(0), T(1), T(0), T(1), T(0), T(-1), T(0), T(0);
  Chain out;
  const Vec3<T> tip_in(T(0), T(0), -link_length / 2), tip_out(T(0), T(0), link_length / 2);  // body frame
  for (int i = 0; i < n; ++i) {
    const BodyId link = world.add_body(BodyDesc<T>{.shape = Shape<T>{Capsule<T>{r, link_length - 2 * r}},
                                                   .mass = MassProperties<T>::solid_capsule(T(0.1), r, link_length - 2 * r),
                                                   .position = Vec3<T>((T(i) + T(0.5)) * link_length, T(0), T(0)),
                                                   .orientation = R});
    HingeJoint<T> j{.body_a = link, .anchor_a = tip_in, .axis_a = R.transpose() * Vec3<T>::UnitY(), .axis_b = Vec3<T>::UnitY()};
    if (i > 0) j.body_b = out.links.back(), j.anchor_b = tip_out, j.axis_b = R.transpose() * Vec3<T>::UnitY();
    out.joints.push_back(world.add_joint(j));
    out.links.push_back(link);
  }
  if (end_mass > T(0)) {
    const T radius = link_length / 5;
    out.end_mass = world.add_body(BodyDesc<T>{.shape = Shape<T>{Sphere<T>{radius}},
                                              .mass = MassProperties<T>::solid_sphere(end_mass, radius),
                                              .position = Vec3<T>(T(n) * link_length, T(0), T(0))});
    out.joints.push_back(world.add_joint(HingeJoint<T>{.body_a = out.end_mass, .body_b = out.links.back(),
                                                       .anchor_b = tip_out, .axis_a = Vec3<T>::UnitY(),
                                                       .axis_b = R.transpose() * Vec3<T>::UnitY()}));
  }
  return out;
}

struct Door {
  BodyId panel;
  JointId hinge;
};

// door: a 20 kg panel 1 m wide (x), 5 cm thick (y) and 2 m tall (z), its centre at (0.5, 0, 1),
// hinged to the static world along its edge, the vertical line x = y = 0, with stops at
// `limits` on the hinge angle (rad, 0 in this pose, positive turning +x towards +y). It starts
// turning about the hinge at `speed` (rad/s; positive towards the upper stop). The hinge is
// vertical so that gravity does no work on the swing: the panel meets the stop at the speed
// it was given, and what it does there is the stop's doing alone.
template <typename W>
Door door(W& world, typename W::Scalar speed, const JointLimits<typename W::Scalar>& limits) {
  using T = typename W::Scalar;
  const Vec3<T> sides(T(1), T(0.05), T(2));
  const T half_width = sides.x() / 2;
  const BodyId panel = world.add_body(BodyDesc<T>{.shape = Shape<T>{Box<T>{sides}},
                                                  .mass = MassProperties<T>::solid_box(T(20), sides),
                                                  .position = Vec3<T>(half_width, T(0), sides.z() / 2),
                                                  .velocity = Vec3<T>(T(0), speed * half_width, T(0)),
                                                  .angular_velocity_world = Vec3<T>(T(0), T(0), speed)});
  const JointId hinge = world.add_joint(HingeJoint<T>{.body_a = panel, .anchor_a = Vec3<T>(-half_width, T(0), T(0)),
                                                      .anchor_b = Vec3<T>(T(0), T(0), sides.z() / 2),
                                                      .limits = limits});
  return {panel, hinge};
}

// A hinge of the ragdoll and its stops, for a caller that checks the angle keeps between them.
template <typename T>
struct LimitedHinge {
  JointId joint;
  JointLimits<T> limits;  // rad
};

template <typename T>
struct Ragdoll {
  BodyId ground;
  // pelvis, torso, head, then the left side's upper arm, forearm, thigh and shank, then the right's
  std::vector<BodyId> bodies;
  std::vector<JointId> joints;          // every joint
  std::vector<LimitedHinge<T>> hinges;  // of those, the hinges: waist, neck, elbows, knees
};

// ragdoll: a 77.7 kg humanoid of 11 bodies, 1.83 m tall standing, with the fixed ground z <= 0
// (friction 0.5, restitution 0) under it. In its own frame it stands upright facing +x, its
// left side +y, the point between its soles on the z axis; the world turns the figure by R
// (R_wb of every body; identity: upright, so that a lean makes it topple when it lands) and
// lifts it until its lowest point is `clearance` above the ground. Masses of a 78 kg adult's
// segments (pelvis 11, torso 25, head 5.5, upper arm 2, forearm with hand 1.6, thigh 10, shank
// with foot 4.5 kg): pelvis and torso are boxes, the head a sphere, the limbs capsules hanging
// along -z. Ball joints at the shoulders and hips; hinges with stops about the figure's y at
// the waist (bending forward -0.5..1.2 rad), the neck (nodding -0.5..0.7 rad: a ball there,
// with no cone limit in the library, lets the head roll on the ground round its neck for
// ever), the elbows (forearm forward 0..2.5 rad) and the knees (shank backward 0..2.4 rad),
// each angle 0 in the straight standing pose. The joints have no friction: an arm left
// swinging from its shoulder swings on. Joined bodies do not collide; every other pair does (a
// hand on a thigh), and the bodies start at least 1 cm apart.
template <typename W>
Ragdoll<typename W::Scalar> ragdoll(W& world, typename W::Scalar clearance,
                                    const Mat3<typename W::Scalar>& R = Mat3<typename W::Scalar>::Identity()) {
  using T = typename W::Scalar;
  struct Part {
    Shape<T> shape;
    MassProperties<T> mass;
    Vec3<T> centre;  // in the figure's frame (m)
  };
  const auto capsule = [](T mass, T radius, T length, const Vec3<T>& centre) {  // length tip to tip
    return Part{Shape<T>{Capsule<T>{radius, length - 2 * radius}},
                MassProperties<T>::solid_capsule(mass, radius, length - 2 * radius), centre};
  };
  const Vec3<T> pelvis_sides(T(0.2), T(0.3), T(0.2)), torso_sides(T(0.2), T(0.34), T(0.5));
  const T head_radius = T(0.11);
  const T shank = T(0.45), thigh = T(0.45), upper_arm = T(0.30), forearm = T(0.28);
  const T hip_z = shank + thigh, waist_z = hip_z + pelvis_sides.z(), neck_z = waist_z + torso_sides.z();
  const T hip_y = T(0.1), shoulder_y = T(0.225), shoulder_z = neck_z - T(0.05), elbow_z = shoulder_z - upper_arm;
  std::vector<Part> parts{
      {Shape<T>{Box<T>{pelvis_sides}}, MassProperties<T>::solid_box(T(11), pelvis_sides),
       Vec3<T>(T(0), T(0), hip_z + pelvis_sides.z() / 2)},
      {Shape<T>{Box<T>{torso_sides}}, MassProperties<T>::solid_box(T(25), torso_sides),
       Vec3<T>(T(0), T(0), waist_z + torso_sides.z() / 2)},
      {Shape<T>{Sphere<T>{head_radius}}, MassProperties<T>::solid_sphere(T(5.5), head_radius),
       Vec3<T>(T(0), T(0), neck_z + head_radius + T(0.01))}};
  for (const T side : {T(1), T(-1)}) {
    parts.push_back(capsule(T(2), T(0.045), upper_arm, Vec3<T>(T(0), side * shoulder_y, shoulder_z - upper_arm / 2)));
    parts.push_back(capsule(T(1.6), T(0.04), forearm, Vec3<T>(T(0), side * shoulder_y, elbow_z - forearm / 2)));
    parts.push_back(capsule(T(10), T(0.065), thigh, Vec3<T>(T(0), side * hip_y, shank + thigh / 2)));
    parts.push_back(capsule(T(4.5), T(0.05), shank, Vec3<T>(T(0), side * hip_y, shank / 2)));
  }
  // The figure's lowest point turned by R, from each part's support point along -z.
  const Vec3<T> down_in_body = R.transpose() * Vec3<T>(T(0), T(0), T(-1));
  T lowest = std::numeric_limits<T>::infinity();
  for (const Part& part : parts) lowest = std::min(lowest, (R * (part.centre + support(part.shape, down_in_body))).z());
  const Vec3<T> origin(T(0), T(0), clearance - lowest);  // the figure frame's origin in the world

  Ragdoll<T> out;
  out.ground = world.add_body(fixed_body(HalfSpace<T>{}).with({.restitution = T(0), .friction = T(0.5)}));
  for (const Part& part : parts)
    out.bodies.push_back(world.add_body(BodyDesc<T>{.shape = part.shape, .mass = part.mass,
                                                    .position = origin + R * part.centre, .orientation = R}));
  // A joint at point p of the figure's frame: each anchor in its body's frame, p less the
  // body's centre (the bodies are all turned by R, so figure and body axes agree).
  const auto anchor = [&](std::size_t part, const Vec3<T>& p) { return Vec3<T>(p - parts[part].centre); };
  const auto ball = [&](std::size_t child, std::size_t parent, const Vec3<T>& p) {
    out.joints.push_back(world.add_joint(BallJoint<T>{.body_a = out.bodies[child], .body_b = out.bodies[parent],
                                                      .anchor_a = anchor(child, p), .anchor_b = anchor(parent, p)}));
  };
  const auto hinge = [&](std::size_t child, std::size_t parent, const Vec3<T>& p, const Vec3<T>& axis, T lower, T upper) {
    const JointId id = world.add_joint(HingeJoint<T>{.body_a = out.bodies[child], .body_b = out.bodies[parent],
                                                     .anchor_a = anchor(child, p), .anchor_b = anchor(parent, p),
                                                     .axis_a = axis, .axis_b = axis,
                                                     .limits = JointLimits<T>{lower, upper}});
    out.joints.push_back(id);
    out.hinges.push_back({id, JointLimits<T>{lower, upper}});
  };
  // Flexion is the positive angle: a right-handed turn about +y takes +z towards +x and -z
  // towards -x, so the torso and head bend forward and a shank backward about +y, a forearm
  // forward about -y.
  constexpr std::size_t pelvis = 0, torso = 1, head = 2;
  hinge(torso, pelvis, Vec3<T>(T(0), T(0), waist_z), Vec3<T>::UnitY(), T(-0.5), T(1.2));
  hinge(head, torso, Vec3<T>(T(0), T(0), neck_z), Vec3<T>::UnitY(), T(-0.5), T(0.7));
  for (std::size_t k = 0; k < 2; ++k) {
    const T side = k == 0 ? T(1) : T(-1);
    const std::size_t upper_arm_part = 3 + 4 * k, lower_arm_part = upper_arm_part + 1;
    const std::size_t upper_leg_part = upper_arm_part + 2, lower_leg_part = upper_arm_part + 3;
    ball(upper_arm_part, torso, Vec3<T>(T(0), side * shoulder_y, shoulder_z));
    hinge(lower_arm_part, upper_arm_part, Vec3<T>(T(0), side * shoulder_y, elbow_z), Vec3<T>(-Vec3<T>::UnitY()), T(0), T(2.5));
    ball(upper_leg_part, pelvis, Vec3<T>(T(0), side * hip_y, hip_z));
    hinge(lower_leg_part, upper_leg_part, Vec3<T>(T(0), side * hip_y, shank), Vec3<T>::UnitY(), T(0), T(2.4));
  }
  return out;
}

}  // namespace rigid::scenes
