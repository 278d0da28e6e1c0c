// The command line of every peer program (peer_bullet, peer_ode, peer_mujoco): the scenes of
// rigid's examples and work-precision sweep, run in another engine, measured exactly as rigid's
// own programs measure them. Scenes are recorded from scenes/scenes.hpp (one definition of each
// scene) and the free-body problems come from benchmarks/precision/free_body_problems.hpp.
//
//   peer_bullet --scene pile --shape box --json
//   peer_mujoco --scene racket --variant rk4 --dt 1e-3 --json
//
// Figures, as in the examples pile, stack and bounce:
//   pile    ms_per_step (median over the steps), max_penetration (at the end, geometric: rigid's
//           narrow phase on the engine's final poses, the same measure for every engine),
//           max_speed_end, bodies_moving_end (speed > 1 cm/s)
//   stack   stood (every box within a tenth of its side of where it started), top_drift_xy,
//           top_drift_z, max_penetration (geometric, deepest after any step), ms_per_step
//   bounce  impact_times, apex_heights (z_low + v_z^2 / 2g at the last step before the ball
//           turns down), max_penetration (radius minus centre height, deepest after any step)
//   racket, thin, projectile: the errors of free_body_errors() at the end and the wall and thread
//           CPU time of the step loop per simulated second (medians of --repeat runs)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "peer_engine.hpp"
#include "precision/cpu_clock.hpp"
#include "precision/free_body_problems.hpp"
#include "scenes/scenes.hpp"

namespace {

using namespace rigid;
using peers::BodyMotion;
using peers::PeerEngine;
using peers::PeerScene;
using Clock = std::chrono::steady_clock;

// A stand-in for a World that only records what scenes:: adds, so that every engine gets the
// bodies of the one scene definition.
struct SceneRecorder {
  using Scalar = double;
  std::vector<BodyDesc<double>> bodies;
  void reserve(std::size_t n) { bodies.reserve(n); }
  BodyId add_body(const BodyDesc<double>& d) {
    bodies.push_back(d);
    return BodyId{static_cast<BodyIndex>(bodies.size() - 1), 0};
  }
};

struct Options {
  std::string scene, variant, shape = "sphere";
  double dt = 0, time = 0, height = 1, radius = 0.1, restitution = 0.5;
  long long steps = 0;
  int grid = 10, boxes = 10, repeat = 3;
  bool json = false;
};

double milliseconds_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The deepest contact among `bodies` at the engine's current poses, by rigid's narrow phase.
double geometric_penetration(const std::vector<BodyDesc<double>>& bodies, const PeerEngine& engine) {
  CollisionWorld<double> probe;
  probe.reserve(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    BodyDesc<double> d = bodies[i];
    if (d.type == BodyType::dynamic) {
      const BodyMotion m = engine.motion(i);
      d.position = m.x;
      // Re-orthonormalised: a single-precision engine's matrix is a rotation to 1e-7 only.
      d.orientation = Eigen::Quaterniond(m.R).normalized().toRotationMatrix();
      d.velocity.setZero();
      d.angular_velocity_world.setZero();
    }
    probe.add_body(d);
  }
  return probe.measure_max_penetration();
}

nlohmann::json run_pile(PeerEngine& engine, const Options& opt) {
  SceneRecorder rec;
  const auto ids = scenes::pile(rec, opt.shape == "box" ? scenes::PileShape::box : scenes::PileShape::sphere, opt.grid);
  PeerScene scene{rec.bodies, Vec3<double>(0, 0, -9.81), opt.dt, true};
  engine.build(scene);
  std::vector<double> ms;
  ms.reserve(std::size_t(opt.steps));
  const auto w0 = Clock::now();
  for (long long i = 0; i < opt.steps; ++i) {
    const auto t0 = Clock::now();
    engine.step();
    ms.push_back(milliseconds_since(t0));
  }
  const double wall = milliseconds_since(w0) / 1e3;
  double vmax = 0;
  int moving = 0;
  for (const BodyId id : ids) {
    const double v = engine.motion(id.index).v.norm();
    vmax = std::max(vmax, v);
    moving += v > 0.01;
  }
  nlohmann::json j;
  j["shape"] = opt.shape;
  j["bodies"] = ids.size();
  j["steps"] = opt.steps;
  j["ms_per_step"] = bench::median(ms);
  j["max_penetration"] = geometric_penetration(rec.bodies, engine);
  j["max_speed_end"] = vmax;
  j["bodies_moving_end"] = moving;
  j["wall_seconds"] = wall;
  return j;
}

nlohmann::json run_stack(PeerEngine& engine, const Options& opt) {
  SceneRecorder rec;
  const double side = 1.0;
  const auto ids = scenes::stack(rec, opt.boxes, side);
  PeerScene scene{rec.bodies, Vec3<double>(0, 0, -9.81), opt.dt, false};
  engine.build(scene);
  const auto steps = static_cast<long long>(std::llround(opt.time / opt.dt));
  std::vector<double> ms;
  double max_pen = 0;
  for (long long i = 0; i < steps; ++i) {
    const auto t0 = Clock::now();
    engine.step();
    ms.push_back(milliseconds_since(t0));
    max_pen = std::max(max_pen, geometric_penetration(rec.bodies, engine));
  }
  bool stood = true;
  for (const BodyId id : ids) stood = stood && (engine.motion(id.index).x - rec.bodies[id.index].position).norm() < 0.1 * side;
  const Vec3<double> d = engine.motion(ids.back()).x - rec.bodies[ids.back()].position;
  nlohmann::json j;
  j["boxes"] = opt.boxes;
  j["steps"] = steps;
  j["stood"] = stood;
  j["top_drift_xy"] = d.head<2>().norm();
  j["top_drift_z"] = d.z();
  j["max_penetration"] = max_pen;
  j["ms_per_step"] = bench::median(ms);
  return j;
}

nlohmann::json run_bounce(PeerEngine& engine, const Options& opt) {
  SceneRecorder rec;
  const BodyId ball = scenes::bounce(rec, opt.radius, opt.height, opt.restitution);
  PeerScene scene{rec.bodies, Vec3<double>(0, 0, -9.81), opt.dt, true};
  engine.build(scene);
  const double g = 9.81;
  const auto steps = static_cast<long long>(std::llround(opt.time / opt.dt));
  std::vector<double> impacts, apexes;
  double prev_vz = 0, prev_z = opt.height, max_pen = 0;
  bool rising = false;
  std::vector<double> ms;
  for (long long i = 0; i < steps; ++i) {
    const double t_start = double(i) * opt.dt;
    const auto t0 = Clock::now();
    engine.step();
    ms.push_back(milliseconds_since(t0));
    const BodyMotion m = engine.motion(ball);
    const double z = m.x.z() - opt.radius;
    max_pen = std::max(max_pen, -z);
    if (!rising && m.v.z() > 0 && prev_vz <= 0) {
      rising = true;
      impacts.push_back(t_start);
    } else if (rising && m.v.z() <= 0) {
      rising = false;
      apexes.push_back(prev_z + prev_vz * prev_vz / (2 * g));
    }
    prev_vz = m.v.z();
    prev_z = z;
  }
  std::vector<double> expected;
  for (std::size_t k = 1; k <= apexes.size(); ++k) expected.push_back(std::pow(opt.restitution, 2.0 * double(k)) * opt.height);
  nlohmann::json j;
  j["radius"] = opt.radius;
  j["height"] = opt.height;
  j["restitution"] = opt.restitution;
  j["steps"] = steps;
  j["impact_times"] = impacts;
  j["apex_heights"] = apexes;
  j["expected_apex_heights"] = expected;
  j["max_penetration"] = max_pen;
  j["ms_per_step"] = bench::median(ms);
  return j;
}

nlohmann::json run_free_body(PeerEngine& engine, const Options& opt, const bench::FreeBodyProblem& p) {
  const MassProperties<double> mass = bench::problem_mass<double>(p);
  BodyDesc<double> d;
  d.shape = Shape<double>{Box<double>(bench::as_vec<double>(p.box))};
  d.mass = mass;
  d.material = {0, 0};
  d.velocity = bench::as_vec<double>(p.velocity0);
  d.angular_velocity_world = bench::as_vec<double>(p.omega_body0);  // R(0) = E: world = body
  const PeerScene scene{{d}, Vec3<double>(0, 0, -p.gravity), opt.dt, false};
  const auto steps = static_cast<long long>(std::llround(p.duration / opt.dt));
  if (std::abs(double(steps) * opt.dt - p.duration) > 1e-9 * p.duration)
    throw InvalidArgument(detail::concat("--dt ", opt.dt, " does not divide the duration ", p.duration, " s of ", p.name));
  std::vector<double> wall, cpu;
  BodyMotion end{};
  for (int r = 0; r < opt.repeat; ++r) {
    engine.build(scene);
    const auto t0 = Clock::now();
    const double c0 = bench::thread_cpu_seconds();
    for (long long i = 0; i < steps; ++i) engine.step();
    cpu.push_back(bench::thread_cpu_seconds() - c0);
    wall.push_back(milliseconds_since(t0) / 1e3);
    end = engine.motion(0);
  }
  bench::FinalState s;
  s.x_world = end.x;
  s.R_wb = end.R;
  s.omega_body = end.R.transpose() * end.w;
  s.L_world = end.R * mass.I_body() * s.omega_body;
  const bench::FreeBodyErrors e = bench::free_body_errors(p, bench::exact_answer(p), s);
  nlohmann::json j;
  j["problem"] = p.name;
  j["description"] = p.description;
  j["dt"] = opt.dt;
  j["steps"] = steps;
  j["wall_seconds_per_simulated_second"] = bench::median(wall) / p.duration;
  j["cpu_seconds_per_simulated_second"] = bench::median(cpu) / p.duration;
  j["angle_error_rad"] = e.angle_rad;
  j["omega_rel_error"] = e.omega_rel;
  j["energy_rel_drift"] = e.energy_rel_drift;
  j["momentum_rel_drift"] = e.momentum_rel_drift;
  j["position_error"] = e.position_error;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  const peers::PeerDescription peer = peers::describe_peer();
  CLI::App app{"peer_" + peer.engine + ": rigid's benchmark scenes in " + peer.engine + " " + peer.version};
  Options opt;
  std::vector<std::string> scene_names{"pile", "stack", "bounce"};
  for (const auto& p : bench::free_body_problems) scene_names.emplace_back(p.name);
  app.add_option("--scene", opt.scene, "pile|stack|bounce|racket|thin|projectile")->required()->check(CLI::IsMember(scene_names));
  app.add_option("--variant", opt.variant, "engine settings (default: the first of --help's list)")->check(CLI::IsMember(peer.variants));
  app.add_option("--dt", opt.dt, "time step (s); default 1/240 (pile, bounce), 1/60 (stack), 1e-3 (free bodies)")
      ->check(CLI::PositiveNumber);
  app.add_option("--steps", opt.steps, "pile: steps (default 1200)")->check(CLI::Range(1LL, 100000000LL));
  app.add_option("--time", opt.time, "stack, bounce: simulated time (s; default 10, 5)")->check(CLI::PositiveNumber);
  app.add_option("--shape", opt.shape, "pile: sphere|box")->check(CLI::IsMember({"sphere", "box"}));
  app.add_option("--grid", opt.grid, "pile: bodies per side (default 10)")->check(CLI::Range(1, 100));
  app.add_option("--boxes", opt.boxes, "stack: boxes (default 10)")->check(CLI::Range(1, 1000));
  app.add_option("--height", opt.height, "bounce: drop height of the lowest point (m, default 1)")->check(CLI::PositiveNumber);
  app.add_option("--radius", opt.radius, "bounce: radius (m, default 0.1)")->check(CLI::PositiveNumber);
  app.add_option("--restitution", opt.restitution, "bounce: restitution (default 0.5)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--repeat", opt.repeat, "free bodies: timed runs, the median is reported (default 3)")->check(CLI::Range(1, 1000));
  app.add_flag("--json", opt.json, "print one JSON object");
  std::string variants;
  for (const auto& v : peer.variants) variants += (variants.empty() ? "" : ", ") + v;
  app.footer("variants: " + variants + "\nprecision: " + peer.precision);
  CLI11_PARSE(app, argc, argv);
  if (opt.variant.empty()) opt.variant = peer.variants.front();
  const bench::FreeBodyProblem* problem = bench::find_free_body_problem(opt.scene);
  if (opt.dt == 0) opt.dt = opt.scene == "stack" ? 1.0 / 60.0 : problem ? 1e-3 : 1.0 / 240.0;
  if (opt.steps == 0) opt.steps = 1200;
  if (opt.time == 0) opt.time = opt.scene == "stack" ? 10.0 : 5.0;
  try {
    const auto engine = peers::make_peer_engine(opt.variant);
    nlohmann::json j = opt.scene == "pile"    ? run_pile(*engine, opt)
                       : opt.scene == "stack" ? run_stack(*engine, opt)
                       : opt.scene == "bounce" ? run_bounce(*engine, opt)
                                               : run_free_body(*engine, opt, *problem);
    j["engine"] = peer.engine;
    j["version"] = peer.version;
    j["precision"] = peer.precision;
    j["variant"] = opt.variant;
    j["settings"] = peers::variant_settings(opt.variant);
    j["scene"] = opt.scene;
    j["dt"] = opt.dt;
    if (const std::string w = engine->warnings(); !w.empty()) j["engine_warnings"] = w;
    std::cout << (opt.json ? j.dump() : j.dump(2)) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "peer_" << peer.engine << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
