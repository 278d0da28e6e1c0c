// ragdoll: an 11-body humanoid (scenes::ragdoll: ball joints at the shoulders and hips, hinges
// with stops at the waist, neck, elbows and knees) released standing and leaning forward by
// --lean, its lowest point --height above the ground, so that it lands on its feet, buckles and
// falls (--lean 90: it falls lying flat). Measures whether the joints, their stops and the
// ground hold, and whether the figure comes to rest.
//
// max_joint_error: the largest violation of any joint's point rows after any step (m);
// max_joint_angle_error the same for the hinges' axis rows and stops (rad).
// max_limit_violation_deg: the largest excursion of a hinge angle (World::joint_coordinate)
// beyond its stops after any step (degrees). max_penetration: the deepest contact over the run,
// before and after each step's correction (m); penetration_end the same in the last step.
// lowest_z: the lowest point of any body after any step (m; the ground is z = 0).
// at_rest: every body ended asleep, or slower than 0.01 m/s at its centre and 0.05 rad/s;
// rest_time: the world time from which that held to the end (s); max_speed_end and
// max_angular_speed_end: the fastest body's at the end. ms_per_step: the step loop's wall time
// per step (recording left out).
//
// The default step is 1/240 s: at 1/60 s, with the library's default 10 velocity sweeps, the
// figure lands 3.5 cm deep in the ground and has not come to rest after 8 s; with 40 sweeps it
// lands 6 mm deep (docs/joints.md). The contacts under the light shanks and forearms and the
// joints to the heavy body above them are solved in the same sweeps.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/world_recorder.hpp"
#include "rigid/world/collision_world.hpp"
#include "rigid/world/state_hash.hpp"
#include "scenes/joints.hpp"

namespace {

using namespace rigid;

struct Options {
  double height = 0.5, lean = 15, dt = 1.0 / 240.0, time = 8;
  int velocity_iterations = WorldSettings<double>{}.solver.velocity_iterations;
  int position_iterations = WorldSettings<double>{}.solver.position_iterations;
  bool json = false;
  examples::RecordingOptions record;
};

constexpr double degrees_per_radian = 180 / std::numbers::pi;
constexpr double rest_speed = 0.01, rest_angular_speed = 0.05;  // m/s, rad/s

// The lowest point of body id's shape now (world z, m).
template <typename W>
double lowest_point(const W& world, BodyId id) {
  const Pose<double> pose = world.pose(id);
  const Vec3<double> down_in_body = pose.rotation.transpose() * -Vec3<double>::UnitZ();
  return pose.to_world(support(*world.shape(id), down_in_body)).z();
}

template <typename W>
bool resting(const W& world, BodyId id) {
  return world.sleeping(id) ||
         (world.velocity(id).norm() < rest_speed && world.angular_velocity(id).norm() < rest_angular_speed);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ragdoll: a jointed humanoid falling onto the ground"};
  Options opt;
  app.add_option("--height", opt.height, "its lowest point above the ground at release (m, >= 0, default 0.5)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lean", opt.lean, "forward lean at release (degrees, in [0, 90], default 15)")->check(CLI::Range(0.0, 90.0));
  app.add_option("--dt", opt.dt, "time step (s, default 1/240)")->check(CLI::PositiveNumber);
  app.add_option("--time", opt.time, "simulated time (s, default 8)")->check(CLI::PositiveNumber);
  app.add_option("--velocity-iterations", opt.velocity_iterations,
                 "sweeps of the contact and joint velocity solve (default the library's, " +
                     std::to_string(opt.velocity_iterations) + ")")
      ->check(CLI::Range(1, 10000));
  app.add_option("--position-iterations", opt.position_iterations,
                 "sweeps of the position correction (default the library's, " + std::to_string(opt.position_iterations) + ")")
      ->check(CLI::Range(0, 10000));
  app.add_flag("--json", opt.json, "print one JSON object");
  examples::add_recording_options(app, opt.record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto steps = static_cast<long long>(std::llround(opt.time / opt.dt));
    if (steps < 1) throw InvalidArgument("--time is shorter than half a step: nothing to run");
    using W = CollisionWorld<double>;
    WorldSettings<double> settings;
    settings.solver.velocity_iterations = opt.velocity_iterations;
    settings.solver.position_iterations = opt.position_iterations;
    W world(settings);
    // Leaning forward: a turn about +y takes the figure's up (+z) towards its front (+x).
    const Mat3<double> lean = Eigen::AngleAxisd(opt.lean / degrees_per_radian, Vec3<double>::UnitY()).toRotationMatrix();
    const auto doll = scenes::ragdoll(world, opt.height, lean);
    examples::WorldRecorder<W> recorder(opt.record, world);
    double joint_error = 0, angle_error = 0, limit_violation = 0, penetration = 0, rest_time = 0;
    double lowest = std::numeric_limits<double>::infinity();
    const auto t0 = std::chrono::steady_clock::now();
    for (long long i = 0; i < steps; ++i) {
      world.step(opt.dt);
      const StepDiagnostics<double>& d = world.diagnostics();
      joint_error = std::max(joint_error, d.max_joint_error);
      angle_error = std::max(angle_error, d.max_joint_angle_error);
      penetration = std::max({penetration, d.max_penetration, d.max_penetration_after});
      for (const auto& h : doll.hinges) {
        const double angle = world.joint_coordinate(h.joint);
        limit_violation = std::max({limit_violation, angle - h.limits.upper, h.limits.lower - angle});
      }
      bool all_resting = true;
      for (const BodyId id : doll.bodies) {
        lowest = std::min(lowest, lowest_point(world, id));
        all_resting = all_resting && resting(world, id);
      }
      if (!all_resting) rest_time = world.time();
      recorder.after_step(world);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - recorder.seconds();
    recorder.finish(world);
    double speed_end = 0, angular_speed_end = 0;
    int asleep = 0;
    bool at_rest = true;
    for (const BodyId id : doll.bodies) {
      speed_end = std::max(speed_end, world.velocity(id).norm());
      angular_speed_end = std::max(angular_speed_end, world.angular_velocity(id).norm());
      asleep += world.sleeping(id);
      at_rest = at_rest && resting(world, id);
    }
    nlohmann::json j;
    j["max_joint_error"] = joint_error;
    j["max_joint_angle_error"] = angle_error;
    j["max_limit_violation_deg"] = limit_violation * degrees_per_radian;
    j["max_penetration"] = penetration;
    j["penetration_end"] = std::max(world.diagnostics().max_penetration, world.diagnostics().max_penetration_after);
    j["lowest_z"] = lowest;
    j["pelvis_z_end"] = world.state(doll.bodies.front()).x_world.z();
    j["at_rest"] = at_rest;
    j["rest_time"] = rest_time;
    j["max_speed_end"] = speed_end;
    j["max_angular_speed_end"] = angular_speed_end;
    j["bodies_asleep_end"] = asleep;
    j["bodies"] = doll.bodies.size();
    j["joints"] = doll.joints.size();
    j["ms_per_step"] = 1e3 * wall / double(steps);
    j["steps"] = steps;
    j["state_hash"] = hex16(state_hash(world));
    if (opt.json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << (at_rest ? "at rest" : "still moving") << " at t = " << world.time() << " s: joint error " << joint_error
                << " m, stops passed by " << limit_violation * degrees_per_radian << " deg, penetration " << penetration
                << " m, lowest point " << lowest << " m\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "ragdoll: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
