#pragma once
// Shapes and scenes shared by the collision tests.

#include <random>

#include "rigid/collision.hpp"
#include "rigid/mesh/primitives/tessellation.hpp"

namespace rigid::test {

// The 8 corners of the box [-h, h]^3 (scaled per axis).
template <Scalar T>
std::vector<Vec3<T>> box_corners(const Vec3<T>& h) {
  std::vector<Vec3<T>> p;
  for (int i = 0; i < 8; ++i) p.push_back(Vec3<T>(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z()));
  return p;
}

// A closed, outward cube mesh of the given half extents (12 triangles), optionally shifted.
template <Scalar T>
TriangleMesh<T> cube_mesh(const Vec3<T>& h, const Vec3<T>& shift = Vec3<T>::Zero()) {
  TriangleMesh<T> m;
  for (const auto& c : box_corners(h)) m.vertices.push_back(c + shift);
  // Corner index bits: x = 1, y = 2, z = 4. Each face as two counter-clockwise triangles.
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // z-
                 {4, 5, 7}, {4, 7, 6},   // z+
                 {0, 1, 5}, {0, 5, 4},   // y-
                 {2, 6, 7}, {2, 7, 3},   // y+
                 {0, 4, 6}, {0, 6, 2},   // x-
                 {1, 3, 7}, {1, 7, 5}};  // x+
  return m;
}

// A non-convex closed mesh: the cube [-h, h]^3 without its +x +z quarter (an L-shaped prism
// along y), volume 6 h^3.
template <Scalar T>
TriangleMesh<T> l_prism_mesh(T h) {
  // Profile in (x, z): an L, extruded along y over [-h, h].
  const std::vector<std::array<T, 2>> profile{{-h, -h}, {h, -h}, {h, T(0)}, {T(0), T(0)}, {T(0), h}, {-h, h}};
  TriangleMesh<T> m;
  for (T y : {-h, h})
    for (const auto& p : profile) m.vertices.push_back(Vec3<T>(p[0], y, p[1]));
  const std::uint32_t n = 6;
  // Side walls: quad (i, i+1) at y = -h (index i) and y = +h (index i + n).
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    m.triangles.push_back({i, j + n, j});
    m.triangles.push_back({i, i + n, j + n});
  }
  // Caps: a fan over the L (its pieces {0,1,2,3} and {0,3,4,5} are convex). The profile is
  // counter-clockwise in (x, z), so its fan faces e_x x e_z = -y: the y = -h cap as is.
  for (const auto& t : std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}) {
    m.triangles.push_back(t);
    m.triangles.push_back({t[0] + n, t[2] + n, t[1] + n});
  }
  return m;
}

// A non-convex terrain tile: an n x n grid of bumps z = 0.05 sin(3x) cos(2y) over a square of
// the given size, closed underneath by triangles to one vertex at z = -1.
template <Scalar T>
TriangleMesh<T> terrain_mesh(int n, T size) {
  return tessellate::bumpy_terrain<T>(n, size);
}

template <Scalar T>
Mat3<T> random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix().cast<T>();
}

template <Scalar T>
Pose<T> random_pose(std::mt19937_64& rng, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  return {Vec3<double>(u(rng), u(rng), u(rng)).cast<T>(), random_rotation<T>(rng)};
}

}  // namespace rigid::test
