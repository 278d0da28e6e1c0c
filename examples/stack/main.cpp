// stack: n cubes stacked on the ground, exactly touching, at rest (scenes::stack). Prints
// whether the stack stood, the top box's drift (final minus initial), the deepest penetration
// seen and the median wall time per step. Sleeping is off, so the drift is the solver's.
// --gltf / --csv record the run (common/world_recorder.hpp) outside the timed steps. --threads N
// runs the step on a rigid::TbbExecutor of N threads (the state, hence state_hash, is the same
// for any N).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/step_threads.hpp"
#include "common/world_recorder.hpp"
#include "scenes/scenes.hpp"

int main(int argc, char** argv) {
  using namespace rigid;
  CLI::App app{"stack: a stack of cubes standing on the ground"};
  int boxes = 0, threads = 1;
  double size = 1.0, dt = 1.0 / 60.0, time = 10.0;
  bool json = false;
  examples::RecordingOptions record;
  app.add_option("--boxes", boxes, "number of cubes")->required()->check(CLI::Range(1, 10000));
  app.add_option("--size", size, "cube side (m, default 1)")->check(CLI::PositiveNumber);
  app.add_option("--dt", dt, "time step (s, default 1/60)")->check(CLI::PositiveNumber);
  app.add_option("--time", time, "simulated time (s, default 10)")->check(CLI::PositiveNumber);
  app.add_flag("--json", json, "print one JSON object");
  examples::add_threads_option(app, threads);
  examples::add_recording_options(app, record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  if (!examples::threads_available("stack", threads)) return 1;
  try {
    WorldSettings<double> settings;
    settings.sleeping = false;
    examples::StepThreads pool(threads);  // made before the world, so it outlives every step
    CollisionWorld<double> world(settings);
    pool.use(world);
    const auto ids = scenes::stack(world, boxes, size);
    std::vector<Vec3<double>> x0;
    for (const BodyId id : ids) x0.push_back(world.state(id).x_world);
    examples::WorldRecorder recorder(record, world);
    const auto steps = static_cast<long long>(std::llround(time / dt));
    std::vector<double> ms;
    ms.reserve(std::size_t(steps));
    double max_pen = 0;
    for (long long i = 0; i < steps; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      world.step(dt);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      max_pen = std::max({max_pen, world.diagnostics().max_penetration, world.diagnostics().max_penetration_after});
      recorder.after_step(world);
    }
    recorder.finish(world);
    bool stood = true;  // every box within a tenth of its side of where it started
    for (std::size_t k = 0; k < ids.size(); ++k) stood = stood && (world.state(ids[k]).x_world - x0[k]).norm() < 0.1 * size;
    const Vec3<double> d = world.state(ids.back()).x_world - x0.back();
    std::nth_element(ms.begin(), ms.begin() + std::ptrdiff_t(ms.size() / 2), ms.end());
    nlohmann::json j;
    j["stood"] = stood;
    j["state_hash"] = hex16(state_hash(world));
    j["top_drift_xy"] = d.head<2>().norm();
    j["top_drift_z"] = d.z();
    j["max_penetration"] = max_pen;
    j["ms_per_step"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
    j["threads"] = threads;
    if (json) std::cout << j.dump() << "\n";
    else std::cout << (stood ? "stood" : "fell") << ": top drift " << d.transpose() << " m, max penetration " << max_pen << " m\n";
  } catch (const std::exception& e) {
    std::cerr << "stack: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
