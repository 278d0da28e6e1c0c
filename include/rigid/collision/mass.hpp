#pragma once
// Mass properties of a shape from a density or a total mass.
//
// The primitives use the closed forms of MassProperties (centred, axes along the body axes).
// A convex hull or a closed mesh uses the divergence theorem: the solid is the signed sum of
// the tetrahedra (c, a, b, d) that each outward triangle (a, b, d) spans with a reference
// point c, and for a tetrahedron with vertices v0..v3 (relative to c) and signed volume V
//     integral x dV     = V/4  (v0 + v1 + v2 + v3)
//     integral x x^T dV = V/20 (sum_i v_i v_i^T + (sum_i v_i)(sum_i v_i)^T)
// (Tonon 2004, "Explicit exact formulas for the 3-D tetrahedron inertia tensor in terms of its
// vertex coordinates", J. Math. Stat. 1; the same integrals as Mirtich 1996 and Eberly's
// "Polyhedral Mass Properties (Revisited)"). Then I = tr(C) E - C for C = rho integral x x^T,
// shifted to the centre of mass by the parallel-axis theorem. The reference point is the
// vertex mean, so that coordinates far from the origin do not cancel digits.
//
// A half-space is infinite: it has no mass, and asking for it is an error (use it for static
// bodies only).

#include <algorithm>
#include <numbers>

#include "rigid/body/mass_properties.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid {

template <Scalar T>
struct Density {
  T value;  // kg / m^3
};
template <Scalar T>
struct TotalMass {
  T value;  // kg
};

template <Scalar T>
struct ShapeMassProperties {
  MassProperties<T> properties;  // about centre_of_mass, in body axes
  Vec3<T> centre_of_mass;        // body frame; zero for the primitives. A body's frame must sit at
                                 // its centre of mass (DESIGN.md §1): shift the vertices by
                                 // -centre_of_mass (recentred() below) before using the shape.
  T volume;
};

// Volume, first moment and second moment (about the origin) of a closed, outward-oriented
// triangle surface. Throws unless every directed edge has exactly one reversed twin (closed
// and consistently oriented) and the volume is positive.
template <Scalar T>
struct PolyhedronIntegrals {
  T volume;
  Vec3<T> centroid;
  Mat3<T> second_moment_about_centroid;  // integral (x - c)(x - c)^T dV
};

template <Scalar T>
[[nodiscard]] PolyhedronIntegrals<T> polyhedron_integrals(const std::vector<Vec3<T>>& vertices,
                                                          const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                                          const char* what = "mesh") {
  // Closedness: sort the directed edges and look up each one's twin.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(triangles.size() * 3);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) edges.push_back({t[k], t[(k + 1) % 3]});
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (i + 1 < edges.size() && edges[i] == edges[i + 1])
      throw InvalidArgument(detail::concat(what, " is not consistently oriented: directed edge ", edges[i].first,
                                           " -> ", edges[i].second, " occurs twice"));
    if (!std::binary_search(edges.begin(), edges.end(), std::pair{edges[i].second, edges[i].first}))
      throw InvalidArgument(detail::concat(what, " is not closed: edge ", edges[i].first, " -> ", edges[i].second,
                                           " has no opposite edge"));
  }
  Vec3<T> ref = Vec3<T>::Zero();
  for (const auto& v : vertices) ref += v;
  ref /= T(vertices.size());

  T vol = 0;
  Vec3<T> first = Vec3<T>::Zero();
  Mat3<T> second = Mat3<T>::Zero();
  for (const auto& t : triangles) {
    const Vec3<T> a = vertices[t[0]] - ref, b = vertices[t[1]] - ref, c = vertices[t[2]] - ref;
    const T v = a.dot(b.cross(c)) / T(6);  // the fourth vertex is the reference point (0)
    const Vec3<T> s = a + b + c;
    vol += v;
    first += v / T(4) * s;
    second += v / T(20) * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(vol > T(0)) || !std::isfinite(vol))
    throw InvalidArgument(detail::concat(what, " has volume ", vol,
                                         " (it must be positive: are the triangles inside out?)"));
  const Vec3<T> c = first / vol;
  return {vol, c + ref, second - vol * c * c.transpose()};
}

namespace detail {
template <Scalar T>
[[nodiscard]] MassProperties<T> from_second_moment(T mass, T volume, const Mat3<T>& C) {
  const Mat3<T> Cm = (mass / volume) * C;
  return MassProperties<T>(mass, Mat3<T>(Cm.trace() * Mat3<T>::Identity() - Cm));
}
}  // namespace detail

template <Scalar T>
[[nodiscard]] T volume(const Shape<T>& shape) {
  constexpr T pi = std::numbers::pi_v<T>;
  return std::visit(
      [&](const auto& s) -> T {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) return T(4) / T(3) * pi * s.radius * s.radius * s.radius;
        else if constexpr (std::is_same_v<S, Box<T>>) return s.sides.prod();
        else if constexpr (std::is_same_v<S, Capsule<T>>)
          return pi * s.radius * s.radius * (s.cylinder_height + T(4) / T(3) * s.radius);
        else if constexpr (std::is_same_v<S, Cylinder<T>>) return pi * s.radius * s.radius * s.height;
        else if constexpr (std::is_same_v<S, HalfSpace<T>>) return std::numeric_limits<T>::infinity();
        else if constexpr (std::is_same_v<S, ConvexHull<T>>)
          return polyhedron_integrals(s.data->vertices, s.data->triangles, "convex hull").volume;
        else return polyhedron_integrals(s.data->vertices, s.data->triangles).volume;
      },
      shape);
}

template <Scalar T>
[[nodiscard]] ShapeMassProperties<T> mass_properties(const Shape<T>& shape, TotalMass<T> m) {
  return std::visit(
      [&](const auto& s) -> ShapeMassProperties<T> {
        using S = std::decay_t<decltype(s)>;
        const Vec3<T> zero = Vec3<T>::Zero();
        if constexpr (std::is_same_v<S, Sphere<T>>) {
          return {MassProperties<T>::solid_sphere(m.value, s.radius), zero, volume(shape)};
        } else if constexpr (std::is_same_v<S, Box<T>>) {
          return {MassProperties<T>::solid_box(m.value, s.sides), zero, volume(shape)};
        } else if constexpr (std::is_same_v<S, Capsule<T>>) {
          return {MassProperties<T>::solid_capsule(m.value, s.radius, s.cylinder_height), zero, volume(shape)};
        } else if constexpr (std::is_same_v<S, Cylinder<T>>) {
          return {MassProperties<T>::solid_cylinder(m.value, s.radius, s.height), zero, volume(shape)};
        } else if constexpr (std::is_same_v<S, HalfSpace<T>>) {
          throw InvalidArgument("a half-space is infinite and has no mass properties; make it a static body");
        } else {
          const auto integrals = std::is_same_v<S, ConvexHull<T>>
                                     ? polyhedron_integrals(s.data->vertices, s.data->triangles, "convex hull")
                                     : polyhedron_integrals(s.data->vertices, s.data->triangles);
          return {detail::from_second_moment(m.value, integrals.volume, integrals.second_moment_about_centroid),
                  integrals.centroid, integrals.volume};
        }
      },
      shape);
}

template <Scalar T>
[[nodiscard]] ShapeMassProperties<T> mass_properties(const Shape<T>& shape, Density<T> rho) {
  if (!(rho.value > T(0)) || !std::isfinite(rho.value))
    throw InvalidArgument(detail::concat("density must be finite and > 0, got ", rho.value));
  return mass_properties(shape, TotalMass<T>{rho.value * volume(shape)});
}

// The same hull or mesh with its vertices shifted by -offset (so that passing the
// centre_of_mass of mass_properties puts the body origin at the centre of mass). Primitives
// are returned as they are when offset is zero and rejected otherwise (they are centred by
// definition).
template <Scalar T>
[[nodiscard]] Shape<T> recentred(const Shape<T>& shape, const Vec3<T>& offset) {
  return std::visit(
      [&](const auto& s) -> Shape<T> {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, ConvexHull<T>>) {
          auto d = std::make_shared<ConvexHullData<T>>(*s.data);
          for (auto& v : d->vertices) v -= offset;
          return ConvexHull<T>{std::move(d)};
        } else if constexpr (std::is_same_v<S, Mesh<T>>) {
          TriangleMesh<T> m = *s.data;
          for (auto& v : m.vertices) v -= offset;
          return Mesh<T>(std::move(m));
        } else {
          if (offset != Vec3<T>::Zero())
            throw InvalidArgument("only a convex hull or a mesh can be recentred; primitives are centred already");
          return s;
        }
      },
      shape);
}

}  // namespace rigid
