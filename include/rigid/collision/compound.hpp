#pragma once
/// @file
/// Building compounds: from the closed pieces of a convex decomposition (an OBJ with several
/// o/g records, io::read_obj_pieces), each validated on its own, and the compound in its
/// principal frame. The Compound shape itself is in shapes.hpp, its mass properties in
/// mass.hpp, its contacts in compound_contacts.hpp. Eigen only.
///
/// The body frame has its origin at the centre of mass (docs/conventions.md); for a compound
/// whose pieces are given in a file's frame that is generally not the file's origin. As for a
/// mesh body (mesh/principal_body.hpp), make_principal_compound() re-expresses the children in
/// the principal frame and keeps the pose that puts the body back where the file had it.

#include <string>
#include <utility>
#include <vector>

#include "rigid/body/state.hpp"
#include "rigid/collision/mass.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/mesh/numbering.hpp"
#include "rigid/mesh/operations.hpp"
#include "rigid/mesh/principal_axes.hpp"
#include "rigid/mesh/principal_body.hpp"
#include "rigid/mesh/validation.hpp"

namespace rigid {

/// One closed piece of a decomposition, as a reader gives it.
template <Scalar T>
struct MeshPiece {
  std::string name;         ///< its o/g name in the file (may be empty)
  TriangleMesh<T> mesh;     ///< its own vertices and triangles (file frame)
  MeshNumbering numbering;  ///< the file's numbers of its faces and vertices, for messages
};

/// How compound_from_pieces() checks each piece.
struct PieceOptions {
  DegeneratePolicy degenerate = DegeneratePolicy::drop_if_closed;  ///< zero-area triangles (validation.hpp)
};

/// The compound of pieces, in the file's frame (every child at the identity pose): each piece
/// is validated on its own as a solid (closed, manifold, consistently and outward wound, not
/// flat), so pieces may share faces with each other, as the pieces of a decomposition that
/// touch do. A convex piece becomes a ConvexHull child, any other a Mesh child (zero-area
/// triangles left out when the policy allows). A bad piece throws InvalidMesh with its defect,
/// the message naming the piece (its number from 1 in file order and its name).
template <Scalar T>
[[nodiscard]] Compound<T> compound_from_pieces(const std::vector<MeshPiece<T>>& pieces, const PieceOptions& options = {}) {
  if (pieces.empty()) throw InvalidArgument("a compound needs at least one piece, got none");
  std::vector<CompoundChild<T>> children;
  children.reserve(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const MeshPiece<T>& p = pieces[i];
    MeshCheckOptions check;
    check.degenerate = options.degenerate;
    check.numbering = p.numbering.triangle.size() == p.mesh.triangles.size() ? &p.numbering : nullptr;
    MeshValidation<T> v;
    try {
      v = validate_solid(p.mesh, check);
    } catch (const InvalidMesh& e) {
      throw InvalidMesh(e.defect(), e.triangle(),
                        detail::concat("piece ", i + 1, " of ", pieces.size(), " ('", p.name, "'): ", e.what()));
    }
    TriangleMesh<T> mesh = v.dropped.empty() ? p.mesh : detail::without_triangles(p.mesh, v.dropped);
    if (detail::mesh_is_convex(mesh)) {
      auto hull = std::make_shared<ConvexHullData<T>>();
      hull->vertices = std::move(mesh.vertices);
      hull->triangles = std::move(mesh.triangles);
      children.push_back(CompoundChild<T>{ConvexHull<T>(std::move(hull)), Pose<T>{}, p.name});
    } else {
      children.push_back(CompoundChild<T>{Mesh<T>(std::move(mesh)), Pose<T>{}, p.name});
    }
  }
  return make_compound(std::move(children));
}

/// A compound body in its principal frame, with the pose that puts it back where its children
/// were given (the shape's frame).
template <Scalar T>
struct PrincipalCompound {
  MassProperties<T> mass_properties;   ///< I_body = diag(principal moments) (kg m^2), ascending
  Compound<T> compound;                ///< the children in the body frame (origin at the centre of mass)
  Vec3<T> com_shape;                   ///< the centre of mass in the shape's frame (m)
  Mat3<T> R_shape_body;                ///< columns: the principal axes in the shape's frame
  ShapeMassProperties<T> shape_frame;  ///< the same properties in the shape's axes

  /// x = com_shape, R = R_shape_body: the body sits exactly where the given compound was.
  [[nodiscard]] MatrixState<T> state_at_shape_pose() const { return detail::state_at_rest(com_shape, R_shape_body); }
};

/// The compound's exact mass properties at density rho (mass.hpp), diagonalised
/// (principal_axes), with every child's pose re-expressed in the principal frame:
/// pose_body = (R^T (p - com), R^T R_child).
template <Scalar T>
[[nodiscard]] PrincipalCompound<T> make_principal_compound(const Compound<T>& compound, Density<T> rho) {
  const ShapeMassProperties<T> props = mass_properties(Shape<T>(compound), rho);
  const PrincipalAxes<T> principal = principal_axes(props.properties.I_body());
  const Mat3<T>& R = principal.axes;
  std::vector<CompoundChild<T>> children = compound.data->children;
  for (CompoundChild<T>& c : children)
    c.pose = Pose<T>{R.transpose() * (c.pose.position - props.centre_of_mass), R.transpose() * c.pose.rotation};
  return PrincipalCompound<T>{MassProperties<T>::from_principal(props.properties.mass(), principal.moments),
                              make_compound(std::move(children)), props.centre_of_mass, R, props};
}

}  // namespace rigid
