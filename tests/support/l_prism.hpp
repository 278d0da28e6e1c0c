#pragma once
// A closed, outward, non-convex test mesh: the L-shaped prism of three unit cubes centred at
// (0, 0, 0), (1, 0, 0) and (0, 1, 0), i.e. the outline (-0.5, -0.5), (1.5, -0.5), (1.5, 0.5),
// (0.5, 0.5), (0.5, 1.5), (-0.5, 1.5) extruded over z in [-0.5, 0.5]. Volume 3.

#include <array>
#include <cstdint>

#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid::testing {

template <typename T>
TriangleMesh<T> l_prism() {
  TriangleMesh<T> prism;
  const std::array<std::array<T, 2>, 6> outline{{{-0.5, -0.5}, {1.5, -0.5}, {1.5, 0.5}, {0.5, 0.5}, {0.5, 1.5}, {-0.5, 1.5}}};
  for (T z : {T(-0.5), T(0.5)})
    for (const auto& q : outline) prism.vertices.emplace_back(q[0], q[1], z);
  const std::array<std::array<std::uint32_t, 3>, 4> cap{{{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {3, 4, 5}}};
  for (const auto& t : cap) {
    prism.triangles.push_back({t[0], t[2], t[1]});              // bottom, facing -z
    prism.triangles.push_back({t[0] + 6, t[1] + 6, t[2] + 6});  // top, facing +z
  }
  for (std::uint32_t i = 0; i < 6; ++i) {
    const std::uint32_t j = (i + 1) % 6;
    prism.triangles.push_back({i, j, j + 6});
    prism.triangles.push_back({i, j + 6, i + 6});
  }
  return prism;
}

}  // namespace rigid::testing
