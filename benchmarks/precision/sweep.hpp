#pragma once
// One orientation representation's part of the work-precision sweep: every integrator of the
// examples' list on every requested free-body problem and step size, timed (the step loop
// alone, median of repeated runs) and compared with the exact answer. sweep<O> is defined
// here and instantiated once per representation and scalar in its own translation unit
// (sweep_<scalar>_<representation>.cpp), so the combinations compile in parallel.

#include <chrono>
#include <string>
#include <tuple>
#include <vector>

#include "common/integrator_names.hpp"
#include "cpu_clock.hpp"
#include "free_body_problems.hpp"

namespace rigid::bench {

struct SweepRequest {
  std::vector<const FreeBodyProblem*> problems;
  std::vector<std::string> integrators;  // empty: all
  std::size_t step_count = 8;            // the first step_count sizes of each problem
  double min_time = 0.05;                // s of timed runs per point (at least 3 runs)
};

struct SweepPoint {
  std::string problem, integrator, rotation, scalar;
  double dt = 0;
  long long steps = 0;
  int runs = 0;
  double wall_per_simulated_second = 0;  // median over the runs
  double cpu_per_simulated_second = 0;   // the same in thread CPU time
  FreeBodyErrors errors;
};

// Uniform gravity: a force m g through the centre of mass and no torque, so the rotation stays
// torque-free (and exact-free accepts it).
template <Scalar T>
struct UniformGravity {
  Vec3<T> g;
  template <OrientationRepresentation O>
  Wrench<T> operator()(T, const State<O>&, const MassProperties<T>& m) const {
    return {m.mass() * g, Vec3<T>::Zero()};
  }
};

template <typename I, typename O, typename F>
SweepPoint sweep_point(const FreeBodyProblem& p, const ExactAnswer& exact, double dt, double min_time, const F& forces) {
  using T = typename O::Scalar;
  using Clock = std::chrono::steady_clock;
  const MassProperties<T> m = problem_mass<T>(p);
  const State<O> s0 = make_state<O>(m, Vec3<T>::Zero(), O::identity(), as_vec<T>(p.velocity0), as_vec<T>(p.omega_body0));
  const auto steps = static_cast<long long>(std::llround(p.duration / dt));
  const I integrator;
  std::vector<double> wall, cpu;
  double total = 0;
  State<O> s = s0;
  while (wall.size() < 3 || (total < min_time && wall.size() < 1000)) {
    s = s0;
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    integrate_steps(integrator, s, m, T(0), T(dt), steps, forces);
    cpu.push_back(thread_cpu_seconds() - c0);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    wall.push_back(seconds);
    total += seconds;
  }
  FinalState end;
  end.x_world = s.x_world.template cast<double>();
  end.R_wb = s.R_wb().template cast<double>();
  end.omega_body = angular_velocity_body(m, s).template cast<double>();
  end.L_world = s.L_world.template cast<double>();
  SweepPoint out;
  out.problem = std::string(p.name);
  out.integrator = std::string(I::name);
  out.dt = dt;
  out.steps = steps;
  out.runs = int(wall.size());
  out.wall_per_simulated_second = median(wall) / p.duration;
  out.cpu_per_simulated_second = median(cpu) / p.duration;
  out.errors = free_body_errors(p, exact, end);
  return out;
}

template <typename O>
void sweep(const SweepRequest& request, const std::string& rotation, const std::string& scalar, std::vector<SweepPoint>& out) {
  using T = typename O::Scalar;
  for (const FreeBodyProblem* p : request.problems) {
    const ExactAnswer exact = exact_answer(*p);
    std::apply(
        [&](auto... integrators) {
          const auto one = [&](auto integrator) {
            using I = decltype(integrator);
            if (!request.integrators.empty() &&
                std::find(request.integrators.begin(), request.integrators.end(), I::name) == request.integrators.end())
              return;
            for (std::size_t k = 0; k < std::min(request.step_count, p->steps.size()); ++k) {
              SweepPoint point = p->gravity != 0
                  ? sweep_point<I, O>(*p, exact, p->steps[k], request.min_time, UniformGravity<T>{Vec3<T>(0, 0, T(-p->gravity))})
                  : sweep_point<I, O>(*p, exact, p->steps[k], request.min_time, NoForces{});
              point.rotation = rotation;
              point.scalar = scalar;
              out.push_back(std::move(point));
            }
          };
          (one(integrators), ...);
        },
        examples::Integrators{});
  }
}

}  // namespace rigid::bench
