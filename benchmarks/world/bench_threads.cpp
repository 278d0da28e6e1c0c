// The step on threads (world/executor.hpp, rigid/parallel/tbb_executor.hpp): wall time per step
// on 1, 2 and 4 threads of a TbbExecutor, and where it goes (WorldSettings::time_stages): each
// stage's mean ms per step is a counter, so one run gives the stages' speedups and the serial
// part that bounds them (Amdahl). Real time, not CPU time: the threads' work is the point.
//
//   threads/pile_sphere/<grid>/<threads>   scenes::pile, landed window (steps 241-360, dt 1/240)
//   threads/pile_box/<grid>/<threads>      the same with cubes, sleeping off (every body awake)
//   threads/pile_{sphere,box}_coloured/... the same with the contact solve in graph colours
//                                          (SolverSettings::colouring_min_manifolds = 1 024)
//   threads/stack/10/<threads>             scenes::stack, dt 1/60, sleeping off: small scenes
//   threads/bounce/<threads>               scenes::bounce, dt 1/240: one body, nothing to share
//
//   bench_threads --benchmark_filter=threads/pile_sphere/22 --benchmark_repetitions=3

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "rigid/parallel/tbb_executor.hpp"
#include "scenes/scenes.hpp"

namespace {

using namespace rigid;
using W = CollisionWorld<double>;

// Runs `settle` steps untimed, then one step per iteration; the stages' mean ms per step as counters.
void run(benchmark::State& state, W& w, double dt, int settle, std::size_t threads) {
  TbbExecutor pool(threads);
  if (threads > 1) w.set_executor(pool);
  for (int i = 0; i < settle; ++i) w.step(dt);
  StageTimes sum;
  std::size_t steps = 0;
  for (auto _ : state) {
    w.step(dt);
    sum += w.diagnostics().stage_seconds;
    ++steps;
  }
  w.use_serial_executor();
  const double ms = steps > 0 ? 1e3 / double(steps) : 0;
  state.counters["bodies"] = double(w.body_count());
  state.counters["awake"] = double(w.diagnostics().awake_bodies);
  state.counters["threads"] = double(threads);
  state.counters["ms_pairs"] = ms * sum.pairs;
  state.counters["ms_contacts"] = ms * sum.contacts;
  state.counters["ms_constraints"] = ms * sum.constraints;
  state.counters["ms_velocities"] = ms * sum.velocities;
  state.counters["ms_shock"] = ms * sum.shock;
  state.counters["ms_integrate"] = ms * sum.integrate;
  state.counters["ms_positions"] = ms * sum.positions;
  state.counters["ms_rest"] = ms * (sum.continuous + sum.finish + sum.sleep + sum.diagnostics);
}

WorldSettings<double> timed(bool sleeping, bool coloured = false) {
  WorldSettings<double> s;
  s.sleeping = sleeping;
  s.time_stages = true;
  if (coloured) s.solver.colouring_min_manifolds = 1024;
  return s;
}

void pile(benchmark::State& state, scenes::PileShape shape, bool sleeping, bool coloured) {
  W w(timed(sleeping, coloured));
  scenes::pile(w, shape, int(state.range(0)));
  run(state, w, 1.0 / 240.0, 240, std::size_t(state.range(1)));
}

void stack(benchmark::State& state) {
  W w(timed(false));
  scenes::stack(w, int(state.range(0)));
  run(state, w, 1.0 / 60.0, 0, std::size_t(state.range(1)));
}

void bounce(benchmark::State& state) {
  W w(timed(true));
  scenes::bounce(w, 0.1, 1.0, 0.8);
  run(state, w, 1.0 / 240.0, 0, std::size_t(state.range(0)));
}

const bool registered = [] {
  using benchmark::RegisterBenchmark;
  const auto ms = benchmark::kMillisecond;
  for (const int grid : {4, 10, 14, 22})
    for (const int threads : {1, 2, 4}) {
      for (const bool coloured : {false, true}) {
        const std::string tail = coloured ? "_coloured" : "";
        RegisterBenchmark(("threads/pile_sphere" + tail).c_str(), pile, scenes::PileShape::sphere, true, coloured)
            ->Args({grid, threads})->Iterations(120)->UseRealTime()->Unit(ms);
        RegisterBenchmark(("threads/pile_box" + tail).c_str(), pile, scenes::PileShape::box, false, coloured)
            ->Args({grid, threads})->Iterations(120)->UseRealTime()->Unit(ms);
      }
    }
  for (const int threads : {1, 2, 4}) {
    RegisterBenchmark("threads/stack", stack)->Args({10, threads})->Iterations(600)->UseRealTime()->Unit(ms);
    RegisterBenchmark("threads/bounce", bounce)->Arg(threads)->Iterations(1200)->UseRealTime()->Unit(ms);
  }
  return true;
}();

}  // namespace
