// Ray queries (world/queries.hpp) on a world of N fixed boxes and spheres at random poses in a
// cube (N = 1 000, 10 000; 0.08 bodies per m^3), beside a brute-force loop that casts the same
// ray at every body's shape (collision/ray_cast.hpp): what the broad phase saves.
//
//   query/closest_near/N   closest hit of a 100 m ray that starts 1.5 m from a body's centre,
//                          aimed at it: it hits within ~1.4 m of its start
//   query/miss/N           a 100 m ray 5 m above the cube: it enters no box of the tree
//   query/all/N            every hit of a 100 m ray across the cube
//   brute/closest_near/N   the near rays by the loop over every body
//   query/overlap/N        overlap of a 0.5 m sphere centred 1 m from a body's centre (it
//                          touches that body or a neighbour about half the time)
//   query/overlap_box/N    the same with a 0.6 m box at a random orientation (GJK per candidate)
//   brute/overlap/N        the sphere overlaps by the exact test against every body
//   query/cast_sphere/N    closest hit of a 0.25 m sphere swept 100 m from 1.5 m off a body's
//                          centre towards it (hits within ~1 m)
//   brute/cast_sphere/N    the same sweeps against every body
//
// Each iteration casts one ray (or poses one shape) of a fixed set of 1 024, cycled; the time
// is per query.
//   bench_queries --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "rigid/world/queries.hpp"
#include "scenes/scenes.hpp"

namespace {

using namespace rigid;
using W = CollisionWorld<double>;

struct Ray {
  Vec3<double> origin, direction;
};

constexpr std::size_t ray_count = 1024;
constexpr double ray_length = 100.0;

struct Scene {
  std::unique_ptr<W> world = std::make_unique<W>();
  double side = 0;  // the cube [0, side]^3 holds the body centres
  std::vector<Vec3<double>> centres;
};

Scene make_scene(int count) {
  Scene s;
  s.side = std::cbrt(count / 0.08);
  s.world->reserve(std::size_t(count));
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, s.side), size(0.2, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    const Vec3<double> x(u(rng), u(rng), u(rng));
    const Mat3<double> R = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    if (i % 2 == 0) s.world->add_body(fixed_body(Box<double>(size(rng), size(rng), size(rng))).at(x).oriented(R));
    else s.world->add_body(fixed_body(Sphere<double>(0.5 * size(rng))).at(x));
    s.centres.push_back(x);
  }
  return s;
}

Scene& scene(int count) {
  // Built on first use, once: the smoke run builds the small one only.
  if (count == 1000) {
    static Scene small = make_scene(1000);
    return small;
  }
  static Scene large = make_scene(10000);
  return large;
}

Vec3<double> random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3<double>(n(rng), n(rng), n(rng)).normalized();
}

std::vector<Ray> near_rays(const Scene& s) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, s.centres.size() - 1);
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < ray_count; ++k) {
    const Vec3<double> u = random_unit(rng);
    rays.push_back({s.centres[pick(rng)] + 1.5 * u, -u});
  }
  return rays;
}

std::vector<Ray> miss_rays(const Scene& s) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, s.side), angle(0.0, 6.283185307179586);
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < ray_count; ++k) {
    const double a = angle(rng);
    rays.push_back({Vec3<double>(u(rng), u(rng), s.side + 5.0), Vec3<double>(std::cos(a), std::sin(a), 0.0)});
  }
  return rays;
}

std::vector<Ray> across_rays(const Scene& s) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, s.side);
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < ray_count; ++k) {
    const Vec3<double> from(u(rng), u(rng), u(rng)), to(u(rng), u(rng), u(rng));
    rays.push_back({from, (to - from).normalized()});
  }
  return rays;
}

void closest(benchmark::State& state, std::vector<Ray> (*rays_of)(const Scene&)) {
  const Scene& s = scene(int(state.range(0)));
  const std::vector<Ray> rays = rays_of(s);
  std::size_t k = 0, hits = 0;
  for (auto _ : state) {
    const Ray& r = rays[k++ % ray_count];
    const auto hit = cast_ray(*s.world, r.origin, r.direction, ray_length);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_rate"] = double(hits) / double(state.iterations());
}

void all(benchmark::State& state) {
  const Scene& s = scene(int(state.range(0)));
  const std::vector<Ray> rays = across_rays(s);
  std::size_t k = 0, hits = 0;
  for (auto _ : state) {
    const Ray& r = rays[k++ % ray_count];
    const auto found = cast_ray_all(*s.world, r.origin, r.direction, ray_length);
    hits += found.size();
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["hits_per_ray"] = double(hits) / double(state.iterations());
}

// The answer without a broad phase: every body's shape, the nearest hit kept.
void brute_closest(benchmark::State& state) {
  const Scene& s = scene(int(state.range(0)));
  const std::vector<Ray> rays = near_rays(s);
  const W& w = *s.world;
  const std::vector<BodyId> ids = w.body_ids();
  std::size_t k = 0, hits = 0;
  for (auto _ : state) {
    const Ray& r = rays[k++ % ray_count];
    double best = ray_length;
    bool hit = false;
    for (const BodyId id : ids) {
      const auto h = ray_cast(*w.shape(id), w.pose(id), r.origin, r.direction, best);
      if (h) best = h->distance, hit = true;
    }
    hits += hit;
    benchmark::DoNotOptimize(best);
  }
  state.counters["hit_rate"] = double(hits) / double(state.iterations());
}

// Centres 1 m from a random body's centre, in a random direction.
std::vector<Vec3<double>> near_points(const Scene& s) {
  std::mt19937 rng(10);
  std::uniform_int_distribution<std::size_t> pick(0, s.centres.size() - 1);
  std::vector<Vec3<double>> points;
  for (std::size_t k = 0; k < ray_count; ++k) points.push_back(s.centres[pick(rng)] + random_unit(rng));
  return points;
}

void overlap_query(benchmark::State& state, bool sphere) {
  const Scene& s = scene(int(state.range(0)));
  const std::vector<Vec3<double>> points = near_points(s);
  const Shape<double> shape = sphere ? Shape<double>(Sphere<double>(0.5)) : Shape<double>(Box<double>(0.6, 0.6, 0.6));
  const Mat3<double> R = Eigen::AngleAxisd(0.5, Vec3<double>(1, 2, 3).normalized()).toRotationMatrix();
  std::size_t k = 0, found = 0;
  for (auto _ : state) {
    const auto ids = overlap(*s.world, shape, Pose<double>{points[k++ % ray_count], R});
    found += ids.size();
    benchmark::DoNotOptimize(ids.data());
  }
  state.counters["bodies_per_query"] = double(found) / double(state.iterations());
}

void brute_overlap(benchmark::State& state) {
  const Scene& s = scene(int(state.range(0)));
  const std::vector<Vec3<double>> points = near_points(s);
  const W& w = *s.world;
  const std::vector<BodyId> ids = w.body_ids();
  const Collider<double> probe(Sphere<double>(0.5));
  std::size_t k = 0, found = 0;
  for (auto _ : state) {
    const Pose<double> pose{points[k++ % ray_count], Mat3<double>::Identity()};
    for (const BodyId id : ids) found += shape_gap(probe, pose, *w.shape(id), w.pose(id)).separation <= 0.0;
    benchmark::DoNotOptimize(found);
  }
  state.counters["bodies_per_query"] = double(found) / double(state.iterations());
}

void cast_sphere(benchmark::State& state) {
  const Scene& s = scene(int(state.range(0)));
  const std::vector<Ray> rays = near_rays(s);
  const Shape<double> probe = Sphere<double>(0.25);
  std::size_t k = 0, hits = 0;
  for (auto _ : state) {
    const Ray& r = rays[k++ % ray_count];
    const auto hit = cast_shape(*s.world, probe, Pose<double>{r.origin, Mat3<double>::Identity()}, r.direction, ray_length);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_rate"] = double(hits) / double(state.iterations());
}

void brute_cast_sphere(benchmark::State& state) {
  const Scene& s = scene(int(state.range(0)));
  const std::vector<Ray> rays = near_rays(s);
  const W& w = *s.world;
  const std::vector<BodyId> ids = w.body_ids();
  const Collider<double> probe(Sphere<double>(0.25));
  std::size_t k = 0, hits = 0;
  for (auto _ : state) {
    const Ray& r = rays[k++ % ray_count];
    const Pose<double> start{r.origin, Mat3<double>::Identity()};
    double best = ray_length;
    bool hit = false;
    for (const BodyId id : ids) {
      const auto c = shape_cast(probe, start, r.direction, best, *w.shape(id), w.pose(id));
      if (c) best = c->distance, hit = true;
    }
    hits += hit;
    benchmark::DoNotOptimize(best);
  }
  state.counters["hit_rate"] = double(hits) / double(state.iterations());
}

BENCHMARK_CAPTURE(closest, near, near_rays)->Name("query/closest_near")->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(closest, miss, miss_rays)->Name("query/miss")->Arg(1000)->Arg(10000);
BENCHMARK(all)->Name("query/all")->Arg(1000)->Arg(10000);
BENCHMARK(brute_closest)->Name("brute/closest_near")->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(overlap_query, sphere, true)->Name("query/overlap")->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(overlap_query, box, false)->Name("query/overlap_box")->Arg(1000)->Arg(10000);
BENCHMARK(brute_overlap)->Name("brute/overlap")->Arg(1000)->Arg(10000);
BENCHMARK(cast_sphere)->Name("query/cast_sphere")->Arg(1000)->Arg(10000);
BENCHMARK(brute_cast_sphere)->Name("brute/cast_sphere")->Arg(1000)->Arg(10000);

}  // namespace
