#pragma once
/// @file
/// Wavefront OBJ through tinyobjloader (the double-precision build, target
/// tinyobjloader::tinyobjloader_double, so no digit of the file is lost). All shapes ('o' and
/// 'g' groups) go into one mesh; lines, points, normals, texture coordinates and materials
/// are ignored. Vertices are welded (ReadOptions: exact copies only, by default) since some
/// exporters duplicate them per face.
///
/// Polygons are triangulated by tinyobjloader (2.0.0rc10, its `triangulate` option), not
/// fanned: a quad v0 v1 v2 v3 is split along its shorter diagonal, into (v0, v1, v2),
/// (v0, v2, v3) when |v2 - v0| < |v3 - v1| and into (v0, v1, v3), (v1, v2, v3) otherwise (ties
/// included); a polygon of five or more corners is ear-clipped in the coordinate plane its
/// first non-collinear corner picks (mapbox earcut instead, in a build of tinyobjloader with
/// TINYOBJLOADER_USE_MAPBOX_EARCUT). For a planar convex polygon any of these is exact. A
/// non-planar quad's two splits are different solids, so the diagonal matters. When the ear
/// clipping finds no ear (a self-overlapping polygon) it stops and leaves the rest of the
/// polygon out, without an error: the mesh is then open, and validation says where.
///
/// Numbering for messages (NumberedMesh): vertices as the file's 'v' lines, faces as its 'f'
/// lines with three or more corners, both from 1; every triangle of a polygon is named by
/// its face. tinyobjloader does not say which face a triangle came from, so the faces are
/// read a second time without triangulation: each face's triangles are the next ones (at
/// most corners - 2) that use only its vertices.

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <tiny_obj_loader.h>

#include "rigid/io/read_options.hpp"
#include "rigid/io/stl_reader.hpp"
#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid::io {

static_assert(std::is_same_v<tinyobj::real_t, double>,
              "rigid/io/obj_reader.hpp needs tinyobjloader built with TINYOBJLOADER_USE_DOUBLE: "
              "link rigid::io (tinyobjloader::tinyobjloader_double)");

namespace detail {

// The 1-based face number of each triangle of `triangulated`, from `polygons` (the same
// file read without triangulation); empty if they cannot be matched.
inline std::vector<std::uint32_t> face_numbers(const tinyobj::ObjReader& triangulated, const tinyobj::ObjReader& polygons) {
  const auto& tri_shapes = triangulated.GetShapes();
  const auto& poly_shapes = polygons.GetShapes();
  if (!polygons.Valid() || tri_shapes.size() != poly_shapes.size()) return {};
  std::vector<std::uint32_t> out;
  std::uint32_t face = 0;
  std::vector<int> corners;
  for (std::size_t s = 0; s < tri_shapes.size(); ++s) {
    const tinyobj::mesh_t& tm = tri_shapes[s].mesh;
    const tinyobj::mesh_t& pm = poly_shapes[s].mesh;
    const std::size_t triangles = tm.num_face_vertices.size();
    // tinyobjloader keeps a face's corner count in an unsigned char, so
    // past 255 corners the counts no longer add up to the indices: then there is no match.
    std::size_t total = 0;
    for (const unsigned int n : pm.num_face_vertices) total += n;
    if (total != pm.indices.size()) return {};
    std::size_t next = 0, offset = 0;
    for (const unsigned int n : pm.num_face_vertices) {
      ++face;
      corners.clear();
      for (std::size_t k = 0; k < n; ++k) corners.push_back(pm.indices[offset + k].vertex_index);
      offset += n;
      std::sort(corners.begin(), corners.end());
      const auto in_face = [&](std::size_t t) {
        for (std::size_t k = 0; k < 3; ++k)
          if (!std::binary_search(corners.begin(), corners.end(), tm.indices[3 * t + k].vertex_index)) return false;
        return true;
      };
      for (std::size_t taken = 0; taken + 2 < n && next < triangles && in_face(next); ++taken, ++next)
        out.push_back(face);
    }
    if (next != triangles) return {};
  }
  return out;
}

template <Scalar T>
NumberedMesh<T> from_tinyobj(const tinyobj::ObjReader& reader, const tinyobj::ObjReader& polygons,
                             std::string_view name, const ReadOptions<T>& options) {
  if (!reader.Valid())
    throw ReadError(rigid::detail::concat("cannot read OBJ '", name, "': ", reader.Error()));
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  NumberedMesh<T> out;
  TriangleMesh<T>& mesh = out.mesh;
  const std::size_t nv = attrib.vertices.size() / 3;
  mesh.vertices.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i)
    mesh.vertices.emplace_back(T(attrib.vertices[3 * i]), T(attrib.vertices[3 * i + 1]),
                               T(attrib.vertices[3 * i + 2]));
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    std::size_t offset = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const std::size_t corners = shape.mesh.num_face_vertices[f];
      if (corners != 3)  // triangulation is on, so this is a broken face
        throw ReadError(rigid::detail::concat("OBJ '", name, "', shape '", shape.name, "', face ", f, " has ",
                                              corners, " corners after triangulation"));
      std::array<std::uint32_t, 3> tri{};
      for (std::size_t k = 0; k < 3; ++k) {
        const int index = shape.mesh.indices[offset + k].vertex_index;
        if (index < 0 || std::size_t(index) >= nv)
          throw ReadError(rigid::detail::concat("OBJ '", name, "', shape '", shape.name, "', face ", f,
                                                " refers to vertex ", index + 1, " of ", nv));
        tri[k] = std::uint32_t(index);
      }
      mesh.triangles.push_back(tri);
      offset += corners;
    }
  }
  if (mesh.triangles.empty())
    throw ReadError(rigid::detail::concat("OBJ '", name, "' has no faces (", nv, " vertices)"));
  out.numbering.triangle = face_numbers(reader, polygons);
  if (out.numbering.triangle.size() == mesh.triangles.size()) {
    out.numbering.triangle_noun = "face";
  } else {  // not expected; then at least number the triangles as tinyobjloader made them
    out.numbering.triangle_noun = "triangle (after triangulation)";
    out.numbering.triangle.resize(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) out.numbering.triangle[t] = std::uint32_t(t + 1);
  }
  out.numbering.vertex.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) out.numbering.vertex[v] = std::uint32_t(v + 1);
  return weld(std::move(out), options);
}

[[nodiscard]] inline tinyobj::ObjReaderConfig obj_config(bool triangulate = true) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = triangulate;
  config.vertex_color = false;
  return config;
}

}  // namespace detail

/// The mesh in an OBJ file, with the file's numbering (faces and 'v' lines from 1); throws
/// ReadError for a file that cannot be opened or parsed.
template <Scalar T>
[[nodiscard]] NumberedMesh<T> read_obj_numbered(const std::filesystem::path& path, const ReadOptions<T>& options = {}) {
  require_valid(options);
  if (!std::filesystem::is_regular_file(path))
    throw ReadError(rigid::detail::concat("cannot open mesh file '", path.string(), "'"));
  tinyobj::ObjReader reader, polygons;
  reader.ParseFromFile(path.string(), detail::obj_config());
  if (reader.Valid()) polygons.ParseFromFile(path.string(), detail::obj_config(false));
  return detail::from_tinyobj<T>(reader, polygons, path.string(), options);
}

/// The mesh in an OBJ file (read_obj_numbered() without the numbering).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> read_obj(const std::filesystem::path& path, const ReadOptions<T>& options = {}) {
  return read_obj_numbered<T>(path, options).mesh;
}

/// OBJ text already in memory (materials are not looked up), with its numbering; `name` only
/// labels error messages.
template <Scalar T>
[[nodiscard]] NumberedMesh<T> parse_obj_numbered(const std::string& text, const ReadOptions<T>& options = {},
                                                 std::string_view name = "<memory>") {
  require_valid(options);
  tinyobj::ObjReader reader, polygons;
  reader.ParseFromString(text, "", detail::obj_config());
  if (reader.Valid()) polygons.ParseFromString(text, "", detail::obj_config(false));
  return detail::from_tinyobj<T>(reader, polygons, name, options);
}

/// OBJ text already in memory (parse_obj_numbered() without the numbering).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> parse_obj(const std::string& text, const ReadOptions<T>& options = {},
                                        std::string_view name = "<memory>") {
  return parse_obj_numbered<T>(text, options, name).mesh;
}

}  // namespace rigid::io
