#pragma once
/// @file
/// How the file a mesh came from numbers its triangles and vertices, so that validation can
/// name them as the user will look for them: 1-based, in file order, before welding. Welding
/// makes one mesh vertex of several input vertices; it is named by the first of them. Without
/// a numbering, messages use the mesh's own 0-based indices, which is what a program holding
/// the TriangleMesh sees.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rigid/error.hpp"

namespace rigid {

/// The names validation messages give a mesh's triangles and vertices: the file's numbers.
struct MeshNumbering {
  std::string triangle_noun = "triangle";  ///< what the format calls one: "facet" (STL), "face" (OBJ)
  std::vector<std::uint32_t> triangle;     ///< input number of each mesh triangle
  std::vector<std::uint32_t> vertex;       ///< input number of each mesh vertex
};

namespace detail {

// Throws InvalidArgument unless the numbering has one entry per triangle and per vertex:
// a numbering of some other mesh would name the wrong places.
inline void require_matching(const MeshNumbering* numbering, std::size_t triangles, std::size_t vertices) {
  if (numbering && (numbering->triangle.size() != triangles || numbering->vertex.size() != vertices))
    throw InvalidArgument(concat("mesh numbering has ", numbering->triangle.size(), " triangles and ",
                                 numbering->vertex.size(), " vertices, but the mesh has ", triangles,
                                 " and ", vertices));
}

[[nodiscard]] inline std::string triangle_label(const MeshNumbering* numbering, std::size_t t) {
  if (numbering) return concat(numbering->triangle_noun, " ", numbering->triangle[t]);
  return concat("triangle ", t);
}

[[nodiscard]] inline std::size_t vertex_number(const MeshNumbering* numbering, std::size_t v) {
  return numbering ? std::size_t(numbering->vertex[v]) : v;
}

}  // namespace detail

}  // namespace rigid
