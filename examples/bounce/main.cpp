// bounce: a sphere dropped on the ground (scenes::bounce). Prints the impact times and the apex
// heights (lowest point above the ground at each apex after an impact) it measured.
//
// Apex heights are read from the simulated state: at the last step end before the ball turns
// down, apex = z_low + v_z^2 / (2 g), the top of the ballistic arc through that state. With an
// integrator that is exact for constant acceleration (rk4, heun, midpoint: a quadratic is
// integrated exactly) and --toi exact this is the simulated apex to round-off; with
// semi-implicit Euler it differs from the sampled maximum by O(g dt^2).
// Impact times: with --toi exact the world's exact impact times; with --toi none the start of
// the step whose contact turned the ball around (the contact is detected at step starts).
// --gltf / --csv record the run (common/world_recorder.hpp); wall_seconds leaves their time out.
// --threads N runs the step on a rigid::TbbExecutor of N threads (the state, hence state_hash,
// is the same for any N).

#include <chrono>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/integrator_names.hpp"
#include "common/step_threads.hpp"
#include "common/world_recorder.hpp"
#include "scenes/scenes.hpp"

namespace {

using namespace rigid;

struct Options {
  double radius = 0, height = 0, restitution = 0;
  double dt = 1.0 / 240.0, time = 5.0;
  std::string toi = "exact", integrator = "rk4";
  bool json = false;
  int threads = 1;
  examples::RecordingOptions record;
};

struct Outcome {
  std::vector<double> impact_times, apex_heights;
  double max_penetration = 0, wall_seconds = 0;
  long long steps = 0;
  std::uint64_t state_hash = 0;  // of every body after the last step
};

template <typename I>
Outcome run(const Options& opt, I integrator) {
  WorldSettings<double> settings;
  settings.exact_toi = opt.toi == "exact";
  examples::StepThreads pool(opt.threads);  // made before the world, so it outlives every step
  World<double, I, FclDetector<double>> world(settings, integrator);
  pool.use(world);
  const BodyId ball = scenes::bounce(world, opt.radius, opt.height, opt.restitution);
  const double g = -settings.gravity.z();
  examples::WorldRecorder recorder(opt.record, world);
  Outcome out;
  const auto steps = static_cast<long long>(std::llround(opt.time / opt.dt));
  double prev_vz = 0, prev_z = opt.height, pending_impact = -1;
  bool rising = false;
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    const double t_start = world.time();
    world.step(opt.dt);
    out.max_penetration = std::max(out.max_penetration, world.diagnostics().max_penetration);
    out.max_penetration = std::max(out.max_penetration, world.diagnostics().max_penetration_after);
    for (const auto& im : world.impacts())
      if (im.normal_speed > settings.solver.restitution_threshold) pending_impact = im.time;
    const double vz = world.velocity(ball).z();
    const double z = world.state(ball).x_world.z() - opt.radius;
    if (!rising && vz > 0 && prev_vz <= 0) {
      // Turned around in this step: an impact (exact: recorded above; else the step start).
      rising = true;
      out.impact_times.push_back(settings.exact_toi && pending_impact >= 0 ? pending_impact : t_start);
      pending_impact = -1;
    } else if (rising && vz <= 0) {
      rising = false;
      out.apex_heights.push_back(prev_z + prev_vz * prev_vz / (2 * g));
    }
    prev_vz = vz;
    prev_z = z;
    ++out.steps;
    recorder.after_step(world);
    if (world.sleeping(ball)) break;
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - recorder.seconds();
  recorder.finish(world);
  out.state_hash = state_hash(world);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bounce: a sphere dropped on the ground; impact times and apex heights"};
  Options opt;
  app.add_option("--radius", opt.radius, "sphere radius (m)")->required()->check(CLI::PositiveNumber);
  app.add_option("--height", opt.height, "height of the lowest point above the ground (m)")
      ->required()->check(CLI::PositiveNumber);
  app.add_option("--restitution", opt.restitution, "coefficient of restitution")->required()->check(CLI::Range(0.0, 1.0));
  app.add_option("--dt", opt.dt, "time step (s, default 1/240)")->check(CLI::PositiveNumber);
  app.add_option("--time", opt.time, "simulated time (s, default 5)")->check(CLI::PositiveNumber);
  app.add_option("--toi", opt.toi, "exact collision times: exact|none (default exact)")
      ->check(CLI::IsMember({"exact", "none"}));
  const auto names = examples::integrator_names();
  app.add_option("--integrator", opt.integrator, "free-flight integrator (default rk4)")->check(CLI::IsMember(names));
  app.add_flag("--json", opt.json, "print one JSON object");
  examples::add_threads_option(app, opt.threads);
  examples::add_recording_options(app, opt.record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  if (!examples::threads_available("bounce", opt.threads)) return 1;
  try {
    Outcome out;
    examples::with_integrator(opt.integrator, [&](auto integrator) { out = run(opt, integrator); });
    nlohmann::json j;
    j["impact_times"] = out.impact_times;
    j["apex_heights"] = out.apex_heights;
    j["max_penetration"] = out.max_penetration;
    j["wall_seconds"] = out.wall_seconds;
    j["steps"] = out.steps;
    j["toi"] = opt.toi;
    j["integrator"] = opt.integrator;
    j["state_hash"] = hex16(out.state_hash);
    j["threads"] = opt.threads;
    std::vector<double> expected;
    for (std::size_t k = 1; k <= out.apex_heights.size(); ++k) expected.push_back(std::pow(opt.restitution, 2.0 * double(k)) * opt.height);
    j["expected_apex_heights"] = expected;
    j["expected_first_impact"] = std::sqrt(2 * opt.height / 9.81);
    if (opt.json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "impacts at";
      for (double t : out.impact_times) std::cout << " " << t;
      std::cout << " s\napex heights";
      for (double h : out.apex_heights) std::cout << " " << h;
      std::cout << " m\nmax penetration " << out.max_penetration << " m, " << out.wall_seconds << " s wall\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "bounce: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
