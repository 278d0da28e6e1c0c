// Error of tessellated solids against their closed forms as the tessellation is refined, and
// the observed order log2(e(n) / e(2n)). Not timed: it prints the table the mesh tests check
// (tests/mesh/test_mesh_mass.cpp, "[convergence]").
#include <cmath>
#include <cstdio>
#include <numbers>

#include "rigid/mesh/all.hpp"

namespace {

using T = double;
using rigid::Mat3;
using rigid::Vec3;

T rel_err(const Mat3<T>& a, const Mat3<T>& b) { return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff(); }

void row(int n, std::size_t triangles, T eV, T eI, T& pV, T& pI) {
  std::printf("%6d %9zu  %.4e  %.4e", n, triangles, eV, eI);
  if (pV > 0) std::printf("  %7.4f  %7.4f", std::log2(pV / eV), std::log2(pI / eI));
  std::printf("  %8.4f  %8.4f\n", eV * n * n, eI * n * n);
  pV = eV;
  pI = eI;
}

}  // namespace

int main() {
  const T pi = std::numbers::pi_v<T>;
  const char* header = "     n triangles   err(V)      err(I)      order V  order I   eV*n^2    eI*n^2\n";
  {
    std::printf("UV sphere r = 1.3, n slices, n/2 stacks, against the solid sphere\n%s", header);
    const T r = 1.3, V = 4 * pi * r * r * r / 3;
    const auto exact = rigid::MassProperties<T>::solid_sphere(V, r);
    T pV = 0, pI = 0;
    for (int n = 8; n <= 1024; n *= 2) {
      const auto mesh = rigid::tessellate::uv_sphere(r, n, n / 2);
      const auto p = rigid::mesh_mass_properties(mesh);
      row(n, mesh.triangles.size(), std::abs(p.volume - V) / V, rel_err(p.inertia, exact.I_body()), pV, pI);
    }
  }
  {
    std::printf("\nregular prism r = 0.8, h = 2.5, n sides, against the solid cylinder\n%s", header);
    const T r = 0.8, h = 2.5, V = pi * r * r * h;
    const auto exact = rigid::MassProperties<T>::solid_cylinder(V, r, h);
    T pV = 0, pI = 0;
    for (int n = 8; n <= 1024; n *= 2) {
      const auto mesh = rigid::tessellate::cylinder(r, h, n);
      const auto p = rigid::mesh_mass_properties(mesh);
      row(n, mesh.triangles.size(), std::abs(p.volume - V) / V, rel_err(p.inertia, exact.I_body()), pV, pI);
    }
  }
  {
    std::printf("\ntorus R = 2, r = 0.5, 2n x n segments, against the solid torus\n%s", header);
    const T R = 2, r = 0.5, V = 2 * pi * pi * R * r * r;
    const Mat3<T> I = Vec3<T>(V * (R * R / 2 + 5 * r * r / 8), V * (R * R / 2 + 5 * r * r / 8),
                              V * (R * R + 3 * r * r / 4)).asDiagonal();
    T pV = 0, pI = 0;
    for (int n = 8; n <= 512; n *= 2) {
      const auto mesh = rigid::tessellate::torus(R, r, 2 * n, n);
      const auto p = rigid::mesh_mass_properties(mesh);
      row(n, mesh.triangles.size(), std::abs(p.volume - V) / V, rel_err(p.inertia, I), pV, pI);
    }
  }
}
