// The command line of every peer program (peer_bullet, peer_ode, peer_mujoco, peer_jolt): the
// scenes of rigid's examples and work-precision sweep, run in another engine, measured exactly
// as rigid's own programs measure them. Scenes are recorded from scenes/scenes.hpp and
// scenes/joints.hpp (one definition of each scene) and the free-body problems come from
// benchmarks/precision/free_body_problems.hpp.
//
//   peer_bullet --scene pile --shape box --json
//   peer_ode --scene chain --links 20 --end-mass 10 --json
//   peer_mujoco --scene racket --variant rk4 --dt 1e-3 --json
//
// Figures, as in the examples pile, stack and bounce:
//   pile    ms_per_step (median over the steps), ms_per_step_end (over the last tenth),
//           max_penetration (at the end, geometric: rigid's narrow phase on the engine's final
//           poses, the same measure for every engine), max_speed_end, bodies_moving_end (speed
//           > 1 cm/s); --sleep off keeps every body awake, as the example's option
//   stack   stood (every box within a tenth of its side of where it started), top_drift_xy,
//           top_drift_z, max_penetration (geometric, deepest after any step), ms_per_step
//   bounce  impact_times, apex_heights (z_low + v_z^2 / 2g at the last step before the ball
//           turns down), max_penetration (radius minus centre height, deepest after any step)
//   pendulum, chain: the keys of the examples pendulum and chain (period, exact_period,
//           period_rel_error, energy_rel_drift, max_joint_error; max_joint_error,
//           energy_rel_drift, ms_per_step), the joint error measured on the engine's poses (the
//           distance between a joint's two anchors) after every step; ms_per_step is the mean of
//           the engine's step calls alone
//   racket, thin, projectile: the errors of free_body_errors() at the end and the wall and thread
//           CPU time of the step loop per simulated second (medians of --repeat runs)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "peer_engine.hpp"
#include "precision/cpu_clock.hpp"
#include "precision/free_body_problems.hpp"
#include "rigid/math/elliptic.hpp"
#include "scenes/joints.hpp"
#include "scenes/scenes.hpp"

namespace {

using namespace rigid;
using peers::BodyMotion;
using peers::PeerEngine;
using peers::PeerJoint;
using peers::PeerJointKind;
using peers::PeerScene;
using Clock = std::chrono::steady_clock;

double milliseconds_since(const Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A stand-in for a World that only records what scenes:: adds, so that every engine gets the
// bodies of the one scene definition.
struct SceneRecorder {
  using Scalar = double;
  std::vector<BodyDesc<double>> bodies;
  void reserve(std::size_t n) { bodies.reserve(n); }
  std::vector<PeerJoint> joints;
  BodyId add_body(const BodyDesc<double>& d) {
    bodies.push_back(d);
    return BodyId{static_cast<BodyIndex>(bodies.size() - 1), 0};
  }
  JointId add_joint(const HingeJoint<double>& j) {
    if (j.limits || j.motor) throw InvalidArgument("the peer programs translate hinges without limits or motors");
    return record({PeerJointKind::hinge, j.body_a.index, index_of(j.body_b), j.anchor_a, j.anchor_b, j.axis_a.normalized(),
                   j.axis_b.normalized(), 0});
  }
  JointId add_joint(const BallJoint<double>& j) {
    return record({PeerJointKind::ball, j.body_a.index, index_of(j.body_b), j.anchor_a, j.anchor_b, {}, {}, 0});
  }
  JointId add_joint(const DistanceJoint<double>& j) {
    if (j.spring) throw InvalidArgument("the peer programs translate rigid distance joints, not springs");
    PeerJoint p{PeerJointKind::distance, j.body_a.index, index_of(j.body_b), j.anchor_a, j.anchor_b, {}, {}, 0};
    p.length = j.length ? *j.length : (anchor_a_world(p) - anchor_b_world(p)).norm();
    return record(p);
  }

 private:
  static std::optional<std::size_t> index_of(const std::optional<BodyId>& b) {
    return b ? std::optional<std::size_t>(b->index) : std::nullopt;
  }
  [[nodiscard]] Vec3<double> anchor_a_world(const PeerJoint& j) const {
    return bodies[j.body_a].position + bodies[j.body_a].orientation * j.anchor_a;
  }
  [[nodiscard]] Vec3<double> anchor_b_world(const PeerJoint& j) const {
    return j.body_b ? Vec3<double>(bodies[*j.body_b].position + bodies[*j.body_b].orientation * j.anchor_b) : j.anchor_b;
  }
  JointId record(const PeerJoint& j) {
    joints.push_back(j);
    return JointId{static_cast<std::uint32_t>(joints.size() - 1), 0};
  }
};

// The part of World's interface that scenes::measure_pendulum and the chain's energy use, over a
// peer engine: every engine is measured by the same code as rigid. Energies and joint errors
// are computed from the engine's poses and velocities and the scene's own mass properties, so
// that each engine is held to the same geometric measure (rigid's max_joint_error is the same
// quantity: the distance between the two anchors, or the rod's length error; the angle error is
// the angle between a hinge's two axes).
class EngineAsWorld {
 public:
  using Scalar = double;
  struct Settings {
    Vec3<double> gravity;
  };
  struct State {
    Vec3<double> x_world;
  };
  struct Diagnostics {
    double max_joint_error = 0;        // after the last step (m)
    double max_joint_angle_error = 0;  // after the last step (rad)
  };

  EngineAsWorld(PeerEngine& engine, const PeerScene& scene) : engine_(engine), scene_(scene) {
    settings_.gravity = scene.gravity;
    engine_.build(scene_);
  }

  // h is the scene's step; the engines are built with it.
  void step(double h) {
    const auto t0 = Clock::now();
    engine_.step();
    step_ms_ += milliseconds_since(t0);
    ++steps_;
    time_ += h;
    measure_joints();
  }

  [[nodiscard]] const Settings& settings() const { return settings_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] State state(BodyId id) const { return {engine_.motion(id.index).x}; }
  [[nodiscard]] const Diagnostics& diagnostics() const { return diagnostics_; }
  // The engine's own step calls only, without the measurements.
  [[nodiscard]] double ms_per_step() const { return steps_ > 0 ? step_ms_ / double(steps_) : 0.0; }

  [[nodiscard]] double kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < scene_.bodies.size(); ++i) {
      const BodyDesc<double>& d = scene_.bodies[i];
      if (d.type != BodyType::dynamic) continue;
      const BodyMotion m = engine_.motion(i);
      const Vec3<double> w_body = m.R.transpose() * m.w;
      e += 0.5 * d.mass->mass() * m.v.squaredNorm() + 0.5 * w_body.dot(d.mass->I_body() * w_body);
    }
    return e;
  }
  [[nodiscard]] double potential_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < scene_.bodies.size(); ++i)
      if (scene_.bodies[i].type == BodyType::dynamic) e -= scene_.bodies[i].mass->mass() * scene_.gravity.dot(engine_.motion(i).x);
    return e;
  }

 private:
  void measure_joints() {
    diagnostics_ = {};
    for (const PeerJoint& j : scene_.joints) {
      const BodyMotion a = engine_.motion(j.body_a);
      const Vec3<double> pa = a.x + a.R * j.anchor_a;
      Vec3<double> pb = j.anchor_b;
      Mat3<double> Rb = Mat3<double>::Identity();
      if (j.body_b) {
        const BodyMotion b = engine_.motion(*j.body_b);
        pb = b.x + b.R * j.anchor_b;
        Rb = b.R;
      }
      const double gap = (pa - pb).norm();
      diagnostics_.max_joint_error =
          std::max(diagnostics_.max_joint_error, j.kind == PeerJointKind::distance ? std::abs(gap - j.length) : gap);
      if (j.kind == PeerJointKind::hinge) {
        const Vec3<double> ua = a.R * j.axis_a, ub = Rb * j.axis_b;
        diagnostics_.max_joint_angle_error = std::max(diagnostics_.max_joint_angle_error, std::atan2(ua.cross(ub).norm(), ua.dot(ub)));
      }
    }
  }

  PeerEngine& engine_;
  const PeerScene& scene_;
  Settings settings_;
  Diagnostics diagnostics_;
  double time_ = 0, step_ms_ = 0;
  long long steps_ = 0;
};

struct Options {
  std::string scene, variant, shape = "sphere", joint = "hinge", sleep = "on";
  double dt = 0, time = 0, height = 1, radius = 0.1, restitution = 0.5;
  double length = 1, amplitude = 90, bob_radius = 0.01, link_length = 0.1, end_mass = 0;
  long long steps = 0;
  int grid = 10, boxes = 10, repeat = 3, links = 20;
  bool json = false;
};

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
  PeerScene scene{rec.bodies, Vec3<double>(0, 0, -9.81), opt.dt, opt.sleep == "on", {}};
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
  // As the example pile: the median over the last tenth of the steps.
  const std::size_t tenth = std::max<std::size_t>(1, ms.size() / 10);
  j["ms_per_step_end"] = bench::median(std::vector<double>(ms.end() - std::ptrdiff_t(tenth), ms.end()));
  j["sleep"] = opt.sleep;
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
  PeerScene scene{rec.bodies, Vec3<double>(0, 0, -9.81), opt.dt, false, {}};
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
  const Vec3<double> d = engine.motion(ids.back().index).x - rec.bodies[ids.back().index].position;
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
  PeerScene scene{rec.bodies, Vec3<double>(0, 0, -9.81), opt.dt, true, {}};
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
    const BodyMotion m = engine.motion(ball.index);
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

// The pendulum of the `pendulum` example (scenes::pendulum, scenes::measure_pendulum), with the
// same JSON keys.
nlohmann::json run_pendulum(PeerEngine& engine, const Options& opt) {
  SceneRecorder rec;
  const scenes::PendulumJoint kind = scenes::pendulum_joint_named(opt.joint);
  const double amplitude = opt.amplitude * std::numbers::pi / 180, L = opt.length;
  const scenes::Pendulum p = scenes::pendulum(rec, kind, L, amplitude, opt.bob_radius);
  const PeerScene scene{rec.bodies, Vec3<double>(0, 0, -9.81), opt.dt, false, rec.joints};
  EngineAsWorld world(engine, scene);
  const double g = -scene.gravity.z();
  const double exact = scenes::pendulum_period(scenes::pendulum_inertia_over_mass(kind, L, opt.bob_radius), L, g, amplitude,
                                               [](double m, double mc) { return elliptic_K(m, mc); });
  const auto run = scenes::measure_pendulum(world, p, L, opt.dt, opt.time, [](const EngineAsWorld&) {});
  if (run.periods < 1) throw InvalidArgument("the run is too short to measure a period: give a longer --time");
  nlohmann::json j;
  j["period"] = run.period;
  j["exact_period"] = exact;
  j["period_rel_error"] = run.period / exact - 1;
  j["energy_rel_drift"] = run.energy_drift;
  j["max_joint_error"] = run.joint_error;
  j["max_joint_angle_error"] = run.joint_angle_error;
  j["periods_measured"] = run.periods;
  j["joint"] = opt.joint;
  j["length"] = L;
  j["amplitude_deg"] = opt.amplitude;
  j["steps"] = static_cast<long long>(std::llround(opt.time / opt.dt));
  j["ms_per_step"] = world.ms_per_step();
  return j;
}

// The chain of the `chain` example (scenes::chain), with the same JSON keys and the same energy:
// kinetic + potential measured from the chain hanging straight down at rest.
nlohmann::json run_chain(PeerEngine& engine, const Options& opt) {
  SceneRecorder rec;
  scenes::chain(rec, opt.links, opt.link_length, opt.end_mass);
  const PeerScene scene{rec.bodies, Vec3<double>(0, 0, -9.81), opt.dt, false, rec.joints};
  EngineAsWorld world(engine, scene);
  const double hanging = scenes::chain_hanging_energy(opt.links, opt.link_length, opt.end_mass, -scene.gravity.z());
  const auto energy = [&] { return world.kinetic_energy() + world.potential_energy() - hanging; };
  const double E0 = energy();
  double drift = 0, joint_error = 0, angle_error = 0;
  const auto steps = static_cast<long long>(std::llround(opt.time / opt.dt));
  for (long long i = 0; i < steps; ++i) {
    world.step(opt.dt);
    drift = std::max(drift, std::abs(energy() - E0) / E0);
    joint_error = std::max(joint_error, world.diagnostics().max_joint_error);
    angle_error = std::max(angle_error, world.diagnostics().max_joint_angle_error);
  }
  nlohmann::json j;
  j["max_joint_error"] = joint_error;
  j["max_joint_angle_error"] = angle_error;
  j["energy_rel_drift"] = drift;
  j["ms_per_step"] = world.ms_per_step();
  j["links"] = opt.links;
  j["link_length"] = opt.link_length;
  j["end_mass"] = opt.end_mass;
  j["steps"] = steps;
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
  const PeerScene scene{{d}, Vec3<double>(0, 0, -p.gravity), opt.dt, false, {}};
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
  std::vector<std::string> scene_names{"pile", "stack", "bounce", "pendulum", "chain"};
  for (const auto& p : bench::free_body_problems) scene_names.emplace_back(p.name);
  app.add_option("--scene", opt.scene, "pile|stack|bounce|pendulum|chain|racket|thin|projectile")->required()->check(CLI::IsMember(scene_names));
  app.add_option("--variant", opt.variant, "engine settings (default: the first of --help's list)")->check(CLI::IsMember(peer.variants));
  app.add_option("--dt", opt.dt, "time step (s); default 1/240 (pile, bounce, pendulum), 1/60 (stack, chain), 1e-3 (free bodies)")
      ->check(CLI::PositiveNumber);
  app.add_option("--steps", opt.steps, "pile: steps (default 1200)")->check(CLI::Range(1LL, 100000000LL));
  app.add_option("--time", opt.time, "stack, bounce, pendulum, chain: simulated time (s; default 10, 5, 100, 10)")->check(CLI::PositiveNumber);
  app.add_option("--shape", opt.shape, "pile: sphere|box")->check(CLI::IsMember({"sphere", "box"}));
  app.add_option("--grid", opt.grid, "pile: bodies per side (default 10)")->check(CLI::Range(1, 100));
  app.add_option("--sleep", opt.sleep, "pile: on|off, whether the engine may put resting bodies to sleep (default on)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--boxes", opt.boxes, "stack: boxes (default 10)")->check(CLI::Range(1, 1000));
  app.add_option("--height", opt.height, "bounce: drop height of the lowest point (m, default 1)")->check(CLI::PositiveNumber);
  app.add_option("--radius", opt.radius, "bounce: radius (m, default 0.1)")->check(CLI::PositiveNumber);
  app.add_option("--restitution", opt.restitution, "bounce: restitution (default 0.5)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--length", opt.length, "pendulum: pivot to the bob's centre (m, default 1)")->check(CLI::PositiveNumber);
  app.add_option("--amplitude", opt.amplitude, "pendulum: release angle from the vertical (degrees, default 90)")
      ->check(CLI::Range(0.0, 179.999) & CLI::PositiveNumber);
  app.add_option("--joint", opt.joint, "pendulum: hinge|ball|distance (default hinge)")
      ->check(CLI::IsMember({"hinge", "ball", "distance"}));
  app.add_option("--bob-radius", opt.bob_radius, "pendulum: the bob's radius (m, default 0.01)")->check(CLI::PositiveNumber);
  app.add_option("--links", opt.links, "chain: number of links (default 20)")->check(CLI::Range(1, 100000));
  app.add_option("--link-length", opt.link_length, "chain: hinge to hinge (m, default 0.1)")->check(CLI::PositiveNumber);
  app.add_option("--end-mass", opt.end_mass, "chain: a sphere of this mass hinged at the end (kg, default 0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--repeat", opt.repeat, "free bodies: timed runs, the median is reported (default 3)")->check(CLI::Range(1, 1000));
  app.add_flag("--json", opt.json, "print one JSON object");
  std::string variants;
  for (const auto& v : peer.variants) variants += (variants.empty() ? "" : ", ") + v;
  app.footer("variants: " + variants + "\nprecision: " + peer.precision);
  CLI11_PARSE(app, argc, argv);
  if (opt.variant.empty()) opt.variant = peer.variants.front();
  const bench::FreeBodyProblem* problem = bench::find_free_body_problem(opt.scene);
  if (opt.dt == 0) opt.dt = opt.scene == "stack" || opt.scene == "chain" ? 1.0 / 60.0 : problem ? 1e-3 : 1.0 / 240.0;
  if (opt.steps == 0) opt.steps = 1200;
  if (opt.time == 0) opt.time = opt.scene == "pendulum" ? 100.0 : opt.scene == "stack" || opt.scene == "chain" ? 10.0 : 5.0;
  try {
    const auto engine = peers::make_peer_engine(opt.variant);
    nlohmann::json j = opt.scene == "pile"    ? run_pile(*engine, opt)
                       : opt.scene == "stack" ? run_stack(*engine, opt)
                       : opt.scene == "bounce" ? run_bounce(*engine, opt)
                       : opt.scene == "pendulum" ? run_pendulum(*engine, opt)
                       : opt.scene == "chain" ? run_chain(*engine, opt)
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
