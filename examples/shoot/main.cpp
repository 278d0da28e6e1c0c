// shoot: a small fast sphere fired at a thin plate that moves towards it (scenes::shoot), the
// case continuous collision between moving bodies exists for. Prints whether the sphere hit
// the plate or passed through it, the deepest it was ever inside it and when they met.
//
// hit: the sphere's centre never reached the far side of the plate (in the plate's frame, at
// every step end) and it ends on the near side. max_penetration: over all step ends, the depth
// of the sphere inside the plate, from the exact sphere-box distance (not from the world's
// contacts, so a step that skipped the contact still counts). impact_time: the world's exact
// impact time of the pair (World::impacts()), null when none was recorded; expected_impact_time
// is gap / (speed + target_speed), exact for this scene (both fall alike: the relative motion
// is a straight line).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/world_recorder.hpp"
#include "scenes/scenes.hpp"

namespace {

using namespace rigid;

struct Options {
  double speed = 0, target_speed = 20, dt = 1.0 / 60.0, radius = 0.005, gap = 1, restitution = 0, time = 0;
  std::string ccd = "on";
  bool json = false;
  examples::RecordingOptions record;
};

// The depth of a sphere (centre c_plate in the plate's frame, radius r) inside a box of half
// extents e centred at the frame's origin: r minus the signed distance from c to the box, when
// positive; the exact sphere-box overlap along the shortest way out.
double sphere_box_depth(const Vec3<double>& c_plate, double r, const Vec3<double>& e) {
  const Vec3<double> q = c_plate.cwiseAbs() - e;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return std::max(0.0, r - (outside + inside));
}

struct Outcome {
  bool hit = true;
  double max_penetration = 0, wall_seconds = 0, bullet_speed = 0, plate_speed = 0;
  std::optional<double> impact_time;
  long long steps = 0;
  std::uint64_t state_hash = 0;
};

Outcome run(const Options& opt) {
  WorldSettings<double> settings;
  settings.continuous_collision = opt.ccd == "on";
  if (opt.ccd == "off") {
    // Nothing that looks ahead: no speculative contacts, no exact impact times.
    settings.speculative_contacts = false;
    settings.exact_toi = false;
  }
  CollisionWorld<double> world(settings);
  const auto bodies = scenes::shoot(world, opt.speed, opt.target_speed, opt.radius, opt.gap, opt.restitution);
  const BodyId bullet = bodies.bullet, plate = bodies.plate;
  const Vec3<double> half_extents(0.005, 0.25, 0.25);
  examples::WorldRecorder recorder(opt.record, world);
  Outcome out;
  const double closing = opt.speed + opt.target_speed;
  const double duration = opt.time > 0 ? opt.time : 2 * opt.gap / closing + 10 * opt.dt;
  const auto steps = std::max<long long>(1, static_cast<long long>(std::ceil(duration / opt.dt)));
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    world.step(opt.dt);
    for (const auto& im : world.impacts())
      if (!out.impact_time && ((im.body == bullet && im.other == plate) || (im.body == plate && im.other == bullet)))
        out.impact_time = im.time;
    const auto& p = world.state(plate);
    const Vec3<double> c_plate = p.orientation.transpose() * (world.state(bullet).x_world - p.x_world);
    out.max_penetration = std::max(out.max_penetration, sphere_box_depth(c_plate, opt.radius, half_extents));
    if (c_plate.x() > half_extents.x()) out.hit = false;  // its centre got past the plate's far face
    ++out.steps;
    recorder.after_step(world);
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - recorder.seconds();
  recorder.finish(world);
  const auto& p = world.state(plate);
  if ((p.orientation.transpose() * (world.state(bullet).x_world - p.x_world)).x() > 0) out.hit = false;
  out.bullet_speed = world.velocity(bullet).x();
  out.plate_speed = world.velocity(plate).x();
  out.state_hash = state_hash(world);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shoot: a small fast sphere fired at a thin plate moving towards it"};
  Options opt;
  app.add_option("--speed", opt.speed, "the sphere's speed towards the plate (m/s)")->required()->check(CLI::PositiveNumber);
  app.add_option("--target-speed", opt.target_speed, "the plate's speed towards the sphere (m/s, default 20)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--dt", opt.dt, "time step (s, default 1/60)")->check(CLI::PositiveNumber);
  app.add_option("--ccd", opt.ccd, "continuous collision: on|off (default on; off also turns speculative contacts off)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--radius", opt.radius, "sphere radius (m, default 0.005: a 1 cm sphere)")->check(CLI::PositiveNumber);
  app.add_option("--gap", opt.gap, "distance from the sphere's surface to the plate at the start (m, default 1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--restitution", opt.restitution, "coefficient of restitution of both (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--time", opt.time, "simulated time (s; default twice the time to meet plus 10 steps)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--json", opt.json, "print one JSON object");
  examples::add_recording_options(app, opt.record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    const Outcome out = run(opt);
    const double expected = opt.gap / (opt.speed + opt.target_speed);
    nlohmann::json j;
    j["hit"] = out.hit;
    j["max_penetration"] = out.max_penetration;
    j["impact_time"] = out.impact_time ? nlohmann::json(*out.impact_time) : nlohmann::json(nullptr);
    j["expected_impact_time"] = expected;
    j["bullet_velocity_x"] = out.bullet_speed;
    j["plate_velocity_x"] = out.plate_speed;
    j["ccd"] = opt.ccd;
    j["steps"] = out.steps;
    j["wall_seconds"] = out.wall_seconds;
    j["state_hash"] = hex16(out.state_hash);
    if (opt.json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << (out.hit ? "hit" : "passed through") << " the plate; deepest inside it " << out.max_penetration << " m\n";
      if (out.impact_time) std::cout << "impact at t = " << *out.impact_time << " s (expected " << expected << " s)\n";
      std::cout << "after: sphere " << out.bullet_speed << " m/s, plate " << out.plate_speed << " m/s along x\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "shoot: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
