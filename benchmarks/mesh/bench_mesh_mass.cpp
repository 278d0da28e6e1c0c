// Mesh mass properties: triangles per second for UV spheres from 48 to ~1M triangles
// (slices = 2 stacks, 2 slices (stacks - 1) triangles). Three stages, so the cost of each is
// visible: the integrals alone, validation alone (dominated by sorting 3n edges), and the
// public call that does both. The argument is the triangle count.
#include <benchmark/benchmark.h>

#include <cmath>

#include "rigid/mesh/all.hpp"

namespace {

// stacks for about `triangles` triangles: 2 (2 s)(s - 1) = triangles.
template <typename T>
rigid::TriangleMesh<T> sphere_with(std::int64_t triangles) {
  const int stacks = int(std::lround(0.5 + std::sqrt(0.25 + double(triangles) / 4.0)));
  return rigid::tessellate::uv_sphere(T(1), 2 * stacks, stacks);
}

template <typename T>
void BM_Integrals(benchmark::State& state) {
  const auto mesh = sphere_with<T>(state.range(0));
  const rigid::Vec3<T> o = rigid::bounding_box_centre(mesh);
  for (auto _ : state) {
    auto in = rigid::solid_integrals(mesh, o);
    benchmark::DoNotOptimize(in);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangles.size()));
  state.counters["triangles"] = double(mesh.triangles.size());
}

template <typename T>
void BM_Validate(benchmark::State& state) {
  const auto mesh = sphere_with<T>(state.range(0));
  for (auto _ : state) {
    auto v = rigid::validate_solid(mesh);
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangles.size()));
  state.counters["triangles"] = double(mesh.triangles.size());
}

template <typename T>
void BM_MeshMassProperties(benchmark::State& state) {
  const auto mesh = sphere_with<T>(state.range(0));
  for (auto _ : state) {
    auto p = rigid::mesh_mass_properties(mesh);
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangles.size()));
  state.counters["triangles"] = double(mesh.triangles.size());
}

// Actual counts: 48 (stacks 4, the smoke test's size), 10'200 (stacks 51), 1'002'000 (stacks 501).
#define RIGID_MESH_SIZES ->Arg(48)->Arg(10'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)
BENCHMARK_TEMPLATE(BM_Integrals, float) RIGID_MESH_SIZES;
BENCHMARK_TEMPLATE(BM_Integrals, double) RIGID_MESH_SIZES;
BENCHMARK_TEMPLATE(BM_Integrals, long double) RIGID_MESH_SIZES;
BENCHMARK_TEMPLATE(BM_Validate, double) RIGID_MESH_SIZES;
BENCHMARK_TEMPLATE(BM_MeshMassProperties, double) RIGID_MESH_SIZES;

}  // namespace

BENCHMARK_MAIN();
