// The dynamic AABB tree (collision/aabb_tree.hpp) beside what it is to replace or beat:
//
//   pile_tree/side/A, pile_sap/side/A  pair finding per step in a pile-like scene: a cubic grid
//                             of N = side^3 unit boxes touching their neighbours (grown by the
//                             world's 2 cm margin), a tenth of them swinging by up to A mm about
//                             their place (A = 10: a settling pile, inside the tree's 5 cm fat
//                             margin; A = 100: up to 4 cm per step, so they leave their fat boxes
//                             and are re-inserted every few steps). The tree gets
//                             move() for the moving tenth and update_pairs(); the world's sweep
//                             and prune (world/broad_phase.hpp) gets every box, as the world
//                             calls it. Both report every overlapping pair (the tree's fat boxes
//                             give it more: the counter `pairs` says how many).
//   ray_tree, ray_brute       a closest-hit ray into 10 000 boxes that hits near its start
//   overlap_tree, overlap_brute  a 2 m box query among the same 10 000 boxes
//
//   bench_aabb_tree --benchmark_filter=pile
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "rigid/collision/aabb_tree.hpp"
#include "sweep_and_prune.hpp"

using namespace rigid;
using T = double;

namespace {

constexpr T world_margin = 0.02;  // the world's speculative distance: what its boxes are grown by

Aabb<T> grown(const Vec3<T>& centre, T half) {
  return {centre.array() - half - world_margin, centre.array() + half + world_margin};
}

struct Pile {
  std::vector<Vec3<T>> home;
  std::vector<Aabb<T>> boxes;
  std::vector<Vec3<T>> offset;  // of the moving tenth
  explicit Pile(int side) {
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        for (int k = 0; k < side; ++k) {
          home.emplace_back(i, j, k);
          boxes.push_back(grown(home.back(), 0.5));
        }
    offset.assign(home.size(), Vec3<T>::Zero());
  }
  // Moves every tenth body to its next place (within amplitude m of home); calls f(id, box, d).
  template <typename F>
  void step(int s, T amplitude, F&& f) {
    for (std::size_t b = 0; b < home.size(); b += 10) {
      const T phase = T(s) * 0.37 + T(b);
      const Vec3<T> next =
          amplitude * Vec3<T>(std::sin(phase), std::cos(1.3 * phase), std::sin(0.7 * phase));
      const Vec3<T> d = next - offset[b];
      offset[b] = next;
      boxes[b] = grown(home[b] + next, 0.5);
      f(BodyIndex(b), boxes[b], d);
    }
  }
};

void pile_tree(benchmark::State& state) {
  const int side = int(state.range(0));
  const T amplitude = T(state.range(1)) * 1e-3;
  Pile pile(side);
  AabbTree<T> tree;
  tree.reserve(pile.boxes.size(), 20 * pile.boxes.size());
  std::vector<ProxyId> ids;
  for (std::size_t b = 0; b < pile.boxes.size(); ++b) ids.push_back(tree.insert(pile.boxes[b], BodyIndex(b)));
  tree.update_pairs();
  int s = 0;
  std::size_t reinserted = 0, pairs = 0;
  for (auto _ : state) {
    pile.step(++s, amplitude, [&](BodyIndex b, const Aabb<T>& box, const Vec3<T>& d) { reinserted += tree.move(ids[b], box, d); });
    pairs = tree.update_pairs().size();
    benchmark::DoNotOptimize(pairs);
  }
  state.counters["N"] = double(pile.boxes.size());
  state.counters["pairs"] = double(pairs);
  state.counters["reinserted/step"] = double(reinserted) / double(state.iterations());
  state.counters["height"] = tree.height();
}

void pile_sap(benchmark::State& state) {
  const int side = int(state.range(0));
  const T amplitude = T(state.range(1)) * 1e-3;
  Pile pile(side);
  bench::SweepAndPrune<T> sap;
  sap.reserve(pile.boxes.size());
  std::vector<BodyIndex> bounded;
  for (std::size_t b = 0; b < pile.boxes.size(); ++b) bounded.push_back(BodyIndex(b));
  std::vector<CandidatePair> out;
  out.reserve(20 * pile.boxes.size());
  int s = 0;
  for (auto _ : state) {
    pile.step(++s, amplitude, [](BodyIndex, const Aabb<T>&, const Vec3<T>&) {});
    sap.pairs(pile.boxes, bounded, [](BodyIndex, BodyIndex) { return true; }, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["N"] = double(pile.boxes.size());
  state.counters["pairs"] = double(out.size());
}

BENCHMARK(pile_tree)->ArgsProduct({{10, 22, 30}, {10, 100}})->Unit(benchmark::kMicrosecond);
BENCHMARK(pile_sap)->ArgsProduct({{10, 22, 30}, {10, 100}})->Unit(benchmark::kMicrosecond);

// 10 000 boxes of 0.3 to 1 m in a 30 m cube.
struct Cloud {
  std::vector<Aabb<T>> boxes;
  AabbTree<T> tree;
  Cloud() {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<T> u(0, 30), h(0.15, 0.5);
    for (int b = 0; b < 10000; ++b) {
      const Vec3<T> c(u(rng), u(rng), u(rng));
      const Vec3<T> half(h(rng), h(rng), h(rng));
      boxes.push_back({c - half, c + half});
      tree.insert(boxes.back(), BodyIndex(b));
    }
    tree.update_pairs();
  }
};
const Cloud& cloud() {
  static const Cloud c;
  return c;
}

// The fraction at which the segment p + s d first meets box, or +infinity.
T slab(const Aabb<T>& box, const Vec3<T>& p, const Vec3<T>& d) {
  T s0 = 0, s1 = 1;
  for (int k = 0; k < 3; ++k) {
    const T inv = T(1) / d[k];
    T a = (box.lo[k] - p[k]) * inv, b = (box.hi[k] - p[k]) * inv;
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a);
    s1 = std::min(s1, b);
    if (s0 > s1) return std::numeric_limits<T>::infinity();
  }
  return s0;
}

// Rays that start 0.5 m before a box, aimed through its centre and on for 40 m.
struct Ray {
  Vec3<T> from, to;
};
std::vector<Ray> rays() {
  std::vector<Ray> out;
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> pick(0, 9999);
  std::normal_distribution<T> n(0, 1);
  for (int r = 0; r < 256; ++r) {
    const Aabb<T>& b = cloud().boxes[std::size_t(pick(rng))];
    const Vec3<T> c = T(0.5) * (b.lo + b.hi);
    const Vec3<T> dir = Vec3<T>(n(rng), n(rng), n(rng)).normalized();
    const T reach = (b.hi - c).norm() + T(0.5);
    out.push_back({c - reach * dir, c + (T(40) - reach) * dir});
  }
  return out;
}

void ray_tree(benchmark::State& state) {
  const Cloud& c = cloud();
  const std::vector<Ray> rs = rays();
  std::size_t r = 0;
  T sum = 0;
  for (auto _ : state) {
    const Ray& ray = rs[r++ % rs.size()];
    const Vec3<T> d = ray.to - ray.from;
    T best = std::numeric_limits<T>::infinity();
    c.tree.ray_cast(ray.from, ray.to, [&](ProxyId, BodyIndex body, T) {
      const T s = slab(c.boxes[body], ray.from, d);
      best = std::min(best, s);
      return s;
    });
    sum += best;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["mean_fraction"] = sum / double(state.iterations());
}

void ray_brute(benchmark::State& state) {
  const Cloud& c = cloud();
  const std::vector<Ray> rs = rays();
  std::size_t r = 0;
  T sum = 0;
  for (auto _ : state) {
    const Ray& ray = rs[r++ % rs.size()];
    const Vec3<T> d = ray.to - ray.from;
    T best = std::numeric_limits<T>::infinity();
    for (const Aabb<T>& b : c.boxes) best = std::min(best, slab(b, ray.from, d));
    sum += best;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["mean_fraction"] = sum / double(state.iterations());
}

std::vector<Aabb<T>> queries() {
  std::vector<Aabb<T>> out;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<T> u(0, 28);
  for (int q = 0; q < 256; ++q) {
    const Vec3<T> lo(u(rng), u(rng), u(rng));
    out.push_back({lo, lo + Vec3<T>::Constant(2)});
  }
  return out;
}

void overlap_tree(benchmark::State& state) {
  const Cloud& c = cloud();
  const std::vector<Aabb<T>> qs = queries();
  std::size_t q = 0, hits = 0;
  for (auto _ : state) {
    c.tree.query(qs[q++ % qs.size()], [&](ProxyId, BodyIndex) { ++hits; });
    benchmark::DoNotOptimize(hits);
  }
  state.counters["hits"] = double(hits) / double(state.iterations());
}

void overlap_brute(benchmark::State& state) {
  const Cloud& c = cloud();
  const std::vector<Aabb<T>> qs = queries();
  std::size_t q = 0, hits = 0;
  for (auto _ : state) {
    const Aabb<T>& box = qs[q++ % qs.size()];
    for (const Aabb<T>& b : c.boxes)
      hits += (b.lo.array() <= box.hi.array()).all() && (box.lo.array() <= b.hi.array()).all();
    benchmark::DoNotOptimize(hits);
  }
  state.counters["hits"] = double(hits) / double(state.iterations());
}

BENCHMARK(ray_tree)->Unit(benchmark::kMicrosecond);
BENCHMARK(ray_brute)->Unit(benchmark::kMicrosecond);
BENCHMARK(overlap_tree)->Unit(benchmark::kMicrosecond);
BENCHMARK(overlap_brute)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
