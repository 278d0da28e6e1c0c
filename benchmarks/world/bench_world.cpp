// The World's step on contact scenes (ms per step) and the skips of issue 5 (work a scene does
// not need, measured by running the same bodies with and without it). Scenes come from
// scenes/scenes.hpp, except the "carpet" below, which only the skips use.
//
// Protocol: every benchmark builds its scene, advances it `settle` steps untimed, then times a
// fixed number of steps (->Iterations), so every repetition times the same window of the same
// motion and the figure means the same thing at every N:
//   scene/pile_sphere, scene/pile_box   N^3 bodies; falling = steps 1-120 after release,
//                                       landed = steps 241-360 (1 s after release, landing)
//   scene/stack/10                      dt = 1/60, sleeping off, steps 1-120
//   scene/pyramid/20                    210 boxes, dt = 1/60, sleeping off, steps 61-180
//   scaling/pile_{sphere,box}/<grid>    grid^3 = 125 ... 10 648 bodies, landed window; the
//                                       growth exponent is fitted by tools/bench/report.py
//   scene/shoot_ccd_{on,off}            scenes::shoot at 1000 m/s against 20 m/s, dt = 1/60: the
//                                       step in which the sphere meets the plate, from the same
//                                       state every iteration
//   skip/...                            see the comments at each
//
//   bench_world --benchmark_filter=scene/         the scene table
//   bench_world --benchmark_filter=skip/          the skips

#include <benchmark/benchmark.h>

#include <string>

#include "free_flight.hpp"
#include "scenes/scenes.hpp"

namespace {

using namespace rigid;
using W = CollisionWorld<double>;

constexpr double pile_dt = 1.0 / 240.0, stack_dt = 1.0 / 60.0;

void report(benchmark::State& state, W& w) {
  state.counters["bodies"] = double(w.body_count() - 1);
  state.counters["contacts"] = double(w.diagnostics().contact_count);
  state.counters["awake"] = double(w.diagnostics().awake_bodies);
}

void run_window(benchmark::State& state, W& w, double dt, int settle) {
  for (int i = 0; i < settle; ++i) w.step(dt);
  for (auto _ : state) {
    w.step(dt);
    benchmark::DoNotOptimize(w.diagnostics());
  }
  report(state, w);
}

void pile(benchmark::State& state, scenes::PileShape shape, int settle) {
  W w;
  scenes::pile(w, shape, int(state.range(0)));
  run_window(state, w, pile_dt, settle);
}

void stack(benchmark::State& state) {
  WorldSettings<double> settings;
  settings.sleeping = false;
  W w(settings);
  scenes::stack(w, int(state.range(0)));
  run_window(state, w, stack_dt, 0);
}

void pyramid(benchmark::State& state) {
  WorldSettings<double> settings;
  settings.sleeping = false;
  W w(settings);
  scenes::pyramid(w, int(state.range(0)));
  run_window(state, w, stack_dt, 60);
}

// The carpet: `count` bodies on a square grid 0.5 m apart, resting on the ground (sides of
// 0.2 m, so neighbours never touch): one contact pair per body, all with the ground.
void carpet(W& w, int count, bool spheres) {
  w.reserve(std::size_t(count) + 1);
  scenes::ground(w);
  const int side = int(std::ceil(std::sqrt(double(count))));
  const Material<double> m{0, 0.5};
  for (int k = 0; k < count; ++k) {
    const Vec3<double> x(0.5 * (k % side), 0.5 * (k / side), 0.1);
    if (spheres) scenes::sphere(w, 0.1, 1.0, x, m);
    else scenes::cube(w, 0.2, 1.0, x, m);
  }
}

// Skip: sleeping. 1 000 cubes resting on the ground, after 1 s (the bodies fall asleep after
// 0.5 s below the sleep speeds): with sleeping they are neither integrated nor tested against
// the ground; without it every step solves 1 000 resting contacts.
void carpet_rest(benchmark::State& state, bool sleeping, bool spheres) {
  WorldSettings<double> settings;
  settings.sleeping = sleeping;
  W w(settings);
  carpet(w, int(state.range(0)), spheres);
  run_window(state, w, pile_dt, 240);
}

// Skip: the collision module in free flight. The same bodies as free_flight.hpp's core-only
// world (no ground, 2 m apart, never touching), in a world that runs the broad phase every
// step and finds no pair.
void free_flight_collision(benchmark::State& state) {
  W w;
  bench::free_flight_bodies(w, int(state.range(0)));
  for (auto _ : state) {
    w.step(pile_dt);
    benchmark::DoNotOptimize(w.diagnostics());
  }
  state.counters["bodies"] = double(w.body_count());
}

// The step of the shoot scene in which the 1 cm sphere meets the plate (scenes::shoot, 1 m
// apart, closing at 1020 m/s, dt = 1/60), each iteration from the same start: with continuous
// collision the impact is found and resolved at its time; without it (and without speculative
// contacts) the sphere passes through. The ratio is what the sweep costs the step it works in.
void shoot(benchmark::State& state, bool continuous) {
  WorldSettings<double> settings;
  settings.sleeping = false;
  settings.continuous_collision = continuous;
  settings.speculative_contacts = continuous;
  W w(settings);
  const auto bodies = scenes::shoot(w, 1000.0, 20.0, 0.005, 1.0);
  const auto start_bullet = w.state(bodies.bullet), start_plate = w.state(bodies.plate);
  const Vec3<double> v_bullet = w.velocity(bodies.bullet), v_plate = w.velocity(bodies.plate);
  for (auto _ : state) {
    w.set_pose(bodies.bullet, start_bullet.x_world, start_bullet.orientation);
    w.set_velocity(bodies.bullet, v_bullet, Vec3<double>::Zero());
    w.set_pose(bodies.plate, start_plate.x_world, start_plate.orientation);
    w.set_velocity(bodies.plate, v_plate, Vec3<double>::Zero());
    w.step(stack_dt);
    benchmark::DoNotOptimize(w.diagnostics());
  }
  state.counters["impacts"] = double(w.diagnostics().impacts);
}

// Skip: continuous collision in a scene without fast bodies. The landed window of the sphere
// pile with the sweep on (the default) and off: no body there moves half its radius in a step,
// so the sweep costs such a scene only the pass that decides which bodies it sweeps.
void pile_continuous(benchmark::State& state, bool continuous) {
  WorldSettings<double> settings;
  settings.continuous_collision = continuous;
  W w(settings);
  scenes::pile(w, scenes::PileShape::sphere, int(state.range(0)));
  run_window(state, w, pile_dt, 240);
}

constexpr int window = 120;

const bool registered = [] {
  using benchmark::RegisterBenchmark;
  const auto ms = benchmark::kMillisecond;
  RegisterBenchmark("scene/pile_sphere_falling", pile, scenes::PileShape::sphere, 0)->Arg(2)->Arg(10)->Iterations(window)->Unit(ms);
  RegisterBenchmark("scene/pile_sphere_landed", pile, scenes::PileShape::sphere, 240)->Arg(2)->Arg(10)->Iterations(window)->Unit(ms);
  RegisterBenchmark("scene/pile_box_falling", pile, scenes::PileShape::box, 0)->Arg(2)->Arg(10)->Iterations(window)->Unit(ms);
  RegisterBenchmark("scene/pile_box_landed", pile, scenes::PileShape::box, 240)->Arg(2)->Arg(10)->Iterations(window)->Unit(ms);
  RegisterBenchmark("scene/stack", stack)->Arg(2)->Arg(10)->Iterations(window)->Unit(ms);
  RegisterBenchmark("scene/pyramid", pyramid)->Arg(2)->Arg(20)->Iterations(window)->Unit(ms);
  for (const int grid : {5, 7, 10, 14, 17, 22}) {
    RegisterBenchmark("scaling/pile_sphere", pile, scenes::PileShape::sphere, 240)->Arg(grid)->Iterations(window)->Unit(ms);
    RegisterBenchmark("scaling/pile_box", pile, scenes::PileShape::box, 240)->Arg(grid)->Iterations(window)->Unit(ms);
  }
  RegisterBenchmark("scene/shoot_ccd_on", shoot, true)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("scene/shoot_ccd_off", shoot, false)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("skip/pile_sphere_continuous_on", pile_continuous, true)->Arg(2)->Arg(10)->Iterations(window)->Unit(ms);
  RegisterBenchmark("skip/pile_sphere_continuous_off", pile_continuous, false)->Arg(2)->Arg(10)->Iterations(window)->Unit(ms);
  RegisterBenchmark("skip/carpet_box_sleeping", carpet_rest, true, false)->Arg(2)->Arg(1000)->Iterations(window)->Unit(ms);
  RegisterBenchmark("skip/carpet_box_awake", carpet_rest, false, false)->Arg(2)->Arg(1000)->Iterations(window)->Unit(ms);
  RegisterBenchmark("skip/carpet_sphere_awake", carpet_rest, false, true)->Arg(2)->Arg(1000)->Iterations(window)->Unit(ms);
  RegisterBenchmark("skip/free_flight_collision", free_flight_collision)->Arg(2)->Arg(1000)->Unit(ms);
  RegisterBenchmark("skip/free_flight_core", bench::free_flight_core)->Arg(2)->Arg(1000)->Unit(ms);
  return true;
}();

}  // namespace
