#pragma once
// The jointed scenes of the examples, tests and benchmarks, defined once: a pendulum and a
// hanging chain. Each adds bodies and joints to a world (with or without a detector) and
// returns what a caller measures. SI units, z up, gravity along -z.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>
#include <vector>

#include "rigid/body/mass_properties.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/joints/ball.hpp"
#include "rigid/joints/distance.hpp"
#include "rigid/joints/hinge.hpp"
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

}  // namespace rigid::scenes
