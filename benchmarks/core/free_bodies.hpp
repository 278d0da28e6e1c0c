#pragma once
// The step loop of free bodies: ns per body-step for every integrator (the examples' list,
// examples/common/integrator_names.hpp) on N = 1 to 100 000 torque-free bodies, and the heap
// allocations the loop makes (counted through the replaced global operator new; it must be 0).
// Each translation unit (step_double.cpp, step_float.cpp) registers one scalar, so the two
// compile in parallel; more TUs would each pay the parse of Eigen and Google Benchmark again.
//
// Names: free_bodies/<scalar>/<matrix|quaternion>/<integrator>/<N>.

#include <benchmark/benchmark.h>

#include <string>
#include <tuple>
#include <vector>

#include "allocation_counter.hpp"
#include "common/integrator_names.hpp"

namespace rigid::bench {

// N torque-free 1 x 2 x 3 m boxes with different spins, stepped at h = 1 ms.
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
  bench.counters["ns_per_body_step"] = benchmark::Counter(double(bench.iterations()) * double(n),
                                                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  bench.counters["allocations"] = double(allocated);
  if (allocated != 0) bench.SkipWithError("the step loop allocated on the heap");
}

template <typename O>
bool register_free_bodies(const std::string& scalar, const std::string& representation) {
  std::apply(
      [&](auto... integrators) {
        (benchmark::RegisterBenchmark(
             ("free_bodies/" + scalar + "/" + representation + "/" + std::string(decltype(integrators)::name)).c_str(),
             free_bodies<decltype(integrators), O>)
             ->RangeMultiplier(10)
             ->Range(1, 100000),
         ...);
      },
      examples::Integrators{});
  return true;
}

}  // namespace rigid::bench
