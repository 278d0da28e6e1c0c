// Narrow-phase time per pair kind (a penetrating stack, the configuration a resting body is
// in every step), and broad phase (the dynamic AABB tree) plus narrow phase over N bodies in a
// box with a ground plane (every body moved a little per iteration, so the tree is updated
// incrementally).
//
//   collision_bench --benchmark_filter=narrow        per pair
//   collision_bench --benchmark_filter=broad_narrow  1000 and 10000 bodies
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "rigid/collision.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/mesh/primitives/tessellation.hpp"

using namespace rigid;
using T = double;

namespace {

TriangleMesh<T> cube_mesh(const Vec3<T>& h) {
  TriangleMesh<T> m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(Vec3<T>(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z()));
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}


struct Entry {
  std::string name;
  Collider<T> collider;
  T half_height;
};

std::vector<Entry> kinds() {
  // A 32-point hull: a unit cube's corners and 24 points on its faces (a faceted box).
  std::vector<Vec3<T>> cloud;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 8; ++i) cloud.push_back(Vec3<T>(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5));
  for (int i = 0; i < 24; ++i) {
    Vec3<T> p(u(rng), u(rng), u(rng));
    p[i % 3] = (i / 3) % 2 ? 0.5 : -0.5;
    cloud.push_back(p);
  }
  return {{"sphere", Collider<T>(Sphere<T>(0.5)), 0.5},
          {"box", Collider<T>(Box<T>(1, 1, 1)), 0.5},
          {"capsule", Collider<T>(Capsule<T>(0.25, 0.5)), 0.5},
          {"cylinder", Collider<T>(Cylinder<T>(0.5, 1)), 0.5},
          {"hull32", Collider<T>(make_convex_hull(cloud)), 0.5},
          {"cubemesh", Collider<T>(Mesh<T>(cube_mesh(Vec3<T>::Constant(0.5)))), 0.5},
          {"terrain", Collider<T>(Mesh<T>(tessellate::bumpy_terrain<T>(16, 4))), 0.0},
          {"ground", Collider<T>(HalfSpace<T>{}), 0.0}};
}

void narrow(benchmark::State& state, const Entry& a, const Entry& b) {
  const T ha = a.half_height, hb = b.half_height;
  const Pose<T> pa{Vec3<T>(0.05, 0.02, hb + ha - 0.02),
                   Eigen::AngleAxisd(0.05, Vec3<T>(1, 1, 0).normalized()).toRotationMatrix()};
  const Pose<T> pb{};
  std::vector<Contact<T>> out;
  out.reserve(64);
  std::size_t n = 0;
  for (auto _ : state) {
    out.clear();
    n = append_contacts(a.collider, pa, 0, b.collider, pb, 1, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["contacts"] = double(n);
}

// The broad phase is the dynamic AABB tree (collision/aabb_tree.hpp), refitted as the world
// refits it: a body's tight box each iteration, its displacement for the fat box.
struct Scene {
  std::vector<const Collider<T>*> colliders;
  std::vector<Pose<T>> poses;
  std::vector<ProxyId> proxies;
  AabbTree<T> tree;
};

// Every body up or down by dz, so the tree refits each iteration as in a simulation.
void move_all(Scene& s, double dz) {
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    s.poses[i].position.z() += dz;
    s.tree.move(s.proxies[i], world_aabb(s.colliders[i]->shape(), s.poses[i], T(1e-6)), Vec3<T>(0, 0, dz));
  }
}

void broad_narrow(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  // Constant density: about one body per 2 m^3, so that a fraction of them touch.
  const double side = std::cbrt(2.0 * n);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-side / 2, side / 2);
  std::normal_distribution<double> g(0, 1);
  static const Collider<T> shapes[] = {Collider<T>(Sphere<T>(0.4)), Collider<T>(Box<T>(0.8, 0.6, 0.5)),
                                       Collider<T>(Capsule<T>(0.2, 0.6)), Collider<T>(Cylinder<T>(0.3, 0.6))};
  static const Collider<T> ground(HalfSpace<T>{});
  Scene s;
  for (int i = 0; i < n; ++i) {
    Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    s.poses.push_back({Vec3<T>(u(rng), u(rng), u(rng) + side / 2), q.normalized().toRotationMatrix()});
    s.colliders.push_back(&shapes[i % 4]);
    s.proxies.push_back(s.tree.insert(world_aabb(s.colliders.back()->shape(), s.poses.back(), T(1e-6)), BodyIndex(i)));
  }
  std::vector<Contact<T>> out;
  out.reserve(static_cast<std::size_t>(n) * 4);
  std::size_t pairs = 0;
  int step = 0;
  for (auto _ : state) {
    state.PauseTiming();
    move_all(s, step++ % 2 ? 1e-3 : -1e-3);
    state.ResumeTiming();
    out.clear();
    pairs = 0;
    for (const CandidatePair& pr : s.tree.update_pairs()) {
      ++pairs;
      append_contacts(*s.colliders[pr.a], s.poses[pr.a], pr.a, *s.colliders[pr.b], s.poses[pr.b], pr.b, out);
    }
    for (std::size_t i = 0; i < s.poses.size(); ++i)
      if (touches_half_space(world_aabb(s.colliders[i]->shape(), s.poses[i], T(1e-6)), Vec3<T>(Vec3<T>::UnitZ()), T(0))) {
        ++pairs;
        append_contacts(*s.colliders[i], s.poses[i], BodyIndex(i), ground, Pose<T>{}, BodyIndex(n), out);
      }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["pairs"] = double(pairs);
  state.counters["contacts"] = double(out.size());
}

// Only the broad phase: candidate pairs after the incremental refit.
void broad_only(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(7);
  const double side = std::cbrt(2.0 * n);
  std::uniform_real_distribution<double> u(-side / 2, side / 2);
  static const Collider<T> box(Box<T>(0.8, 0.6, 0.5));
  Scene s;
  for (int i = 0; i < n; ++i) {
    s.poses.push_back({Vec3<T>(u(rng), u(rng), u(rng)), Mat3<T>::Identity()});
    s.colliders.push_back(&box);
    s.proxies.push_back(s.tree.insert(world_aabb(box.shape(), s.poses.back(), T(1e-6)), BodyIndex(i)));
  }
  std::size_t pairs = 0;
  int step = 0;
  for (auto _ : state) {
    state.PauseTiming();
    move_all(s, step++ % 2 ? 1e-3 : -1e-3);
    state.ResumeTiming();
    pairs = s.tree.update_pairs().size();
    benchmark::DoNotOptimize(pairs);
  }
  state.counters["pairs"] = double(pairs);
}

const int registered = [] {
  static const std::vector<Entry> ks = kinds();
  for (std::size_t i = 0; i < ks.size(); ++i)
    for (std::size_t j = i; j < ks.size(); ++j) {
      const Entry& a = ks[i];
      const Entry& b = ks[j];
      // The static ones (ground, terrain) only as B, under a body resting on them.
      if (a.name == "ground" || a.name == "terrain") continue;
      benchmark::RegisterBenchmark(("narrow/" + a.name + "-" + b.name).c_str(),
                                   [&a, &b](benchmark::State& s) { narrow(s, a, b); });
    }
  benchmark::RegisterBenchmark("broad_narrow", broad_narrow)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("broad_only", broad_only)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
