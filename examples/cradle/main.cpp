// cradle: Newton's cradle (scenes::cradle): k equal touching spheres, e = 1, no gravity, the
// first moving at V into the others. Prints the velocities along the row after 1 s.
// --gltf / --csv record the run (common/world_recorder.hpp).

#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/world_recorder.hpp"
#include "scenes/scenes.hpp"

int main(int argc, char** argv) {
  using namespace rigid;
  CLI::App app{"cradle: Newton's cradle with e = 1"};
  int balls = 0;
  double speed = 1.0;
  bool json = false;
  examples::RecordingOptions record;
  app.add_option("--balls", balls, "number of balls (>= 2)")->required()->check(CLI::Range(2, 1000));
  app.add_option("--speed", speed, "speed of the first ball (m/s, default 1)")->check(CLI::PositiveNumber);
  app.add_flag("--json", json, "print one JSON object");
  examples::add_recording_options(app, record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    WorldSettings<double> settings;
    settings.gravity.setZero();
    CollisionWorld<double> world(settings);
    const auto ids = scenes::cradle(world, balls, speed);
    examples::WorldRecorder recorder(record, world);
    for (int i = 0; i < 240; ++i) {
      world.step(1.0 / 240.0);
      recorder.after_step(world);
    }
    recorder.finish(world);
    std::vector<double> v;
    for (const BodyId id : ids) v.push_back(world.velocity(id).x());
    nlohmann::json j;
    j["final_velocities"] = v;
    j["kinetic_energy"] = world.kinetic_energy();
    j["initial_kinetic_energy"] = 0.5 * speed * speed;
    if (json) std::cout << j.dump() << "\n";
    else {
      std::cout << "final velocities:";
      for (double x : v) std::cout << " " << x;
      std::cout << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "cradle: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
