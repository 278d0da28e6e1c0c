// A compound against its single-hull equivalent in the world: Bullet's V-HACD duck (5 hull
// pieces, tests/mesh/data/duck_vhacd.obj) and the convex hull of the original duck mesh (538
// vertices, duck_hull.obj), 18 of each in two layers of 3 x 3 dropped onto the ground, so they
// land on the ground and on each other. Sleeping is off, so every step tests every contact.
//
//   duck/pieces/S   one step of the decomposed ducks; timing starts after S untimed steps at
//                   h = 1/240 (0: at the drop; 240: landed, touching the ground and each other)
//                   and runs on for as many steps as Google Benchmark takes, so both mostly time
//                   the landed pile
//   duck/hull/S     the same with the single hulls
//
// The target: pieces at most 2x the hull's ms/step. Measured (CPU time, medians of 3
// and of 5 repetitions, load average 3.5 to 5 on 2 cores): pieces 0.34 to 0.38 ms, hull 0.42 to
// 0.44 ms per step, about 108 and 570 contacts at the end: against the ground every vertex of a hull below it is a contact, and the single
// hull has 538 vertices where the five pieces have 208 in all.
//   bench_compound --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "rigid/collision/compound.hpp"
#include "rigid/io/obj_reader.hpp"
#include "scenes/scenes.hpp"

namespace {

using namespace rigid;
using W = CollisionWorld<double>;

Shape<double> duck(bool pieces) {
  const std::string dir = RIGID_MESH_DATA_DIR;
  if (pieces) return compound_from_pieces(io::read_obj_pieces<double>(dir + "/duck_vhacd.obj"));
  const TriangleMesh<double> m = io::read_obj<double>(dir + "/duck_hull.obj");
  return ConvexHull<double>(std::make_shared<const ConvexHullData<double>>(ConvexHullData<double>{m.vertices, m.triangles}));
}

std::unique_ptr<W> ducks(bool pieces, int settle_steps) {
  WorldSettings<double> settings;
  settings.sleeping = false;
  auto w = std::make_unique<W>(settings);
  w->add_body(fixed_body(HalfSpace<double>{}));
  const Shape<double> shape = duck(pieces);
  for (int layer = 0; layer < 2; ++layer)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        // Turned from the file's y up to z up, and a little about z so that no two land alike.
        const Mat3<double> R = so3_exp<double>(Vec3<double>(0, 0, 0.3 * (3 * i + j))) *
                               so3_exp<double>(Vec3<double>(std::numbers::pi / 2, 0, 0));
        const double offset = 0.6 * layer;
        w->add_body(dynamic_body(shape, Density<double>{100.0})
                        .at({1.6 * i + offset, 1.6 * j + offset, 1.0 + 1.5 * layer})
                        .oriented(R));
      }
  for (int k = 0; k < settle_steps; ++k) w->step(1.0 / 240);
  return w;
}

void step_ducks(benchmark::State& state, bool pieces) {
  auto w = ducks(pieces, static_cast<int>(state.range(0)));
  for (auto _ : state) w->step(1.0 / 240);
  state.counters["contacts"] = static_cast<double>(w->contacts().size());
}

void BM_pieces(benchmark::State& state) { step_ducks(state, true); }
void BM_hull(benchmark::State& state) { step_ducks(state, false); }

}  // namespace

BENCHMARK(BM_pieces)->Name("duck/pieces")->Arg(0)->Arg(240)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hull)->Name("duck/hull")->Arg(0)->Arg(240)->Unit(benchmark::kMillisecond);
