// pile: N^3 spheres or cubes released on a grid above the ground (scenes::pile). Prints the
// median wall time per step and the state at the end: the geometric penetration (a detection
// pass over every pair at the final positions), the fastest body, the bodies still moving
// (> 1 cm/s) and the contacts. --gltf / --csv record the run (common/world_recorder.hpp) outside
// the timed steps; wall_seconds leaves their time out.

#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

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
  examples::RecordingOptions record;
  app.add_option("--shape", shape, "sphere|box")->required()->check(CLI::IsMember({"sphere", "box"}));
  app.add_option("--grid", grid, "bodies per side (default 10: 1000 bodies)")->check(CLI::Range(1, 100));
  app.add_option("--dt", dt, "time step (s, default 1/240)")->check(CLI::PositiveNumber);
  app.add_option("--steps", steps, "steps (default 1200)")->check(CLI::Range(1LL, 100000000LL));
  app.add_flag("--json", json, "print one JSON object");
  examples::add_recording_options(app, record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    CollisionWorld<double> world;
    const auto ids = scenes::pile(world, shape == "box" ? scenes::PileShape::box : scenes::PileShape::sphere, grid);
    examples::WorldRecorder recorder(record, world);
    std::vector<double> ms;
    ms.reserve(std::size_t(steps));
    const auto w0 = std::chrono::steady_clock::now();
    for (long long i = 0; i < steps; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      world.step(dt);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      recorder.after_step(world);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() - recorder.seconds();
    recorder.finish(world);
    double vmax = 0;
    int moving = 0;
    for (const BodyId id : ids) {
      const double v = world.velocity(id).norm();
      vmax = std::max(vmax, v);
      moving += v > 0.01;
    }
    const auto end = world.measure_contacts();
    std::nth_element(ms.begin(), ms.begin() + std::ptrdiff_t(ms.size() / 2), ms.end());
    nlohmann::json j;
    j["ms_per_step"] = ms[ms.size() / 2];
    j["max_penetration"] = end.max_penetration;
    j["max_speed_end"] = vmax;
    j["bodies_moving_end"] = moving;
    j["contacts_end"] = end.contacts;
    j["wall_seconds"] = wall;
    j["bodies"] = ids.size();
    if (json) std::cout << j.dump() << "\n";
    else std::cout << j.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "pile: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
