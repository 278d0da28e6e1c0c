#pragma once
/// @file
/// Whole-mesh edits that keep the TriangleMesh layout: reversing the winding and moving a
/// mesh rigidly (both are used to re-express a mesh in another frame, and by the tests to
/// build inside-out and far-from-origin copies of a mesh), and the convexity test the collision
/// code and the compound builder share.

#include <algorithm>
#include <type_traits>
#include <utility>

#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid {

/// Reverses every triangle's winding, turning outward normals inward and vice versa; the
/// signed volume changes sign and nothing else about the geometry changes.
template <Scalar T>
void flip_orientation(TriangleMesh<T>& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

/// A copy of mesh with every triangle's winding reversed (flip_orientation()).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> flipped(TriangleMesh<T> mesh) {
  flip_orientation(mesh);
  return mesh;
}

/// A copy of mesh in which every vertex v becomes R v + t (t in m, the mesh's units). R is
/// expected to be a rotation: a reflection would turn the mesh inside out, which
/// flip_orientation() then undoes.
template <Scalar T>
[[nodiscard]] TriangleMesh<T> transformed(TriangleMesh<T> mesh, const std::type_identity_t<Mat3<T>>& R,
                                         const std::type_identity_t<Vec3<T>>& t) {
  for (auto& v : mesh.vertices) v = R * v + t;
  return mesh;
}

/// The centre of the axis-aligned bounding box of the vertices (m, mesh coordinates; zero for
/// an empty mesh). It is computed without any sum, so it carries no accumulated round-off, and
/// it lies within half a diagonal of every vertex: the point the mass-property integrals are
/// taken about.
template <Scalar T>
[[nodiscard]] Vec3<T> bounding_box_centre(const TriangleMesh<T>& mesh) {
  if (mesh.vertices.empty()) return Vec3<T>::Zero();
  Vec3<T> lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return lo + (hi - lo) / T(2);
}

namespace detail {

/// Whether every vertex lies on the inner side of every triangle's plane (to a relative
/// tolerance): O(V F), once per mesh.
template <Scalar T>
[[nodiscard]] bool mesh_is_convex(const TriangleMesh<T>& m) {
  T scale = 0;
  for (const auto& v : m.vertices) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  const T tol = T(1e-9) * (T(1) + scale);
  for (const auto& t : m.triangles) {
    const Vec3<T>& a = m.vertices[t[0]];
    const Vec3<T> n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
    const T len = n.norm();
    if (!(len > T(0))) return false;
    for (const auto& v : m.vertices)
      if ((v - a).dot(n) / len > tol) return false;
  }
  return true;
}

}  // namespace detail

}  // namespace rigid
