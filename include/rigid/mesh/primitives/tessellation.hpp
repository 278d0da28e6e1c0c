#pragma once
/// @file
/// Closed, outward-wound triangle meshes of simple solids, for tests, benchmarks and quick
/// scenes. Curved surfaces are inscribed: every vertex lies on the exact surface, so volumes
/// converge from below with the square of the segment angle.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "rigid/error.hpp"
#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid::tessellate {

namespace detail {
template <Scalar T>
void add_quad(TriangleMesh<T>& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  m.triangles.push_back({a, b, c});
  m.triangles.push_back({a, c, d});
}
template <Scalar T>
void require_positive(T value, const char* what) {
  if (!(value > T(0)) || !std::isfinite(value))
    throw InvalidArgument(rigid::detail::concat(what, " must be finite and > 0, got ", value));
}
inline void require_count(int value, int minimum, const char* what) {
  if (value < minimum)
    throw InvalidArgument(rigid::detail::concat(what, " must be >= ", minimum, ", got ", value));
}
}  // namespace detail

/// Axis-aligned box centred on the origin; sides are the full edge lengths (m). 12 triangles.
template <Scalar T>
[[nodiscard]] TriangleMesh<T> box(const Vec3<T>& sides) {
  for (int k = 0; k < 3; ++k) detail::require_positive(sides[k], "box side length");
  TriangleMesh<T> m;
  // Vertex i has x = bit 0, y = bit 1, z = bit 2 of i (0: minus side, 1: plus side).
  for (std::uint32_t i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? T(0.5) : T(-0.5)) * sides.x(), (i & 2 ? T(0.5) : T(-0.5)) * sides.y(),
                            (i & 4 ? T(0.5) : T(-0.5)) * sides.z());
  m.triangles.reserve(12);
  detail::add_quad(m, 0, 4, 6, 2);  // -x
  detail::add_quad(m, 1, 3, 7, 5);  // +x
  detail::add_quad(m, 0, 1, 5, 4);  // -y
  detail::add_quad(m, 2, 6, 7, 3);  // +y
  detail::add_quad(m, 0, 2, 3, 1);  // -z
  detail::add_quad(m, 4, 5, 7, 6);  // +z
  return m;
}

/// Latitude-longitude sphere centred on the origin, radius in m: `slices` segments around z,
/// `stacks` bands from pole to pole. 2 slices (stacks - 1) triangles.
template <Scalar T>
[[nodiscard]] TriangleMesh<T> uv_sphere(T radius, int slices, int stacks) {
  detail::require_positive(radius, "sphere radius");
  detail::require_count(slices, 3, "sphere slices");
  detail::require_count(stacks, 2, "sphere stacks");
  const T pi = std::numbers::pi_v<T>;
  TriangleMesh<T> m;
  m.vertices.reserve(std::size_t(slices) * std::size_t(stacks - 1) + 2);
  m.triangles.reserve(2 * std::size_t(slices) * std::size_t(stacks - 1));
  m.vertices.emplace_back(T(0), T(0), radius);
  for (int i = 1; i < stacks; ++i) {
    const T theta = pi * T(i) / T(stacks);
    for (int j = 0; j < slices; ++j) {
      const T phi = T(2) * pi * T(j) / T(slices);
      m.vertices.emplace_back(radius * std::sin(theta) * std::cos(phi),
                              radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta));
    }
  }
  const auto south = std::uint32_t(m.vertices.size());
  m.vertices.emplace_back(T(0), T(0), -radius);
  const auto ring = [slices](int i, int j) { return std::uint32_t(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i)
    for (int j = 0; j < slices; ++j) detail::add_quad(m, ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1));
  for (int j = 0; j < slices; ++j) m.triangles.push_back({ring(stacks - 1, j), south, ring(stacks - 1, j + 1)});
  return m;
}

/// Regular-polygon prism with its axis along z, centred on the origin; radius and height (the
/// full length) in m. 4 segments triangles.
template <Scalar T>
[[nodiscard]] TriangleMesh<T> cylinder(T radius, T height, int segments) {
  detail::require_positive(radius, "cylinder radius");
  detail::require_positive(height, "cylinder height");
  detail::require_count(segments, 3, "cylinder segments");
  const T pi = std::numbers::pi_v<T>;
  const auto n = std::uint32_t(segments);
  TriangleMesh<T> m;
  m.vertices.reserve(2 * n + 2);
  m.triangles.reserve(4 * n);
  for (int top = 0; top < 2; ++top)
    for (std::uint32_t j = 0; j < n; ++j) {
      const T phi = T(2) * pi * T(j) / T(n);
      m.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), (top ? T(0.5) : T(-0.5)) * height);
    }
  const std::uint32_t bottom_centre = 2 * n, top_centre = 2 * n + 1;
  m.vertices.emplace_back(T(0), T(0), T(-0.5) * height);
  m.vertices.emplace_back(T(0), T(0), T(0.5) * height);
  for (std::uint32_t j = 0; j < n; ++j) {
    const std::uint32_t k = (j + 1) % n;
    detail::add_quad(m, j, k, n + k, n + j);
    m.triangles.push_back({top_centre, n + j, n + k});
    m.triangles.push_back({bottom_centre, k, j});
  }
  return m;
}

/// Torus around z centred on the origin: tube centre-line radius `major`, tube radius
/// `minor` < major (m). 2 major_segments minor_segments triangles.
template <Scalar T>
[[nodiscard]] TriangleMesh<T> torus(T major, T minor, int major_segments, int minor_segments) {
  detail::require_positive(major, "torus major radius");
  detail::require_positive(minor, "torus minor radius");
  if (!(minor < major))
    throw InvalidArgument(rigid::detail::concat("torus minor radius ", minor,
                                                " must be below the major radius ", major));
  detail::require_count(major_segments, 3, "torus major segments");
  detail::require_count(minor_segments, 3, "torus minor segments");
  const T pi = std::numbers::pi_v<T>;
  const auto nu = std::uint32_t(major_segments), nv = std::uint32_t(minor_segments);
  TriangleMesh<T> m;
  m.vertices.reserve(std::size_t(nu) * nv);
  m.triangles.reserve(2 * std::size_t(nu) * nv);
  for (std::uint32_t i = 0; i < nu; ++i) {
    const T u = T(2) * pi * T(i) / T(nu);
    for (std::uint32_t j = 0; j < nv; ++j) {
      const T v = T(2) * pi * T(j) / T(nv);
      const T rho = major + minor * std::cos(v);
      m.vertices.emplace_back(rho * std::cos(u), rho * std::sin(u), minor * std::sin(v));
    }
  }
  const auto at = [nu, nv](std::uint32_t i, std::uint32_t j) { return (i % nu) * nv + (j % nv); };
  // (u, v) is a right-handed surface parametrisation with outward normal dP/du x dP/dv.
  for (std::uint32_t i = 0; i < nu; ++i)
    for (std::uint32_t j = 0; j < nv; ++j) detail::add_quad(m, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return m;
}

/// A non-convex test surface: an n x n grid of size x size metres with bumps of height
/// 0.05 sin(3x) cos(2y), closed underneath by triangles from each boundary edge down to one
/// vertex at z = -1, so it is a valid closed, outward mesh.
template <Scalar T>
[[nodiscard]] TriangleMesh<T> bumpy_terrain(int n, T size) {
  TriangleMesh<T> m;
  auto height = [](T x, T y) { return T(0.05) * std::sin(T(3) * x) * std::cos(T(2) * y); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const T x = size * (T(i) / T(n) - T(0.5)), y = size * (T(j) / T(n) - T(0.5));
      m.vertices.push_back(Vec3<T>(x, y, height(x, y)));
    }
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  const auto bottom = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back(Vec3<T>(T(0), T(0), T(-1)));
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({id(i + 1, 0), id(i, 0), bottom});
    m.triangles.push_back({id(i, n), id(i + 1, n), bottom});
    m.triangles.push_back({id(0, i), id(0, i + 1), bottom});
    m.triangles.push_back({id(n, i + 1), id(n, i), bottom});
  }
  return m;
}

}  // namespace rigid::tessellate
