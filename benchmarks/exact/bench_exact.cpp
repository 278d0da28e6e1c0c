// ns per step of one body in double for exact-free, exact-free-kick, split2 and split4, with
// the classical RK4 from the same library as the yardstick. The body is the 1 x 2 x 3 m box
// spun near its middle axis (the tennis racket); principal axes unless the name says
// "rotated_axes" (then I_body is non-diagonal and each step diagonalises it).
//
//   bench_exact_integrators --benchmark_filter=Matrix --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "rigid/integrate/exact_free.hpp"
#include "rigid/integrate/runge_kutta.hpp"
#include "rigid/integrate/splitting.hpp"

namespace {

using namespace rigid;
using T = double;

MassProperties<T> body(bool rotated_axes) {
  const MassProperties<T> box = MassProperties<T>::solid_box(T(1), Vec3<T>(1, 2, 3));
  if (!rotated_axes) return box;
  const Mat3<T> Q = so3_exp<T>(Vec3<T>(0.4, 0.1, -0.7));
  return MassProperties<T>(T(1), Q * box.I_body() * Q.transpose());
}

template <typename I, typename O, typename F>
void step_loop(benchmark::State& bench, bool rotated_axes, const F& forces) {
  const MassProperties<T> m = body(rotated_axes);
  State<O> s = make_state<O>(m, Vec3<T>::Zero(), O::identity(), Vec3<T>(1, 0, 2), Vec3<T>(0.02, 10, 0.02));
  const I integrator;
  const T h = 1e-3;
  T t = 0;
  for (auto _ : bench) {
    integrator.step(s, m, t, h, forces);
    t += h;
    benchmark::DoNotOptimize(s);
  }
  bench.SetItemsProcessed(bench.iterations());
}

template <typename I, typename O>
void free_body(benchmark::State& bench) {
  step_loop<I, O>(bench, false, NoForces{});
}
template <typename I, typename O>
void free_body_rotated_axes(benchmark::State& bench) {
  step_loop<I, O>(bench, true, NoForces{});
}
// Gravity and a force at a body point (so a torque): two load evaluations a step (split4: four).
template <typename I, typename O>
void with_torque(benchmark::State& bench) {
  ForceSet<O> loads;
  loads.add_force_at_body_point(Vec3<T>(0.3, 0, -1), Vec3<T>(0.5, 0.2, 0));
  step_loop<I, O>(bench, false, loads);
}

using M = MatrixOrientation<T>;
using Q = QuaternionOrientation<T>;

BENCHMARK_TEMPLATE(free_body, ExactFree, M)->Name("Matrix/exact-free");
BENCHMARK_TEMPLATE(free_body, Split2, M)->Name("Matrix/split2");
BENCHMARK_TEMPLATE(free_body, Split4, M)->Name("Matrix/split4");
BENCHMARK_TEMPLATE(free_body, RungeKutta4, M)->Name("Matrix/rk4");
BENCHMARK_TEMPLATE(free_body, ExactFree, Q)->Name("Quaternion/exact-free");
BENCHMARK_TEMPLATE(free_body, Split2, Q)->Name("Quaternion/split2");
BENCHMARK_TEMPLATE(free_body, Split4, Q)->Name("Quaternion/split4");
BENCHMARK_TEMPLATE(free_body, RungeKutta4, Q)->Name("Quaternion/rk4");
BENCHMARK_TEMPLATE(free_body_rotated_axes, ExactFree, M)->Name("Matrix/exact-free/rotated_axes");
BENCHMARK_TEMPLATE(free_body_rotated_axes, Split2, M)->Name("Matrix/split2/rotated_axes");
BENCHMARK_TEMPLATE(with_torque, ExactFreeKick, M)->Name("Matrix/exact-free-kick/torque");
BENCHMARK_TEMPLATE(with_torque, Split2, M)->Name("Matrix/split2/torque");
BENCHMARK_TEMPLATE(with_torque, Split4, M)->Name("Matrix/split4/torque");
BENCHMARK_TEMPLATE(with_torque, RungeKutta4, M)->Name("Matrix/rk4/torque");

}  // namespace

BENCHMARK_MAIN();
