// Box-box manifolds, the closed form (box_box.hpp, what the narrow phase runs) against the path
// it replaced (FCL's box-box for the normal, then the manifold clipped around it: kept as
// detail::append_contacts_fcl), on the same poses:
//   resting   a unit cube 1 mm into a 2 m slab, tilted by 5e-4 rad about (1, 2, 0): 4 points
//   turned    the same on a unit cube, turned 45 degrees about the normal: 8 points (octagon)
//   random    256 random penetrating pairs of random boxes (face and edge axes), cycled
//
//   bench_box_box                                 all
//   bench_box_box --benchmark_filter=random       the random poses only
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "rigid/collision.hpp"

using namespace rigid;
using T = double;

namespace {

struct Case {
  Collider<T> a, b;
  Pose<T> pa, pb;
};

std::vector<Case> resting(double turn, double slab) {
  const Mat3<T> R = Eigen::AngleAxisd(5e-4, Vec3<T>(1, 2, 0).normalized()).toRotationMatrix() *
                    Eigen::AngleAxisd(turn, Vec3<T>::UnitZ()).toRotationMatrix();
  Pose<T> pa;
  pa.position = Vec3<T>(0.1, 0, 1 - 1e-3);
  pa.rotation = R;
  std::vector<Case> out;
  out.push_back(Case{Collider<T>(Box<T>(1, 1, 1)), Collider<T>(Box<T>(slab, slab, 1)), pa, Pose<T>()});
  return out;
}

std::vector<Case> random_cases() {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> size(0.3, 2.0), u(-1, 1);
  std::normal_distribution<double> g(0, 1);
  auto rotation = [&] { return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix(); };
  std::vector<Case> out;
  while (out.size() < 256) {
    const Box<T> ba(size(rng), size(rng), size(rng)), bb(size(rng), size(rng), size(rng));
    Pose<T> pb, pa;
    pb.rotation = rotation();
    pa.rotation = rotation();
    Vec3<T> dir(u(rng), u(rng), u(rng));
    if (!(dir.norm() > 0.1)) continue;
    dir.normalize();
    // Bisect the distance along dir where they touch, then go 2 % of the smaller box in.
    double lo = 0, hi = 10;
    BoxBoxManifold<T> m;
    for (int k = 0; k < 50; ++k) {
      pa.position = (lo + hi) / 2 * dir;
      (box_box_manifold(ba, pa, bb, pb, T(0), T(0), m) == BoxBoxStatus::apart ? hi : lo) = (lo + hi) / 2;
    }
    pa.position = (lo - 0.02 * std::min(ba.sides.minCoeff(), bb.sides.minCoeff())) * dir;
    out.push_back(Case{Collider<T>(ba), Collider<T>(bb), pa, pb});
  }
  return out;
}

template <bool closed_form>
void manifold(benchmark::State& state, const std::vector<Case>& cases) {
  std::vector<Contact<T>> out;
  out.reserve(64);
  std::size_t i = 0, n = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ % cases.size()];
    out.clear();
    if constexpr (closed_form) n += append_contacts(c.a, c.pa, 0, c.b, c.pb, 1, out);
    else n += detail::append_contacts_fcl(c.a, c.pa, 0, c.b, c.pb, 1, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["contacts"] = benchmark::Counter(double(n) / double(std::max<std::size_t>(i, 1)));
}

// The separating-axis routine alone (no Contact vector, no merge).
void sat_only(benchmark::State& state, const std::vector<Case>& cases) {
  BoxBoxManifold<T> m;
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ % cases.size()];
    benchmark::DoNotOptimize(box_box_manifold(std::get<Box<T>>(c.a.shape()), c.pa, std::get<Box<T>>(c.b.shape()), c.pb,
                                              T(1e-6), T(0), m));
    benchmark::DoNotOptimize(m.count);
  }
}

const int registered = [] {
  static const std::vector<std::pair<std::string, std::vector<Case>>> sets{
      {"resting", resting(0, 2)}, {"turned", resting(0.785398, 1)}, {"random", random_cases()}};
  for (const auto& [name, cases] : sets) {
    const auto* cs = &cases;
    benchmark::RegisterBenchmark(("box_box/" + name + "/fcl_clip").c_str(),
                                 [cs](benchmark::State& s) { manifold<false>(s, *cs); });
    benchmark::RegisterBenchmark(("box_box/" + name + "/closed_form").c_str(),
                                 [cs](benchmark::State& s) { manifold<true>(s, *cs); });
    benchmark::RegisterBenchmark(("box_box/" + name + "/sat_only").c_str(),
                                 [cs](benchmark::State& s) { sat_only(s, *cs); });
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
