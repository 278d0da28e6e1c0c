// The world step on the scenes: pile of N^3 spheres or cubes (the 10^3 case is the one
// compared with Bullet's 2.4 / 3.8 ms), and the stack of 10. Each benchmark first lets the
// pile fall for `settle` steps (untimed), then times single steps, so the figure is ms per
// step of a pile in motion / at rest rather than of bodies in free fall.
#include <benchmark/benchmark.h>

#include "scenes/scenes.hpp"

namespace {

using namespace rigid;

void pile(benchmark::State& state, scenes::PileShape shape, int settle) {
  const int n = int(state.range(0));
  CollisionWorld<double> w;
  scenes::pile(w, shape, n);
  for (int i = 0; i < settle; ++i) w.step(1.0 / 240.0);
  for (auto _ : state) {
    w.step(1.0 / 240.0);
    benchmark::DoNotOptimize(w.diagnostics());
  }
  state.counters["contacts"] = double(w.diagnostics().contact_count);
  state.counters["awake"] = double(w.diagnostics().awake_bodies);
  state.counters["bodies"] = double(n) * n * n;
}

void BM_PileSpheresFalling(benchmark::State& s) { pile(s, scenes::PileShape::sphere, 0); }
void BM_PileSpheresLanded(benchmark::State& s) { pile(s, scenes::PileShape::sphere, 240); }
void BM_PileBoxesFalling(benchmark::State& s) { pile(s, scenes::PileShape::box, 0); }
void BM_PileBoxesLanded(benchmark::State& s) { pile(s, scenes::PileShape::box, 120); }

void BM_Stack(benchmark::State& state) {
  WorldSettings<double> settings;
  settings.sleeping = false;
  CollisionWorld<double> w(settings);
  scenes::stack(w, int(state.range(0)));
  for (auto _ : state) w.step(1.0 / 60.0);
}

}  // namespace

BENCHMARK(BM_PileSpheresFalling)->Arg(2)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PileSpheresLanded)->Arg(2)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PileBoxesFalling)->Arg(2)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PileBoxesLanded)->Arg(2)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stack)->Arg(2)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
