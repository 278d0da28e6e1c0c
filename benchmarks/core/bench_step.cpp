// The step loop of free bodies: ns per body-step for each integrator, orientation
// representation and scalar, and the number of heap allocations the loop makes (counted by
// replacing the global operator new; it must be 0).
#include <benchmark/benchmark.h>

#include <vector>

#include "allocation_counter.hpp"
#include "rigid/core.hpp"

namespace {

using namespace rigid;

// N torque-free 1 x 2 x 3 boxes with different spins, stepped at h = 1 ms.
template <typename I, typename O>
void free_bodies(benchmark::State& bench) {
  using T = typename O::Scalar;
  const auto n = static_cast<std::size_t>(bench.range(0));
  const auto m = MassProperties<T>::solid_box(T(1), Vec3<T>(T(1), T(2), T(3)));
  std::vector<State<O>> states;
  states.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    states.push_back(make_state<O>(m, Vec3<T>::Zero(), O::identity(), Vec3<T>::Zero(),
                                   Vec3<T>(T(1) + T(i % 7), T(0.5), T(3) - T(i % 5))));
  const I integrator;
  const T h = T(1e-3);
  T t = 0;
  const long long before = rigid::testing::heap_allocations();
  for (auto _ : bench) {
    for (auto& s : states) integrator.step(s, m, t, h, NoForces{});
    t += h;
    benchmark::DoNotOptimize(states.data());
    benchmark::ClobberMemory();
  }
  const long long allocated = rigid::testing::heap_allocations() - before;
  bench.SetItemsProcessed(bench.iterations() * static_cast<long long>(n));
  bench.counters["ns_per_body_step"] =
      benchmark::Counter(double(bench.iterations()) * double(n), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  bench.counters["allocations"] = double(allocated);
  if (allocated != 0) bench.SkipWithError("the step loop allocated on the heap");
}

#define RIGID_FREE_BODY_BENCH(I, O) \
  BENCHMARK_TEMPLATE(free_bodies, I, O)->RangeMultiplier(10)->Range(1, 100000)->Arg(8);

#define RIGID_FREE_BODY_BENCH_ALL(O)                  \
  RIGID_FREE_BODY_BENCH(ExplicitEuler, O)             \
  RIGID_FREE_BODY_BENCH(SemiImplicitEuler, O)         \
  RIGID_FREE_BODY_BENCH(ExplicitMidpoint, O)          \
  RIGID_FREE_BODY_BENCH(Heun, O)                      \
  RIGID_FREE_BODY_BENCH(Kutta3, O)                    \
  RIGID_FREE_BODY_BENCH(RungeKutta4, O)               \
  RIGID_FREE_BODY_BENCH(LieEuler, O)                  \
  RIGID_FREE_BODY_BENCH(LieRungeKutta4, O)            \
  RIGID_FREE_BODY_BENCH(GyroscopicImplicitEuler, O)

RIGID_FREE_BODY_BENCH_ALL(MatrixOrientation<double>)
RIGID_FREE_BODY_BENCH_ALL(QuaternionOrientation<double>)
RIGID_FREE_BODY_BENCH_ALL(MatrixOrientation<float>)
RIGID_FREE_BODY_BENCH_ALL(QuaternionOrientation<float>)

}  // namespace

BENCHMARK_MAIN();
