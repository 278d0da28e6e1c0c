// skip/free_flight_core: the free-flight scene in World<double> with no collision module
// (free_flight.hpp). This file is compiled against rigid::core alone.
#include "free_flight.hpp"

#include "rigid/world/world.hpp"

// rigid::collision defines RIGID_HAS_COLLISION; this file must build without it.
#ifdef RIGID_HAS_COLLISION
#error "the core-only free-flight benchmark must be compiled against rigid::core alone"
#endif

namespace rigid::bench {

void free_flight_core(benchmark::State& state) {
  World<double> w;
  free_flight_bodies(w, int(state.range(0)));
  for (auto _ : state) {
    w.step(1.0 / 240.0);
    benchmark::DoNotOptimize(w.diagnostics());
  }
  state.counters["bodies"] = double(w.body_count());
}

}  // namespace rigid::bench
