// work_precision: run time against error for every integrator, orientation representation and
// scalar on the free-body problems of free_body_problems.hpp (issue 6). Prints one JSON object:
//   points:           one per problem, integrator, representation, scalar and step size, with the
//                     wall and thread CPU time of the step loop per simulated second (medians
//                     of >= 3 runs, cpu_clock.hpp) and
//                     the errors at the end against the closed-form solution
//   reference_check:  the closed-form reference (torque_free_solution.hpp, long double) against
//                     an independent long double RK4 run at small steps on the racket problem:
//                     the two must agree to far below any error the sweep plots
//
//   work_precision [--problem racket|thin|projectile]... [--integrator NAME]...
//                  [--scalar double|float]... [--rotation matrix|quaternion]...
//                  [--steps K] [--min-time S] [--reference-check yes|no]
// The peers' points come from benchmarks/peers/ (same problems, same error measures); the
// bouncing ball's from the bounce example. tools/bench/run_all.sh runs them all and plots.

#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sweep.hpp"

namespace rigid::bench {
extern template void sweep<MatrixOrientation<double>>(const SweepRequest&, const std::string&, const std::string&, std::vector<SweepPoint>&);
extern template void sweep<QuaternionOrientation<double>>(const SweepRequest&, const std::string&, const std::string&, std::vector<SweepPoint>&);
extern template void sweep<MatrixOrientation<float>>(const SweepRequest&, const std::string&, const std::string&, std::vector<SweepPoint>&);
extern template void sweep<QuaternionOrientation<float>>(const SweepRequest&, const std::string&, const std::string&, std::vector<SweepPoint>&);
}  // namespace rigid::bench

namespace {

using namespace rigid;
using namespace rigid::bench;

// Classic RK4 in long double at dt and dt / 2 (so its own convergence shows), compared with the
// closed form; on the racket body RK4's error is about 5e-5 rad at 1e-3 s (fourth order), so at
// 2e-5 s it is below 1e-11 rad and what remains is round-off in long double.
nlohmann::json reference_check() {
  using L = long double;
  using O = MatrixOrientation<L>;
  const FreeBodyProblem& p = *find_free_body_problem("racket");
  const ExactAnswer exact = exact_answer(p);
  const MassProperties<L> m = problem_mass<L>(p);
  const TorqueFreeSolution<L> closed(m.I_body().diagonal(), as_vec<L>(p.omega_body0));
  nlohmann::json out = nlohmann::json::array();
  for (const double dt : {4e-5, 2e-5}) {
    State<O> s = make_state<O>(m, Vec3<L>::Zero(), O::identity(), Vec3<L>::Zero(), as_vec<L>(p.omega_body0));
    const auto steps = static_cast<long long>(std::llround(p.duration / dt));
    integrate_steps(RungeKutta4{}, s, m, L(0), L(dt), steps, NoForces{});
    const L t = L(p.duration);
    const L angle = so3_angle_between<L>(closed.orientation(t), s.R_wb());
    const Vec3<L> w = angular_velocity_body(m, s);
    const L omega_rel = (w - closed.angular_velocity_body(t)).norm() / closed.angular_velocity_body(t).norm();
    out.push_back({{"problem", p.name},
                   {"integrator", "rk4"},
                   {"scalar", "long double"},
                   {"dt", dt},
                   {"steps", steps},
                   {"angle_rad_vs_closed_form", double(angle)},
                   {"omega_rel_vs_closed_form", double(omega_rel)},
                   {"energy_rel_drift", double(std::abs(kinetic_energy(m, s) - L(exact.energy0)) / L(exact.energy0))}});
  }
  return out;
}

nlohmann::json to_json(const SweepPoint& p) {
  return {{"problem", p.problem},
          {"integrator", p.integrator},
          {"rotation", p.rotation},
          {"scalar", p.scalar},
          {"dt", p.dt},
          {"steps", p.steps},
          {"runs", p.runs},
          {"wall_seconds_per_simulated_second", p.wall_per_simulated_second},
          {"cpu_seconds_per_simulated_second", p.cpu_per_simulated_second},
          {"angle_error_rad", p.errors.angle_rad},
          {"omega_rel_error", p.errors.omega_rel},
          {"energy_rel_drift", p.errors.energy_rel_drift},
          {"momentum_rel_drift", p.errors.momentum_rel_drift},
          {"position_error", p.errors.position_error}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"work_precision: error against run time for every integrator on exact free-body problems"};
  std::vector<std::string> problems, scalars, rotations, integrators;
  std::vector<std::string> problem_names;
  for (const auto& p : free_body_problems) problem_names.emplace_back(p.name);
  SweepRequest request;
  std::string reference = "yes";
  app.add_option("--problem", problems, "racket|thin|projectile (default all; repeatable)")->check(CLI::IsMember(problem_names));
  app.add_option("--integrator", request.integrators, "integrator name (default all; repeatable)")
      ->check(CLI::IsMember(examples::integrator_names()));
  app.add_option("--scalar", scalars, "double|float (default both)")->check(CLI::IsMember({"double", "float"}));
  app.add_option("--rotation", rotations, "matrix|quaternion (default both)")->check(CLI::IsMember({"matrix", "quaternion"}));
  app.add_option("--steps", request.step_count, "step sizes per problem, largest first (default 8)")->check(CLI::Range(1, 8));
  app.add_option("--min-time", request.min_time, "seconds of timed runs per point, at least 3 runs (default 0.05)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--reference-check", reference, "yes|no: long double RK4 against the closed form (default yes)")
      ->check(CLI::IsMember({"yes", "no"}));
  CLI11_PARSE(app, argc, argv);
  if (problems.empty()) problems = problem_names;
  if (scalars.empty()) scalars = {"double", "float"};
  if (rotations.empty()) rotations = {"matrix", "quaternion"};
  for (const auto& name : problems) request.problems.push_back(find_free_body_problem(name));
  const auto wanted = [](const std::vector<std::string>& list, const char* v) {
    return std::find(list.begin(), list.end(), v) != list.end();
  };
  try {
    std::vector<SweepPoint> points;
    if (wanted(scalars, "double") && wanted(rotations, "matrix")) sweep<MatrixOrientation<double>>(request, "matrix", "double", points);
    if (wanted(scalars, "double") && wanted(rotations, "quaternion"))
      sweep<QuaternionOrientation<double>>(request, "quaternion", "double", points);
    if (wanted(scalars, "float") && wanted(rotations, "matrix")) sweep<MatrixOrientation<float>>(request, "matrix", "float", points);
    if (wanted(scalars, "float") && wanted(rotations, "quaternion"))
      sweep<QuaternionOrientation<float>>(request, "quaternion", "float", points);
    nlohmann::json j;
    j["points"] = nlohmann::json::array();
    for (const auto& p : points) j["points"].push_back(to_json(p));
    nlohmann::json described = nlohmann::json::array();
    for (const auto* p : request.problems) described.push_back({{"name", p->name}, {"description", p->description}});
    j["problems"] = described;
    if (reference == "yes") j["reference_check"] = reference_check();
    std::cout << j.dump(1) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "work_precision: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
