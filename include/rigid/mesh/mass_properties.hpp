#pragma once
/// @file
/// Exact mass properties of a uniform solid bounded by a closed triangle mesh, or of a thin
/// shell of uniform surface density on that mesh: volume, mass, centre of mass and inertia
/// about the centre of mass in the mesh's own axes. The integrals are taken about the
/// bounding-box centre and moved to the centre of mass by the parallel-axis theorem (see
/// integrals.hpp for why).

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "rigid/body/mass_properties.hpp"
#include "rigid/error.hpp"
#include "rigid/mesh/integrals.hpp"
#include "rigid/mesh/operations.hpp"
#include "rigid/mesh/validation.hpp"

namespace rigid {

/// Where the mass of a mesh body is.
///
/// A shell is the skin of the solid the mesh bounds, so it is validated exactly like a solid
/// (closed, manifold, consistently wound, non-zero volume); its orientation does not change
/// the shell integrals, but an inward mesh is still reported (or rejected) the same way.
enum class MassDistribution {
  solid,  ///< uniform volume density (kg/m^3)
  shell,  ///< uniform surface density (kg/m^2) on the triangles, hollow inside
};

/// How mesh_mass_properties() weighs and validates a mesh.
template <Scalar T>
struct MeshMassOptions {
  T density = T(1);  ///< kg/m^3 for a solid, kg/m^2 for a shell; finite and > 0
  MassDistribution distribution = MassDistribution::solid;  ///< solid or thin shell
  InwardPolicy inward = InwardPolicy::reject;  ///< an inside-out mesh: refused or taken flipped
  DegeneratePolicy degenerate = DegeneratePolicy::drop_if_closed;  ///< zero-area triangles (validation.hpp)
  const MeshNumbering* numbering = nullptr;  ///< names in messages (the readers give one); not owned, may be null
};

/// The mass properties of a mesh, in the mesh's own coordinates (not yet the principal frame).
template <Scalar T>
struct MeshMassProperties {
  T volume{};                            ///< enclosed volume (m^3), > 0 (after any flip)
  T area{};                              ///< surface area (m^2)
  T mass{};                              ///< kg: density * volume, or density * area for a shell
  Vec3<T> com = Vec3<T>::Zero();         ///< centre of mass (m), mesh coordinates
  Mat3<T> inertia = Mat3<T>::Zero();     ///< inertia tensor (kg m^2) about com, mesh axes
  T signed_volume{};                     ///< as the triangles wind (m^3): < 0 for an inward mesh
  bool flipped = false;                  ///< the mesh was inward and treated as flipped
  std::vector<std::size_t> dropped;      ///< zero-area triangles left out (mesh indices, ascending)

  /// The core's type: body frame = the mesh's axes, origin moved to the centre of mass.
  /// Throws InvalidArgument if the tensor is not a valid inertia (cannot happen for a valid
  /// mesh except through round-off on a degenerate shape).
  [[nodiscard]] MassProperties<T> mass_properties() const { return MassProperties<T>(mass, inertia); }
};

namespace detail {

// From integrals of 1, r - o, (r - o)(r - o)^T to (mass, com, inertia about com):
// C_com = C_o - M c c^T with c = first / measure (parallel axes for the second moment), and
// I = tr(C) E - C (the inertia tensor written with the second moment: docs/conventions.md,
// "The body frame and the inertia tensor").
template <Scalar T>
void fill_from_integrals(MeshMassProperties<T>& out, const MeshIntegrals<T>& in, T sign, T density) {
  const T measure = sign * in.measure;
  const Vec3<T> first = sign * in.first;
  const Mat3<T> second = sign * in.second;
  const Vec3<T> c = first / measure;
  Mat3<T> C = second - measure * (c * c.transpose());
  C = T(0.5) * (C + C.transpose());
  out.mass = density * measure;
  out.com = in.reference + c;
  out.inertia = density * (C.trace() * Mat3<T>::Identity() - C);
}

template <Scalar T>
void require_density(T density) {
  if (!(density > T(0)) || !std::isfinite(density))
    throw InvalidArgument(concat("density must be finite and > 0, got ", density));
}

}  // namespace detail

/// Validates the mesh (validation.hpp; throws InvalidMesh) and integrates it. With
/// InwardPolicy::flip an inward mesh is treated as flipped and `flipped` says so; zero-area
/// triangles that could be left out are, and `dropped` lists them.
template <Scalar T>
[[nodiscard]] MeshMassProperties<T> mesh_mass_properties(const TriangleMesh<T>& mesh,
                                                         const MeshMassOptions<T>& options = {}) {
  detail::require_density(options.density);
  MeshCheckOptions check_options;
  check_options.inward = options.inward;
  check_options.degenerate = options.degenerate;
  check_options.numbering = options.numbering;
  MeshValidation<T> check = validate_solid(mesh, check_options);
  // The solid integrals are odd in the orientation, so an inward mesh is flipped by sign.
  const T sign = check.inward ? T(-1) : T(1);

  MeshMassProperties<T> out;
  out.signed_volume = check.signed_volume;
  out.volume = sign * check.signed_volume;
  out.flipped = check.inward;
  // A dropped triangle has no area either, but its computed |cross| is round-off, not zero.
  const MeshIntegrals<T> shell =
      check.dropped.empty() ? shell_integrals(mesh, check.integrals.reference)
                            : shell_integrals(detail::without_triangles(mesh, check.dropped), check.integrals.reference);
  out.dropped = std::move(check.dropped);
  out.area = shell.measure;
  if (options.distribution == MassDistribution::solid)
    detail::fill_from_integrals(out, check.integrals, sign, options.density);
  else
    detail::fill_from_integrals(out, shell, T(1), options.density);
  return out;
}

/// The surface area of the triangles (m^2); no validation beyond index range.
template <Scalar T>
[[nodiscard]] T surface_area(const TriangleMesh<T>& mesh) {
  return shell_integrals(mesh, bounding_box_centre(mesh)).measure;
}

}  // namespace rigid
