#pragma once
/// @file
/// A mesh body in its principal frame: the body frame (docs/conventions.md) has its origin at the
/// centre of mass, and choosing its axes along the principal axes makes I0 diagonal. The mesh
/// is re-expressed in that frame, so collision geometry and inertia describe the same body.
/// The pose that puts the body back where the file had it is kept alongside.

#include <utility>

#include "rigid/body/mass_properties.hpp"
#include "rigid/body/state.hpp"
#include "rigid/mesh/mass_properties.hpp"
#include "rigid/mesh/operations.hpp"
#include "rigid/mesh/principal_axes.hpp"

namespace rigid {

namespace detail {

// A body at rest with its centre of mass at x_world and orientation R_wb.
template <Scalar T>
[[nodiscard]] MatrixState<T> state_at_rest(const Vec3<T>& x_world, const Mat3<T>& R_wb) {
  MatrixState<T> s;
  s.x_world = x_world;
  s.orientation = R_wb;
  return s;
}

}  // namespace detail

/// A mesh body in its principal frame, with the pose that puts it back where the file had it.
template <Scalar T>
struct PrincipalBody {
  MassProperties<T> mass_properties;   ///< I_body = diag(principal moments) (kg m^2), ascending
  TriangleMesh<T> mesh;                ///< body coordinates (m): r_body = R_file_body^T (r_file - com_file)
  Vec3<T> com_file;                    ///< centre of mass in the mesh's original coordinates (m)
  Mat3<T> R_file_body;                 ///< columns: the principal axes in original coordinates
  MeshMassProperties<T> file_frame;    ///< the same properties in the original axes

  /// x = com_file, R = R_file_body: the body sits exactly where the original mesh was, at rest.
  [[nodiscard]] MatrixState<T> state_at_file_pose() const { return detail::state_at_rest(com_file, R_file_body); }
};

/// Validates and integrates (mesh_mass_properties), diagonalises (principal_axes) and moves
/// the mesh into the principal frame. An inward mesh accepted with InwardPolicy::flip comes
/// out flipped, so the body's mesh always winds outward.
template <Scalar T>
[[nodiscard]] PrincipalBody<T> make_principal_body(const TriangleMesh<T>& mesh,
                                                   const MeshMassOptions<T>& options = {}) {
  MeshMassProperties<T> props = mesh_mass_properties(mesh, options);
  const PrincipalAxes<T> principal = principal_axes(props.inertia);
  const Mat3<T>& R = principal.axes;

  TriangleMesh<T> body = mesh;
  for (auto& v : body.vertices) v = R.transpose() * (v - props.com);
  if (props.flipped) flip_orientation(body);

  return PrincipalBody<T>{MassProperties<T>::from_principal(props.mass, principal.moments),
                          std::move(body), props.com, R, props};
}

}  // namespace rigid
