// incline: a 1 kg cube of side 0.5 m released at rest on a fixed slope (scenes::incline).
// Prints the measured acceleration along the slope, (v(T) . downhill) / T, and whether it slid
// (moved more than 1 mm). Analytic: 0 if tan(angle) <= mu, else g (sin - mu cos).
// --gltf / --csv record the run (common/world_recorder.hpp).

#include <cmath>
#include <iostream>
#include <numbers>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/world_recorder.hpp"
#include "scenes/scenes.hpp"

int main(int argc, char** argv) {
  using namespace rigid;
  CLI::App app{"incline: a cube on a slope with Coulomb friction"};
  double angle = 0, mu = 0, time = 2.0, dt = 1.0 / 60.0;
  bool json = false;
  examples::RecordingOptions record;
  app.add_option("--angle", angle, "slope angle (degrees, 0 to 80)")->required()->check(CLI::Range(0.0, 80.0));
  app.add_option("--friction", mu, "friction coefficient")->required()->check(CLI::NonNegativeNumber);
  app.add_option("--time", time, "simulated time (s, default 2)")->check(CLI::PositiveNumber);
  app.add_option("--dt", dt, "time step (s, default 1/60)")->check(CLI::PositiveNumber);
  app.add_flag("--json", json, "print one JSON object");
  examples::add_recording_options(app, record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    WorldSettings<double> settings;
    settings.sleeping = false;  // measure the friction, not the sleeping
    CollisionWorld<double> world(settings);
    const double a = angle * std::numbers::pi / 180.0;
    const BodyId cube = scenes::incline(world, a, mu);
    const Vec3<double> x0 = world.state(cube).x_world;
    const auto steps = static_cast<long long>(std::llround(time / dt));
    examples::WorldRecorder recorder(record, world);
    for (long long i = 0; i < steps; ++i) {
      world.step(dt);
      recorder.after_step(world);
    }
    recorder.finish(world);
    const Vec3<double> down = scenes::incline_downhill(a);
    const double acc = world.velocity(cube).dot(down) / world.time();
    const double moved = (world.state(cube).x_world - x0).dot(down);
    const double expected = std::tan(a) <= mu ? 0.0 : 9.81 * (std::sin(a) - mu * std::cos(a));
    nlohmann::json j;
    j["acceleration"] = acc;
    j["sliding"] = std::abs(moved) > 1e-3;
    j["expected_acceleration"] = expected;
    j["displacement"] = moved;
    if (json) std::cout << j.dump() << "\n";
    else std::cout << "acceleration " << acc << " m/s^2 (analytic " << expected << "), moved " << moved << " m\n";
  } catch (const std::exception& e) {
    std::cerr << "incline: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
