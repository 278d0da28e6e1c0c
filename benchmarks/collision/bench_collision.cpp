// Narrow-phase time per pair kind (a penetrating stack, the configuration a resting body is
// in every step), and broad phase plus narrow phase over N bodies in a box with a ground
// plane (every body moved a little per iteration, so the tree is updated incrementally).
//
//   collision_bench --benchmark_filter=narrow        per pair
//   collision_bench --benchmark_filter=broad_narrow  1000 and 10000 bodies
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "rigid/collision.hpp"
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

// Every body up or down by dz, so the broad phase refits each step as in a simulation.
void move_all(BroadPhase<T>& bp, std::vector<Pose<T>>& poses, double dz) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    poses[i].position.z() += dz;
    bp.set_pose(static_cast<BodyIndex>(i), poses[i]);
  }
}

void broad_narrow(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  // Constant density: about one body per 2 m^3, so that a fraction of them touch.
  const double side = std::cbrt(2.0 * n);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-side / 2, side / 2);
  std::normal_distribution<double> g(0, 1);
  const Collider<T> shapes[] = {Collider<T>(Sphere<T>(0.4)), Collider<T>(Box<T>(0.8, 0.6, 0.5)),
                                Collider<T>(Capsule<T>(0.2, 0.6)), Collider<T>(Cylinder<T>(0.3, 0.6))};
  BroadPhase<T> bp;
  std::vector<Pose<T>> poses;
  for (int i = 0; i < n; ++i) {
    Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    poses.push_back({Vec3<T>(u(rng), u(rng), u(rng) + side / 2), q.normalized().toRotationMatrix()});
    bp.add(static_cast<BodyIndex>(i), shapes[i % 4], poses.back());
  }
  bp.add(static_cast<BodyIndex>(n), Collider<T>(HalfSpace<T>{}), Pose<T>{}, {Motion::fixed, false, {}});
  std::vector<Contact<T>> out;
  out.reserve(static_cast<std::size_t>(n) * 4);
  int step = 0;
  for (auto _ : state) {
    state.PauseTiming();
    move_all(bp, poses, step++ % 2 ? 1e-3 : -1e-3);
    state.ResumeTiming();
    bp.contacts(out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["pairs"] = double(bp.last_pairs().size());
  state.counters["contacts"] = double(out.size());
}

// Only the broad phase: candidate pairs after the incremental refit.
void broad_only(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(7);
  const double side = std::cbrt(2.0 * n);
  std::uniform_real_distribution<double> u(-side / 2, side / 2);
  BroadPhase<T> bp;
  const Collider<T> box(Box<T>(0.8, 0.6, 0.5));
  std::vector<Pose<T>> poses;
  for (int i = 0; i < n; ++i) {
    poses.push_back({Vec3<T>(u(rng), u(rng), u(rng)), Mat3<T>::Identity()});
    bp.add(static_cast<BodyIndex>(i), box, poses.back());
  }
  std::vector<BodyPair> pairs;
  int step = 0;
  for (auto _ : state) {
    state.PauseTiming();
    move_all(bp, poses, step++ % 2 ? 1e-3 : -1e-3);
    state.ResumeTiming();
    bp.candidate_pairs(pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  state.counters["pairs"] = double(pairs.size());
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
