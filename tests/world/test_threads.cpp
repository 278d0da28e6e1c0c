// The step on threads (world/executor.hpp): the state after any number of steps is bit-identical
// for every executor and thread count, the colouring schedule keeps its promise (no two
// manifolds of a colour share a moving body), the narrow phase's gathered lists are the serial
// ones, and a threaded step allocates nothing once its buffers have grown.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "allocation_counter.hpp"
#include "run_size.hpp"
#include "rigid/world/state_hash.hpp"
#include "rigid/world/stages/solve_schedule.hpp"
#include "scenes/scenes.hpp"
#include "thread_pool.hpp"

using namespace rigid;

namespace {

struct MixedRun {
  std::uint64_t hash = 0;
  bool sleeper_slept = false, sleeper_woke = false;
  std::size_t most_contacts = 0;
};

// The mixed scene (scenes::mixed, 4 x 4 x 3 pile) for `steps` steps of 1/120 s on `threads`
// threads (0: no executor set at all), with the solver coloured from `colour_from` manifolds
// (0 by default: the scene is smaller than the default's threshold, and the colours are what
// threads share).
MixedRun run_mixed(std::size_t threads, int steps, int colour_from = 0) {
  WorldSettings<double> settings;
  settings.solver.colouring_min_manifolds = colour_from;
  CollisionWorld<double> world(settings);
  const auto bodies = scenes::mixed(world, 4);
  testing::ThreadPool pool(threads == 0 ? 1 : threads);
  if (threads > 0) world.set_executor(pool);
  MixedRun run;
  for (int i = 0; i < steps; ++i) {
    world.step(1.0 / 120.0);
    run.sleeper_slept = run.sleeper_slept || world.sleeping(bodies.sleeper);
    run.sleeper_woke = run.sleeper_woke || (run.sleeper_slept && !world.sleeping(bodies.sleeper));
    run.most_contacts = std::max(run.most_contacts, world.contacts().size());
  }
  run.hash = state_hash(world);
  return run;
}

}  // namespace

TEST_CASE("a mixed scene's state hash is the same on 1, 2, 3, 4 and 8 threads and without an executor", "[world][threads]") {
  // 300 steps of 1/120 s: the pile lands and piles up, the kinematic box pushes into it, the
  // lone cube falls asleep and the sphere dropped on it wakes it at t = 1.9 s.
  const int steps = 300;
  const MixedRun serial = run_mixed(0, steps);
  // The run covers what it claims to: sleeping and waking, and enough contacts (points) that
  // the colours hold several blocks of manifolds.
  CHECK(serial.sleeper_slept);
  CHECK(serial.sleeper_woke);
  CHECK(serial.most_contacts > 128);
  // Under the sanitizers (some 10-30x slower) the counts that differ most: 2 and 3.
  const std::vector<std::size_t> counts =
      testing::full_size ? std::vector<std::size_t>{1, 2, 3, 4, 8} : std::vector<std::size_t>{2, 3};
  for (const std::size_t threads : counts) {
    CAPTURE(threads);
    CHECK(hex16(run_mixed(threads, steps).hash) == hex16(serial.hash));
  }
}

TEST_CASE("the schedule in pair order and the coloured one are each the same on any thread count", "[world][threads]") {
  // Coloured from the first manifold, and never coloured: both orders are fixed by the
  // contacts alone. The two differ from each other (a different sweep order), which shows the
  // setting reaches the solver.
  const int steps = testing::scaled(120, 40);
  const std::uint64_t always = run_mixed(0, steps, 0).hash, never = run_mixed(0, steps, 1 << 30).hash;
  CHECK(always != never);
  for (const std::size_t threads : {2, 3}) {
    CAPTURE(threads);
    CHECK(hex16(run_mixed(threads, steps, 0).hash) == hex16(always));
    CHECK(hex16(run_mixed(threads, steps, 1 << 30).hash) == hex16(never));
  }
}

TEST_CASE("piles of spheres and of boxes give one hash on 1, 2 and 4 threads, awake and sleeping", "[world][threads]") {
  // Coloured (colouring_min_manifolds 0) and with the default (pair order).
  for (const auto shape : {scenes::PileShape::sphere, scenes::PileShape::box}) {
    for (const int colour_from : {0, SolverSettings<double>{}.colouring_min_manifolds}) {
      const bool sleeping = colour_from == 0;
      std::vector<std::string> hashes;
      for (const std::size_t threads : {1, 2, 4}) {
        WorldSettings<double> settings;
        settings.sleeping = sleeping;
        settings.solver.colouring_min_manifolds = colour_from;
        CollisionWorld<double> world(settings);
        scenes::pile(world, shape, testing::scaled(5, 4));  // 125 bodies, 64 under the sanitizers
        testing::ThreadPool pool(threads);
        world.set_executor(pool);
        for (int i = 0; i < testing::scaled(240, 120); ++i) world.step(1.0 / 240.0);
        hashes.push_back(hex16(state_hash(world)));
      }
      CAPTURE(shape == scenes::PileShape::sphere, colour_from);
      CHECK(hashes[1] == hashes[0]);
      CHECK(hashes[2] == hashes[0]);
    }
  }
}

TEST_CASE("the coloured solve's impulses reach the constraints: the top box of a resting stack carries its weight", "[world][threads]") {
  // The coloured sweeps run on a copy of the constraints in schedule order and write their
  // impulses back (stages/solve_contacts.hpp). The top box of a stack at rest is in
  // equilibrium on its one manifold, so over a step that manifold's normal impulses sum to its
  // weight's, m g h (statics, independent of the solver). Had the copy's impulses not come
  // back, the constraints would keep the warm start's, which would then be nothing. (The boxes
  // below are held level by level by shock propagation, whose impulses on the frozen side are
  // not an equilibrium: they are not checked.) 1e-6 of m g h: a settled, warm-started stack's
  // impulses are converged far below that.
  for (const std::size_t threads : {1, 2}) {
    WorldSettings<double> settings;
    settings.sleeping = false;
    settings.solver.colouring_min_manifolds = 0;
    CollisionWorld<double> world(settings);
    const BodyId top = scenes::stack(world, 3).back();
    testing::ThreadPool pool(threads);
    world.set_executor(pool);
    const double h = 1.0 / 240.0;
    for (int i = 0; i < 240; ++i) world.step(h);
    double lift = 0;  // vertical impulse on the top box over the last step (N s)
    for (const auto& c : world.constraints()) {
      if (c.a == top.index) lift += c.impulse_n * c.n.z();
      if (c.b == top.index) lift -= c.impulse_n * c.n.z();
    }
    const double weight_impulse = world.mass_properties(top).mass() * -settings.gravity.z() * h;
    CAPTURE(threads, lift, weight_impulse);
    CHECK(std::abs(lift - weight_impulse) <= 1e-6 * weight_impulse);
  }
}

TEST_CASE("a colour's manifolds share no moving body, and every manifold is scheduled once", "[world][threads]") {
  // A random contact graph over 40 bodies, 0-4 immovable, and a star: one moving body in 60
  // manifolds, more than the colours, so the rest go to the overflow group, in pair order.
  std::uint64_t rng = 7;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::pair<BodyIndex, BodyIndex>> manifolds;
    if (trial == 0) {
      for (BodyIndex k = 1; k <= 60; ++k) manifolds.emplace_back(0, k);
    } else {
      for (int k = 0; k < 150; ++k) {
        const auto a = BodyIndex(20 + 20 * scenes::unit_noise(rng)), b = BodyIndex(20 + 20 * scenes::unit_noise(rng));
        if (a != b) manifolds.emplace_back(std::min(a, b), std::max(a, b));
      }
      std::sort(manifolds.begin(), manifolds.end());
      manifolds.erase(std::unique(manifolds.begin(), manifolds.end()), manifolds.end());
    }
    const auto moves = [](BodyIndex i) { return i >= 5 || i == 0; };
    std::vector<std::uint32_t> all(manifolds.size());
    std::iota(all.begin(), all.end(), 0u);
    stages::SolveSchedule schedule;
    schedule.begin(64);
    schedule.append_coloured(
        all.data(), all.size(), [&](std::uint32_t m) { return manifolds[m].first; },
        [&](std::uint32_t m) { return manifolds[m].second; }, moves);
    CAPTURE(trial);
    std::vector<std::uint32_t> seen = schedule.order();
    std::sort(seen.begin(), seen.end());
    CHECK(seen == all);
    std::size_t overflow = 0;
    for (std::size_t g = 0; g < schedule.groups(); ++g) {
      std::set<BodyIndex> used;
      bool shared = false, in_pair_order = true;
      for (std::uint32_t k = schedule.first(g); k < schedule.last(g); ++k) {
        const auto [a, b] = manifolds[schedule.order()[k]];
        for (const BodyIndex i : {a, b})
          if (moves(i) && !used.insert(i).second) shared = true;
        if (k > schedule.first(g)) in_pair_order = in_pair_order && schedule.order()[k - 1] < schedule.order()[k];
      }
      CHECK(in_pair_order);
      if (schedule.independent(g)) CHECK_FALSE(shared);
      else overflow += schedule.last(g) - schedule.first(g);
    }
    if (trial == 0) CHECK(overflow == 60 - stages::SolveSchedule::max_colours);
  }
}

TEST_CASE("gathered ranges are the serial list, item for item, on any pool", "[world][threads]") {
  for (const std::size_t threads : {1, 2, 3, 8}) {
    testing::ThreadPool pool(threads);
    const ExecutorRef ex(pool);
    std::vector<std::vector<int>> parts;
    for (const std::size_t n : {0, 1, 63, 64, 65, 1000, 4097}) {
      // Item k yields k % 3 copies of k: ranges of uneven output.
      const auto emit = [](std::vector<int>& out, std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k)
          for (std::size_t c = 0; c < k % 3; ++c) out.push_back(int(k));
      };
      std::vector<int> serial{-1}, gathered{-1};  // appended to, not replaced
      emit(serial, 0, n);
      detail::gather(ex, n, 64, parts, gathered, emit);
      CAPTURE(threads, n);
      CHECK(gathered == serial);
    }
  }
}

TEST_CASE("a step on two threads makes no heap allocation once its buffers have grown", "[world][threads]") {
  WorldSettings<double> settings;
  settings.sleeping = false;              // every step the same work
  settings.solver.colouring_min_manifolds = 0;  // the coloured solve's buffers too
  CollisionWorld<double> world(settings);
  scenes::pile(world, scenes::PileShape::box, testing::scaled(5, 4));
  testing::ThreadPool pool(2);
  world.set_executor(pool);
  // Landed and settled: the contact set, and so every buffer's size, has stopped growing.
  for (int i = 0; i < 600; ++i) world.step(1.0 / 240.0);
  const long long before = testing::heap_allocations();
  for (int i = 0; i < 20; ++i) world.step(1.0 / 240.0);
  CHECK(testing::heap_allocations() - before == 0);
}
