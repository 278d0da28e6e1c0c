#pragma once
// A triangle mesh: shared vertices and index triples. Counter-clockwise triangles seen from
// outside (outward normals by the right-hand rule) for a closed mesh of positive volume.

#include <array>
#include <cstdint>
#include <vector>

#include "rigid/math/types.hpp"

namespace rigid {

template <Scalar T>
struct TriangleMesh {
  std::vector<Vec3<T>> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

}  // namespace rigid
