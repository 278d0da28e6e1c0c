#pragma once
/// @file
/// A triangle mesh: shared vertices and index triples. Counter-clockwise triangles seen from
/// outside (outward normals by the right-hand rule) for a closed mesh of positive volume.

#include <array>
#include <cstdint>
#include <vector>

#include "rigid/math/types.hpp"

namespace rigid {

/// A triangle mesh: shared vertices and index triples, wound counter-clockwise seen from outside.
template <Scalar T>
struct TriangleMesh {
  std::vector<Vec3<T>> vertices;                        ///< the mesh's own coordinates (m; body frame for a body's mesh)
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< indices into vertices, counter-clockwise seen from outside
};

}  // namespace rigid
