// door: a 20 kg panel (1 m x 2 m x 5 cm) on a vertical hinge along its edge, closed at angle 0
// with a stop there and one at --limit, swung open at --speed into that stop (scenes::door).
// Measures how far the stop lets it through and where it comes to rest.
//
// The hinge angle is World::joint_coordinate (rad, 0 where the joint was added: the closed
// door), sampled after every step. overshoot_deg: the largest excursion beyond either stop over
// the run (degrees, 0 if it never passes one). widest_deg: the largest angle reached.
// rest_angle_deg and rest_speed: the angle and the panel's turning rate about the hinge
// (rad/s) after the last step. max_joint_error: the largest violation of the hinge's point
// rows after any step (m); max_joint_angle_error the same for its axis rows and stops (rad).
// ms_per_step: the step loop's wall time per step (recording left out).
//
// The default step is 1/60 s, a game's step and the hard case for a stop: at 5 rad/s the panel
// turns 4.8 degrees a step, so the stop has to catch it within one.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/world_recorder.hpp"
#include "rigid/world/state_hash.hpp"
#include "rigid/world/world.hpp"
#include "scenes/joints.hpp"

namespace {

using namespace rigid;

struct Options {
  double speed = 5, limit = 90, dt = 1.0 / 60.0, time = 2;
  bool json = false;
  examples::RecordingOptions record;
};

constexpr double degrees_per_radian = 180 / std::numbers::pi;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"door: a panel on a hinge with stops, swung open into its stop"};
  Options opt;
  app.add_option("--speed", opt.speed, "opening speed about the hinge (rad/s, > 0, default 5)")->check(CLI::PositiveNumber);
  app.add_option("--limit", opt.limit, "the open stop (degrees from closed, in (0, 180), default 90)")
      ->check(CLI::Range(0.0, 180.0) & CLI::PositiveNumber);
  app.add_option("--dt", opt.dt, "time step (s, default 1/60)")->check(CLI::PositiveNumber);
  app.add_option("--time", opt.time, "simulated time (s, default 2)")->check(CLI::PositiveNumber);
  app.add_flag("--json", opt.json, "print one JSON object");
  examples::add_recording_options(app, opt.record, "write the time series (energy, momentum) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!(opt.limit < 180)) throw InvalidArgument("--limit must be below 180 degrees (a hinge angle is within (-180, 180])");
    const auto steps = static_cast<long long>(std::llround(opt.time / opt.dt));
    if (steps < 1) throw InvalidArgument("--time is shorter than half a step: nothing to run");
    using W = World<double>;
    WorldSettings<double> settings;
    settings.sleeping = false;  // the stop, not sleeping, has to hold the panel still
    W world(settings);
    const JointLimits<double> stops{0.0, opt.limit / degrees_per_radian};
    const scenes::Door door = scenes::door(world, opt.speed, stops);
    examples::WorldRecorder<W> recorder(opt.record, world);
    double overshoot = 0, widest = 0, joint_error = 0, angle_error = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (long long i = 0; i < steps; ++i) {
      world.step(opt.dt);
      const double angle = world.joint_coordinate(door.hinge);
      overshoot = std::max({overshoot, angle - stops.upper, stops.lower - angle});
      widest = std::max(widest, angle);
      joint_error = std::max(joint_error, world.diagnostics().max_joint_error);
      angle_error = std::max(angle_error, world.diagnostics().max_joint_angle_error);
      recorder.after_step(world);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - recorder.seconds();
    recorder.finish(world);
    const double rest_angle = world.joint_coordinate(door.hinge);
    const double rest_speed = std::abs(world.angular_velocity(door.panel).z());  // the hinge is vertical
    nlohmann::json j;
    j["overshoot_deg"] = overshoot * degrees_per_radian;
    j["limit_deg"] = opt.limit;
    j["widest_deg"] = widest * degrees_per_radian;
    j["rest_angle_deg"] = rest_angle * degrees_per_radian;
    j["rest_speed"] = rest_speed;
    j["max_joint_error"] = joint_error;
    j["max_joint_angle_error"] = angle_error;
    j["ms_per_step"] = 1e3 * wall / double(steps);
    j["steps"] = steps;
    j["state_hash"] = hex16(state_hash(world));
    if (opt.json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "overshoot " << overshoot * degrees_per_radian << " deg past the " << opt.limit << " deg stop, at rest at "
                << rest_angle * degrees_per_radian << " deg (" << rest_speed << " rad/s), joint error " << joint_error << " m\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "door: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
