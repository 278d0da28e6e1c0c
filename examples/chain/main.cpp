// chain: capsule links (0.1 kg each) hinged end to end from a fixed pivot, released
// horizontally at rest (scenes::chain), with an optional heavy sphere hinged at the end.
// Measures how far the joints stray from their constraints and the energy drift.
//
// energy_rel_drift: max |E - E0| / E0, E = kinetic + potential measured from the chain hanging
// straight down at rest (E0 > 0: the potential energy the release has to give).
// max_joint_error: the largest violation of any joint's position constraint after any step (m).
// ms_per_step: the step loop's wall time per step (recording left out).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>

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
  int links = 0;
  double link_length = 0.1, end_mass = 0, dt = 1.0 / 60.0, time = 10;
  bool json = false;
  examples::RecordingOptions record;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"chain: hinged capsule links hanging from a pivot, released horizontally"};
  Options opt;
  app.add_option("--links", opt.links, "number of links")->required()->check(CLI::Range(1, 100000));
  app.add_option("--link-length", opt.link_length, "hinge to hinge (m, default 0.1)")->check(CLI::PositiveNumber);
  app.add_option("--end-mass", opt.end_mass, "a sphere of this mass hinged at the end (kg, default 0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--dt", opt.dt, "time step (s, default 1/60)")->check(CLI::PositiveNumber);
  app.add_option("--time", opt.time, "simulated time (s, default 10)")->check(CLI::PositiveNumber);
  app.add_flag("--json", opt.json, "print one JSON object");
  examples::add_recording_options(app, opt.record, "write the time series (energy, momentum) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    using W = World<double>;
    WorldSettings<double> settings;
    settings.sleeping = false;
    W world(settings);
    const scenes::Chain chain = scenes::chain(world, opt.links, opt.link_length, opt.end_mass);
    const double hanging = scenes::chain_hanging_energy(opt.links, opt.link_length, opt.end_mass, -settings.gravity.z());
    const auto energy = [&] { return world.kinetic_energy() + world.potential_energy() - hanging; };
    const double E0 = energy();
    examples::WorldRecorder<W> recorder(opt.record, world);
    double drift = 0, joint_error = 0, angle_error = 0;
    const auto steps = static_cast<long long>(std::llround(opt.time / opt.dt));
    const auto t0 = std::chrono::steady_clock::now();
    for (long long i = 0; i < steps; ++i) {
      world.step(opt.dt);
      drift = std::max(drift, std::abs(energy() - E0) / E0);
      joint_error = std::max(joint_error, world.diagnostics().max_joint_error);
      angle_error = std::max(angle_error, world.diagnostics().max_joint_angle_error);
      recorder.after_step(world);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - recorder.seconds();
    recorder.finish(world);
    nlohmann::json j;
    j["max_joint_error"] = joint_error;
    j["max_joint_angle_error"] = angle_error;
    j["energy_rel_drift"] = drift;
    j["ms_per_step"] = 1e3 * wall / double(steps);
    j["links"] = opt.links;
    j["steps"] = steps;
    j["state_hash"] = hex16(state_hash(world));
    if (opt.json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "max joint error " << joint_error << " m, energy drift " << drift << ", " << 1e3 * wall / double(steps)
                << " ms/step\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "chain: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
