// pile: N^3 spheres or cubes released on a grid above the ground (scenes::pile). Prints the
// median wall time per step (over all steps, and over the last tenth: the settled pile) and the
// state at the end: the geometric penetration (a detection pass over every pair at the final
// positions), the fastest body, the bodies still moving (> 1 cm/s) and asleep, and the
// contacts. --sleep off keeps every body awake (every step an awake step). --threads N runs the
// step on a rigid::TbbExecutor of N threads (the state, hence state_hash, is the same for any N). --gltf / --csv record the run (common/world_recorder.hpp) outside
// the timed steps; wall_seconds leaves their time out. --stage-times times each stage of the step
// (WorldSettings::time_stages) and adds stage_ms_end: each stage's mean ms a step over the last
// tenth, and stage_share_of_step_end, the median there of each step's stage sum over its time
// (the rest is the step's input check and state copy; a median, so that a step the system
// preempted between two stages does not move it).

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/step_threads.hpp"
#include "common/world_recorder.hpp"
#include "scenes/scenes.hpp"

int main(int argc, char** argv) {
  using namespace rigid;
  CLI::App app{"pile: a grid of bodies falling into a pile"};
  std::string shape = "sphere";
  int grid = 10;
  double dt = 1.0 / 240.0;
  long long steps = 1200;
  bool json = false;
  std::string sleep = "on";
  int threads = 1;
  bool stage_times = false;
  examples::RecordingOptions record;
  app.add_option("--shape", shape, "sphere|box")->required()->check(CLI::IsMember({"sphere", "box"}));
  app.add_option("--grid", grid, "bodies per side (default 10: 1000 bodies)")->check(CLI::Range(1, 100));
  app.add_option("--dt", dt, "time step (s, default 1/240)")->check(CLI::PositiveNumber);
  app.add_option("--steps", steps, "steps (default 1200)")->check(CLI::Range(1LL, 100000000LL));
  app.add_flag("--json", json, "print one JSON object");
  app.add_option("--sleep", sleep, "on|off: whether resting bodies may sleep (default on)")
      ->check(CLI::IsMember({"on", "off"}));
  examples::add_threads_option(app, threads);
  int colouring = SolverSettings<double>{}.colouring_min_manifolds;
  app.add_option("--colouring-min-manifolds", colouring,
                 "solve contacts in graph colours from this many manifolds (default: never; 0: always)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--stage-times", stage_times,
               "time each stage of the step; JSON stage_ms_end: each stage's mean ms over the last tenth of the steps");
  examples::add_recording_options(app, record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  if (!examples::threads_available("pile", threads)) return 1;
  try {
    WorldSettings<double> settings;
    settings.sleeping = sleep == "on";
    settings.solver.colouring_min_manifolds = colouring;
    settings.time_stages = stage_times;
    examples::StepThreads pool(threads);  // made before the world, so it outlives every step
    CollisionWorld<double> world(settings);
    pool.use(world);
    const auto ids = scenes::pile(world, shape == "box" ? scenes::PileShape::box : scenes::PileShape::sphere, grid);
    examples::WorldRecorder recorder(record, world);
    std::vector<double> ms;
    ms.reserve(std::size_t(steps));
    const std::size_t tenth = std::max<std::size_t>(1, std::size_t(steps) / 10);
    StageTimes stages_end;  // summed over the last tenth of the steps
    std::vector<double> shares_end;  // each of those steps' stage sum over its wall time
    shares_end.reserve(tenth);
    const auto w0 = std::chrono::steady_clock::now();
    for (long long i = 0; i < steps; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      world.step(dt);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (stage_times && std::size_t(steps - i) <= tenth) {
        stages_end += world.diagnostics().stage_seconds;
        shares_end.push_back(1e3 * world.diagnostics().stage_seconds.total() / ms.back());
      }
      recorder.after_step(world);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() - recorder.seconds();
    recorder.finish(world);
    double vmax = 0;
    int moving = 0, asleep = 0;
    for (const BodyId id : ids) {
      const double v = world.velocity(id).norm();
      vmax = std::max(vmax, v);
      moving += v > 0.01;
      asleep += world.sleeping(id);
    }
    const auto end = world.measure_contacts();
    const auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    nlohmann::json j;
    j["ms_per_step"] = median(ms);
    j["ms_per_step_end"] = median(std::vector<double>(ms.end() - std::ptrdiff_t(tenth), ms.end()));
    j["bodies_asleep_end"] = asleep;
    j["sleep"] = sleep;
    j["state_hash"] = hex16(state_hash(world));
    j["max_penetration"] = end.max_penetration;
    j["max_speed_end"] = vmax;
    j["bodies_moving_end"] = moving;
    j["contacts_end"] = end.contacts;
    j["wall_seconds"] = wall;
    j["bodies"] = ids.size();
    j["threads"] = threads;
    j["colouring_min_manifolds"] = colouring;
    if (stage_times) {
      const double per_step = 1e3 / double(tenth);
      nlohmann::json stages;
      stages_end.for_each([&](const char* name, double seconds) { stages[name] = per_step * seconds; });
      j["stage_ms_end"] = stages;
      j["stage_share_of_step_end"] = median(shares_end);
    }
    if (json) std::cout << j.dump() << "\n";
    else std::cout << j.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "pile: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
