// pendulum: a small sphere (1 kg, radius 1 cm) on a massless link to a fixed pivot
// (scenes::pendulum), released at rest; measures the period against the exact one, the energy
// drift and how far the joint strays from its constraint.
//
// period: the mean time between the bob's passes through the lowest point in the same
// direction (x = 0 moving towards +x, each pass interpolated linearly within its step).
// exact_period: 4 sqrt(I / (m g L)) K(sin^2(amplitude / 2)) for the bob's actual pendulum: the
// hinge and the ball joint hold it by a point of its own frame, so it turns with the link
// (I = m L^2 + 2/5 m r^2 about the pivot); the distance joint holds its centre (I = m L^2).
// energy_rel_drift: max |E - E0| / E0 over the run, E = kinetic + m g (z + L) (zero with the
// bob at rest at the bottom). max_joint_error: the largest violation of the joint's position
// constraint after any step (m); max_joint_angle_error the same for a hinge's axis rows (rad).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/world_recorder.hpp"
#include "rigid/math/elliptic.hpp"
#include "rigid/world/state_hash.hpp"
#include "rigid/world/world.hpp"
#include "scenes/joints.hpp"

namespace {

using namespace rigid;

struct Options {
  double length = 1, amplitude = 0, dt = 1.0 / 240.0, time = 100, radius = 0.01;
  std::string joint = "hinge";
  bool json = false;
  examples::RecordingOptions record;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pendulum: a bob on a joint to a fixed pivot; measured against the exact period"};
  Options opt;
  app.add_option("--length", opt.length, "pivot to the bob's centre (m)")->required()->check(CLI::PositiveNumber);
  app.add_option("--amplitude", opt.amplitude, "release angle from the vertical (degrees, below 180)")
      ->required()->check(CLI::Range(0.0, 179.999)&CLI::PositiveNumber);
  app.add_option("--dt", opt.dt, "time step (s, default 1/240)")->check(CLI::PositiveNumber);
  app.add_option("--time", opt.time, "simulated time (s, default 100)")->check(CLI::PositiveNumber);
  app.add_option("--joint", opt.joint, "hinge|ball|distance (default hinge)")->check(CLI::IsMember({"hinge", "ball", "distance"}));
  app.add_option("--radius", opt.radius, "the bob's radius (m, default 0.01)")->check(CLI::PositiveNumber);
  app.add_flag("--json", opt.json, "print one JSON object");
  examples::add_recording_options(app, opt.record, "write the time series (energy, momentum) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    using W = World<double>;
    WorldSettings<double> settings;
    settings.sleeping = false;
    W world(settings);
    const scenes::PendulumJoint kind = scenes::pendulum_joint_named(opt.joint);
    const double amplitude = opt.amplitude * std::numbers::pi / 180, L = opt.length, g = -settings.gravity.z();
    const scenes::Pendulum p = scenes::pendulum(world, kind, L, amplitude, opt.radius);
    const double exact = scenes::pendulum_period(scenes::pendulum_inertia_over_mass(kind, L, opt.radius), L, g, amplitude,
                                                 [](double m, double mc) { return elliptic_K(m, mc); });
    examples::WorldRecorder<W> recorder(opt.record, world);
    const auto t0 = std::chrono::steady_clock::now();
    const auto run = scenes::measure_pendulum(world, p, L, opt.dt, opt.time, [&](const W& w) { recorder.after_step(w); });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - recorder.seconds();
    recorder.finish(world);
    if (run.periods < 1) throw InvalidArgument("the run is too short to measure a period: give a longer --time");
    const double period = run.period;
    const auto steps = static_cast<long long>(std::llround(opt.time / opt.dt));
    nlohmann::json j;
    j["period"] = period;
    j["exact_period"] = exact;
    j["period_rel_error"] = period / exact - 1;
    j["energy_rel_drift"] = run.energy_drift;
    j["max_joint_error"] = run.joint_error;
    j["max_joint_angle_error"] = run.joint_angle_error;
    j["periods_measured"] = run.periods;
    j["joint"] = opt.joint;
    j["steps"] = steps;
    j["wall_seconds"] = wall;
    j["state_hash"] = hex16(state_hash(world));
    if (opt.json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "period " << period << " s (exact " << exact << ", relative error " << period / exact - 1
                << "), energy drift " << run.energy_drift << ", joint error " << run.joint_error << " m\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "pendulum: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
