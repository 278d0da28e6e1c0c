#pragma once
/// @file
/// A triangle mesh of a collision shape, in body coordinates, for renderers and exporters:
/// closed and outward-wound for every bounded shape (spheres, cylinders and capsules inscribed:
/// every vertex on the exact surface). With `segments` a multiple of 4 and `stacks` even (the
/// defaults) vertices sit on the body axes, so the mesh's bounding box is exactly the shape's.
///
/// A half-space is infinite, so it is drawn as a finite square of side `half_space_size` in its
/// boundary plane, centred on the plane's point nearest the body origin and facing out of the
/// solid (two triangles, open: draw it double-sided).

#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <type_traits>
#include <variant>
#include <vector>

#include "rigid/collision/shapes.hpp"
#include "rigid/error.hpp"
#include "rigid/mesh/primitives/tessellation.hpp"

namespace rigid {

/// How finely shape_mesh tessellates round shapes.
template <Scalar T>
struct ShapeMeshDetail {
  int segments = 24;         ///< around a sphere's, cylinder's or capsule's axis (>= 3)
  int stacks = 12;           ///< pole to pole on a sphere or capsule (even, >= 2)
  T half_space_size = T(20);  ///< m: side of the square a half-space is drawn as
};

namespace detail {

/// A closed surface of revolution about z: a pole at z_top, rings (radius, z) from top to
/// bottom, a pole at z_bottom. Triangles wind outward (counter-clockwise seen from outside).
template <Scalar T>
TriangleMesh<T> lathe(T z_top, const std::vector<std::pair<T, T>>& rings, T z_bottom, int segments) {
  const T pi = std::numbers::pi_v<T>;
  const auto n = static_cast<std::uint32_t>(segments);
  TriangleMesh<T> m;
  m.vertices.reserve(rings.size() * n + 2);
  m.vertices.emplace_back(T(0), T(0), z_top);
  for (const auto& [radius, z] : rings)
    for (std::uint32_t j = 0; j < n; ++j) {
      const T phi = T(2) * pi * T(j) / T(n);
      m.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), z);
    }
  const auto south = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.emplace_back(T(0), T(0), z_bottom);
  const auto at = [n](std::size_t ring, std::uint32_t j) { return static_cast<std::uint32_t>(1 + ring * n + (j % n)); };
  const std::size_t last = rings.size() - 1;
  for (std::uint32_t j = 0; j < n; ++j) m.triangles.push_back({0, at(0, j), at(0, j + 1)});
  for (std::size_t i = 0; i < last; ++i)
    for (std::uint32_t j = 0; j < n; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (std::uint32_t j = 0; j < n; ++j) m.triangles.push_back({at(last, j), south, at(last, j + 1)});
  return m;
}

template <Scalar T>
TriangleMesh<T> capsule_mesh(T radius, T cylinder_height, int segments, int stacks) {
  const T pi = std::numbers::pi_v<T>;
  const T half = cylinder_height / T(2);
  std::vector<std::pair<T, T>> rings;
  // Upper hemisphere down to its equator at +half, lower one from its equator at -half: the
  // band between the two equator rings is the cylinder.
  for (int i = 1; i <= stacks / 2; ++i) {
    const T theta = pi * T(i) / T(stacks);
    rings.emplace_back(radius * std::sin(theta), half + radius * std::cos(theta));
  }
  for (int i = stacks / 2; i < stacks; ++i) {
    const T theta = pi * T(i) / T(stacks);
    rings.emplace_back(radius * std::sin(theta), -half + radius * std::cos(theta));
  }
  return lathe(half + radius, rings, -half - radius, segments);
}

template <Scalar T>
TriangleMesh<T> half_space_square(const HalfSpace<T>& plane, T size) {
  const Vec3<T>& n = plane.normal;
  // Any unit u orthogonal to n, then v = n x u: (u, v, n) is right-handed, so u, v, -u, -v
  // go counter-clockwise seen from the side n points to (outside the solid).
  const Vec3<T> helper = std::abs(n.x()) < T(0.9) ? Vec3<T>::UnitX() : Vec3<T>::UnitY();
  const Vec3<T> u = (helper - n * n.dot(helper)).normalized();
  const Vec3<T> v = n.cross(u);
  const Vec3<T> centre = plane.offset * n;
  const T h = size / T(2);
  TriangleMesh<T> m;
  m.vertices = {centre + h * (-u - v), centre + h * (u - v), centre + h * (u + v), centre + h * (-u + v)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

}  // namespace detail

/// Triangles for drawing shape (body coordinates, m); a half-space becomes a square of side
/// how.half_space_size.
template <Scalar T>
[[nodiscard]] TriangleMesh<T> shape_mesh(const Shape<T>& shape, const ShapeMeshDetail<T>& how = {}) {
  if (how.segments < 3) throw InvalidArgument(detail::concat("shape mesh segments must be >= 3, got ", how.segments));
  if (how.stacks < 2 || how.stacks % 2 != 0)
    throw InvalidArgument(detail::concat("shape mesh stacks must be even and >= 2, got ", how.stacks));
  if (!(how.half_space_size > T(0)) || !std::isfinite(how.half_space_size))
    throw InvalidArgument(detail::concat("half-space drawing size must be finite and > 0, got ", how.half_space_size));
  return std::visit(
      [&](const auto& s) -> TriangleMesh<T> {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) return tessellate::uv_sphere(s.radius, how.segments, how.stacks);
        else if constexpr (std::is_same_v<S, Box<T>>) return tessellate::box(s.sides);
        else if constexpr (std::is_same_v<S, Capsule<T>>) {
          if (s.cylinder_height == T(0)) return tessellate::uv_sphere(s.radius, how.segments, how.stacks);
          return detail::capsule_mesh(s.radius, s.cylinder_height, how.segments, how.stacks);
        } else if constexpr (std::is_same_v<S, Cylinder<T>>) return tessellate::cylinder(s.radius, s.height, how.segments);
        else if constexpr (std::is_same_v<S, HalfSpace<T>>) return detail::half_space_square(s, how.half_space_size);
        else if constexpr (std::is_same_v<S, ConvexHull<T>>) return TriangleMesh<T>{s.data->vertices, s.data->triangles};
        else if constexpr (std::is_same_v<S, Mesh<T>>) return *s.data;
        else {  // a compound: its children's triangles, each moved to its pose, in one mesh
          TriangleMesh<T> all;
          for (const CompoundChild<T>& c : s.data->children) {
            const TriangleMesh<T> part = shape_mesh(c.shape, how);
            const auto offset = static_cast<std::uint32_t>(all.vertices.size());
            for (const auto& v : part.vertices) all.vertices.push_back(c.pose.to_world(v));
            for (const auto& t : part.triangles) all.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
          }
          return all;
        }
      },
      shape);
}

}  // namespace rigid
