#pragma once
/// @file
/// Mass properties of a shape from a density or a total mass.
///
/// The primitives use the closed forms of MassProperties (centred, axes along the body axes).
/// A convex hull or a closed mesh uses the mesh module's exact polyhedral integrals
/// (mesh/mass_properties.hpp), which validate the surface first.
///
/// A compound is the exact sum of its children at one uniform density: each child's mass
/// properties moved to its pose (inertia rotated into the compound's axes, then shifted to the
/// compound's centre of mass by the parallel-axis theorem). Children that overlap count their
/// common volume twice: a compound's children are meant to be disjoint solids (touching is
/// fine, as the pieces of a convex decomposition do).
///
/// A half-space is infinite: it has no mass, and asking for it is an error (use it for static
/// bodies only).

#include <algorithm>
#include <numbers>
#include <vector>

#include "rigid/body/mass_properties.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/mesh/mass_properties.hpp"

namespace rigid {

/// A density (kg/m^3), to give a shape its mass properties.
template <Scalar T>
struct Density {
  T value;  ///< kg / m^3
};
/// A total mass (kg), to give a shape its mass properties.
template <Scalar T>
struct TotalMass {
  T value;  ///< kg
};

/// `Density{1000.0}` is a Density<double> (spelt out for compilers without aggregate deduction).
template <Scalar T>
Density(T) -> Density<T>;
/// `TotalMass{1.0}` is a TotalMass<double>.
template <Scalar T>
TotalMass(T) -> TotalMass<T>;

/// A shape's mass properties, its centre of mass and its volume.
template <Scalar T>
struct ShapeMassProperties {
  MassProperties<T> properties;  ///< about centre_of_mass, in body axes
  Vec3<T> centre_of_mass;        ///< body frame; zero for the primitives. A body's frame must sit at
                                 ///< its centre of mass (docs/conventions.md): shift the vertices by
                                 ///< -centre_of_mass (recentred() below) before using the shape.
  T volume;  ///< m^3
};

namespace detail {

/// A hull or mesh is integrated by the mesh module, which validates it first (closed,
/// manifold, consistently and outward wound, non-degenerate) and integrates about a point
/// near the centroid; at unit density its mass is the volume.
template <Scalar T>
[[nodiscard]] MeshMassProperties<T> unit_density_properties(const Shape<T>& shape) {
  return std::visit(
      [](const auto& s) -> MeshMassProperties<T> {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, ConvexHull<T>>)
          return mesh_mass_properties(TriangleMesh<T>{s.data->vertices, s.data->triangles});
        else if constexpr (std::is_same_v<S, Mesh<T>>)
          return mesh_mass_properties(*s.data);
        else
          throw LogicError("unit_density_properties: not a hull or a mesh");
      },
      shape);
}

template <Scalar T>
[[nodiscard]] ShapeMassProperties<T> compound_mass_properties(const Compound<T>& compound, Density<T> rho);

}  // namespace detail

/// The volume of shape (m^3); infinity for a half-space.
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
        else if constexpr (std::is_same_v<S, Compound<T>>) {
          T sum = 0;
          for (const CompoundChild<T>& c : s.data->children) sum += volume(c.shape);
          return sum;
        } else return detail::unit_density_properties(shape).volume;
      },
      shape);
}

/// The mass properties of shape as a uniform solid of total mass m.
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
        } else if constexpr (std::is_same_v<S, Compound<T>>) {
          if (!(m.value > T(0)) || !std::isfinite(m.value))
            throw InvalidArgument(detail::concat("mass must be finite and > 0, got ", m.value));
          return detail::compound_mass_properties(s, Density<T>{m.value / volume(shape)});
        } else {
          if (!(m.value > T(0)) || !std::isfinite(m.value))
            throw InvalidArgument(detail::concat("mass must be finite and > 0, got ", m.value));
          const MeshMassProperties<T> unit = detail::unit_density_properties(shape);
          const Mat3<T> inertia = (m.value / unit.volume) * unit.inertia;
          return {MassProperties<T>(m.value, inertia), unit.com, unit.volume};
        }
      },
      shape);
}

/// The mass properties of shape as a uniform solid of density rho.
template <Scalar T>
[[nodiscard]] ShapeMassProperties<T> mass_properties(const Shape<T>& shape, Density<T> rho) {
  if (!(rho.value > T(0)) || !std::isfinite(rho.value))
    throw InvalidArgument(detail::concat("density must be finite and > 0, got ", rho.value));
  // A compound sums its children at rho itself, rather than at its mass over its volume.
  if (const auto* c = std::get_if<Compound<T>>(&shape)) return detail::compound_mass_properties(*c, rho);
  return mass_properties(shape, TotalMass<T>{rho.value * volume(shape)});
}

namespace detail {

template <Scalar T>
ShapeMassProperties<T> compound_mass_properties(const Compound<T>& compound, Density<T> rho) {
  struct Part {
    T mass;
    Vec3<T> com_compound;
    Mat3<T> I_compound;  // about the part's own centre of mass, compound axes
  };
  std::vector<Part> parts;
  parts.reserve(compound.data->children.size());
  T mass = 0, vol = 0;
  Vec3<T> first_moment = Vec3<T>::Zero();
  for (const CompoundChild<T>& c : compound.data->children) {
    const ShapeMassProperties<T> p = mass_properties(c.shape, rho);
    const Mat3<T>& R = c.pose.rotation;
    parts.push_back({p.properties.mass(), c.pose.to_world(p.centre_of_mass), R * p.properties.I_body() * R.transpose()});
    mass += parts.back().mass;
    vol += p.volume;
    first_moment += parts.back().mass * parts.back().com_compound;
  }
  const Vec3<T> com = first_moment / mass;
  Mat3<T> I = Mat3<T>::Zero();
  for (const Part& p : parts) {
    const Vec3<T> d = p.com_compound - com;  // parallel axes: + m (|d|^2 E - d d^T)
    I += p.I_compound + p.mass * (d.squaredNorm() * Mat3<T>::Identity() - d * d.transpose());
  }
  return {MassProperties<T>(mass, I), com, vol};
}

}  // namespace detail

/// The same hull or mesh with its vertices shifted by -offset (so that passing the
/// centre_of_mass of mass_properties puts the body origin at the centre of mass), or the same
/// compound with its children's positions shifted by -offset. Primitives
/// are returned as they are when offset is zero and rejected otherwise (they are centred by
/// definition).
template <Scalar T>
[[nodiscard]] Shape<T> recentred(const Shape<T>& shape, const Vec3<T>& offset) {
  if (!offset.allFinite())
    throw InvalidArgument(detail::concat("recentring offset must be finite, got ", offset.transpose()));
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
        } else if constexpr (std::is_same_v<S, Compound<T>>) {
          std::vector<CompoundChild<T>> children = s.data->children;
          for (auto& c : children) c.pose.position -= offset;
          return make_compound(std::move(children));
        } else {
          if (offset != Vec3<T>::Zero())
            throw InvalidArgument("only a convex hull, a mesh or a compound can be recentred; primitives are centred already");
          return s;
        }
      },
      shape);
}

}  // namespace rigid
