// spin: a free rigid body from the command line. Torque-free motion (no gravity, no torque)
// from R(0) = identity and a body-frame angular velocity, with any integrator, orientation
// representation and scalar the library offers; prints what it measured.
//
// --gltf FILE.glb records the measured run (not the timed one) as an animated glTF: the body is
// drawn as its box (--box), or with --inertia as the solid box of the same mass and principal
// moments (sides sqrt(6 (I_j + I_k - I_i) / m), the solid-box formula inverted). An orientation
// that was let drift (--reorthonormalize no) is drawn as the rotation of its normalised
// quaternion.

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/integrator_names.hpp"
#include "common/recording_options.hpp"

namespace {

using namespace rigid;

struct Options {
  std::vector<double> inertia, box, omega;
  double mass = 1.0;
  double dt = 0.0, time = 0.0;
  std::string integrator = "rk4", rotation = "matrix", reorthonormalize = "yes", scalar = "double";
  std::string csv;
  long long every = 1;
  int newton_iterations = 1;  // gyroscopic-implicit-euler only
  bool json = false;
  examples::RecordingOptions record;
};

struct Outcome {
  long long steps = 0;
  double wall_seconds = 0;
  Vec4<double> final_quaternion;  // w, x, y, z
  Vec3<double> final_omega_body;
  double energy0 = 0, energy_rel_drift = 0, momentum_rel_drift = 0, max_orthonormality_error = 0;
};

// The run is split into n steps of dt and, if T is not a multiple of dt, one last shorter
// step that lands exactly on T.
struct Schedule {
  long long full_steps;
  double last_step;  // 0 if none
};
Schedule schedule(double dt, double time) {
  const auto n = static_cast<long long>(std::floor(time / dt * (1 + 1e-12)));
  const double rest = time - double(n) * dt;
  return {n, rest > 1e-12 * time ? rest : 0.0};
}

// The box the body is drawn as (see the header comment); a side the triangle inequality
// makes zero (a thin plate) is drawn 1 % of the largest one thick.
template <typename T>
Box<T> drawn_box(const Options& opt) {
  if (!opt.box.empty()) return Box<T>(T(opt.box[0]), T(opt.box[1]), T(opt.box[2]));
  const double I1 = opt.inertia[0], I2 = opt.inertia[1], I3 = opt.inertia[2];
  Vec3<double> sides(std::sqrt(std::max(0.0, 6 * (I2 + I3 - I1) / opt.mass)),
                     std::sqrt(std::max(0.0, 6 * (I1 + I3 - I2) / opt.mass)),
                     std::sqrt(std::max(0.0, 6 * (I1 + I2 - I3) / opt.mass)));
  sides = sides.cwiseMax(0.01 * sides.maxCoeff());
  return Box<T>(sides.cast<T>());
}

template <typename T, typename O>
Pose<T> drawn_pose(const State<O>& s) {
  return {s.x_world, Quat<T>(s.R_wb()).normalized().toRotationMatrix()};
}

template <typename T, typename O, typename I>
Outcome run(const Options& opt, const MassProperties<T>& m, I integrator) {
  integrator.projection = opt.reorthonormalize == "yes" ? Projection::after_step : Projection::none;
  if constexpr (requires { integrator.newton_iterations; }) integrator.newton_iterations = opt.newton_iterations;
  const Vec3<T> w0(T(opt.omega[0]), T(opt.omega[1]), T(opt.omega[2]));
  const State<O> s0 = make_state<O>(m, Vec3<T>::Zero(), O::identity(), Vec3<T>::Zero(), w0);
  const Schedule plan = schedule(opt.dt, opt.time);
  const T h = T(opt.dt);

  // The timed run: the step loop alone, nothing measured inside it.
  State<O> s = s0;
  const auto start = std::chrono::steady_clock::now();
  T t = integrate_steps(integrator, s, m, T(0), h, plan.full_steps, NoForces{});
  if (plan.last_step > 0) integrator.step(s, m, t, T(plan.last_step), NoForces{});
  const auto stop = std::chrono::steady_clock::now();

  // The measured run: the same steps again (the library is deterministic), with diagnostics.
  Outcome out;
  out.steps = plan.full_steps + (plan.last_step > 0 ? 1 : 0);
  out.wall_seconds = std::chrono::duration<double>(stop - start).count();
  std::ofstream csv;
  if (!opt.csv.empty()) {
    csv.open(opt.csv);
    if (!csv) throw std::runtime_error("cannot write CSV file " + opt.csv);
    csv.precision(17);
    csv << "t,qw,qx,qy,qz,w1,w2,w3,energy,Lx,Ly,Lz\n";
  }
  auto write_row = [&](T time, const State<O>& state) {
    if (!csv.is_open()) return;
    const Quat<T> q = state.q_wb();
    const Vec3<T> w = angular_velocity_body(m, state);
    csv << double(time) << ',' << double(q.w()) << ',' << double(q.x()) << ',' << double(q.y()) << ','
        << double(q.z()) << ',' << double(w.x()) << ',' << double(w.y()) << ',' << double(w.z()) << ','
        << double(kinetic_energy(m, state)) << ',' << double(state.L_world.x()) << ','
        << double(state.L_world.y()) << ',' << double(state.L_world.z()) << '\n';
  };
  examples::require_gltf_writable(opt.record.gltf);
  std::optional<io::Recording> rec;
  if (!opt.record.gltf.empty()) {
    rec.emplace(opt.record.fps);
    const Shape<T> box{drawn_box<T>(opt)};
    rec->add_body(std::string("spin: the body"), BodyType::dynamic, &box, drawn_pose<T>(s0));
    rec->add_frame(0.0, std::vector{drawn_pose<T>(s0)});
  }
  auto record = [&](T time, const State<O>& state) {
    if (rec && rec->due(double(time))) rec->add_frame(double(time), std::vector{drawn_pose<T>(state)});
  };
  State<O> d = s0;
  const T E0 = kinetic_energy(m, d);
  const Vec3<T> L0 = d.L_world;
  T max_drift = O::drift(d.orientation);
  write_row(T(0), d);
  for (long long i = 0; i < plan.full_steps; ++i) {
    integrator.step(d, m, T(i) * h, h, NoForces{});
    max_drift = std::max(max_drift, O::drift(d.orientation));
    if ((i + 1) % opt.every == 0) write_row(T(i + 1) * h, d);
    record(T(i + 1) * h, d);
  }
  if (plan.last_step > 0) {
    integrator.step(d, m, T(plan.full_steps) * h, T(plan.last_step), NoForces{});
    max_drift = std::max(max_drift, O::drift(d.orientation));
  }
  if (rec) {
    rec->add_final_frame(opt.time, std::vector{drawn_pose<T>(d)});
    examples::write_gltf(*rec, opt.record.gltf);
  }
  if (plan.last_step > 0 || plan.full_steps % opt.every != 0) write_row(T(opt.time), d);
  if (!(d == s)) throw std::logic_error("the measured run differs from the timed run: not deterministic");

  const Quat<T> q = d.q_wb();
  out.final_quaternion = Vec4<double>(double(q.w()), double(q.x()), double(q.y()), double(q.z()));
  out.final_omega_body = angular_velocity_body(m, d).template cast<double>();
  out.energy0 = double(E0);
  out.energy_rel_drift = double(std::abs(kinetic_energy(m, d) - E0) / E0);
  out.momentum_rel_drift = double((d.L_world - L0).norm() / L0.norm());
  out.max_orthonormality_error = double(max_drift);
  return out;
}

template <typename T>
Outcome dispatch_scalar(const Options& opt) {
  const MassProperties<T> m =
      opt.box.empty()
          ? MassProperties<T>::from_principal(T(opt.mass), Vec3<T>(T(opt.inertia[0]), T(opt.inertia[1]), T(opt.inertia[2])))
          : MassProperties<T>::solid_box(T(opt.mass), Vec3<T>(T(opt.box[0]), T(opt.box[1]), T(opt.box[2])));
  std::optional<Outcome> out;
  examples::with_integrator(opt.integrator, [&](auto integrator) {
    if (opt.rotation == "matrix")
      out = run<T, MatrixOrientation<T>>(opt, m, integrator);
    else
      out = run<T, QuaternionOrientation<T>>(opt, m, integrator);
  });
  return *out;
}

std::string join(const std::vector<std::string>& names) {
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"spin: torque-free motion of one rigid body, R(0) = identity"};
  auto* inertia = app.add_option("--inertia", opt.inertia, "principal moments I1,I2,I3 (kg m^2)")
                      ->delimiter(',')->expected(3)->check(CLI::PositiveNumber);
  auto* box = app.add_option("--box", opt.box, "solid box side lengths A,B,C (m) along body x, y, z")
                  ->delimiter(',')->expected(3)->check(CLI::PositiveNumber);
  inertia->excludes(box);
  box->excludes(inertia);
  app.add_option("--mass", opt.mass, "mass (kg), default 1")->check(CLI::PositiveNumber);
  app.add_option("--omega", opt.omega, "initial angular velocity W1,W2,W3 in the body frame (rad/s)")
      ->delimiter(',')->expected(3)->required();
  app.add_option("--dt", opt.dt, "step (s)")->required()->check(CLI::PositiveNumber);
  app.add_option("--time", opt.time, "duration (s)")->required()->check(CLI::PositiveNumber);
  const auto names = examples::integrator_names();
  app.add_option("--integrator", opt.integrator, "one of: " + join(names) + " (default rk4)")
      ->check(CLI::IsMember(names));
  app.add_option("--rotation", opt.rotation, "matrix|quaternion (default matrix)")
      ->check(CLI::IsMember({"matrix", "quaternion"}));
  app.add_option("--reorthonormalize", opt.reorthonormalize,
                 "yes|no (default yes; no lets R or q drift, to measure it)")
      ->check(CLI::IsMember({"yes", "no"}));
  app.add_option("--scalar", opt.scalar, "float|double|long-double (default double)")
      ->check(CLI::IsMember({"float", "double", "long-double"}));
  auto* csv = app.add_option("--csv", opt.csv, "write rows t,qw,qx,qy,qz,w1,w2,w3,energy,Lx,Ly,Lz");
  app.add_option("--every", opt.every, "write every N-th step to the CSV (default 1)")
      ->check(CLI::PositiveNumber)->needs(csv);
  auto* newton = app.add_option("--newton-iterations", opt.newton_iterations,
                                "gyroscopic-implicit-euler: at most N Newton steps of the implicit solve "
                                "(default 1, Catto's; more keep a fast thin body's energy from rising)")
                     ->check(CLI::Range(1, 100));
  app.add_flag("--json", opt.json, "print one JSON object on stdout");
  examples::add_recording_options(app, opt.record, "");
  CLI11_PARSE(app, argc, argv);

  if (newton->count() > 0 && opt.integrator != "gyroscopic-implicit-euler") {
    std::cerr << "spin: --newton-iterations goes with --integrator gyroscopic-implicit-euler, not " << opt.integrator
              << "\n";
    return 2;
  }
  if (opt.inertia.empty() && opt.box.empty()) {
    std::cerr << "spin: give the body as --inertia I1,I2,I3 or --box A,B,C\n";
    return 2;
  }
  if (opt.mass != 1.0 && !opt.inertia.empty()) {
    std::cerr << "spin: --mass goes with --box; with --inertia the moments are given directly\n";
    return 2;
  }

  Outcome out;
  try {
    if (opt.scalar == "float")
      out = dispatch_scalar<float>(opt);
    else if (opt.scalar == "double")
      out = dispatch_scalar<double>(opt);
    else
      out = dispatch_scalar<long double>(opt);
  } catch (const std::exception& e) {
    std::cerr << "spin: " << e.what() << '\n';
    return 1;
  }

  if (opt.json) {
    nlohmann::json j;
    j["integrator"] = opt.integrator;
    if (opt.integrator == "gyroscopic-implicit-euler") j["newton_iterations"] = opt.newton_iterations;
    j["rotation"] = opt.rotation;
    j["scalar"] = opt.scalar;
    j["reorthonormalize"] = opt.reorthonormalize == "yes";
    j["dt"] = opt.dt;
    j["time"] = opt.time;
    j["steps"] = out.steps;
    j["wall_seconds"] = out.wall_seconds;
    j["ns_per_step"] = out.wall_seconds / double(out.steps) * 1e9;
    j["final_quaternion"] = {out.final_quaternion[0], out.final_quaternion[1], out.final_quaternion[2],
                             out.final_quaternion[3]};
    j["final_omega_body"] = {out.final_omega_body[0], out.final_omega_body[1], out.final_omega_body[2]};
    j["initial_energy"] = out.energy0;
    j["energy_rel_drift"] = out.energy_rel_drift;
    j["momentum_rel_drift"] = out.momentum_rel_drift;
    j["max_orthonormality_error"] = out.max_orthonormality_error;
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout.precision(10);
    std::cout << "integrator " << opt.integrator << ", rotation " << opt.rotation << ", scalar " << opt.scalar
              << ", reorthonormalize " << opt.reorthonormalize << '\n'
              << "steps                      " << out.steps << " of dt = " << opt.dt << " s to T = " << opt.time << " s\n"
              << "wall time (step loop)      " << out.wall_seconds << " s ("
              << out.wall_seconds / double(out.steps) * 1e9 << " ns per step)\n"
              << "final quaternion [w x y z] " << out.final_quaternion.transpose() << '\n'
              << "final omega (body, rad/s)  " << out.final_omega_body.transpose() << '\n'
              << "energy relative drift      " << out.energy_rel_drift << '\n'
              << "momentum relative drift    " << out.momentum_rel_drift << " (world L)\n"
              << "max ||R^T R - E||_F        " << out.max_orthonormality_error << '\n';
  }
  return 0;
}
