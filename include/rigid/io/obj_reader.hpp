#pragma once
/// @file
/// Wavefront OBJ through tinyobjloader (the double-precision build, target
/// tinyobjloader::tinyobjloader_double, so no digit of the file is lost). read_obj puts all
/// shapes ('o' and 'g' groups) into one mesh; read_obj_pieces keeps each as a piece of its own
/// (a convex decomposition, for collision/compound.hpp); lines, points, normals, texture coordinates and materials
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

#include "rigid/collision/compound.hpp"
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

// Appends the triangles of one o/g shape (indices into the file's vertex list).
inline void append_triangles(const tinyobj::shape_t& shape, std::size_t nv, std::string_view name,
                             std::vector<std::array<std::uint32_t, 3>>& out) {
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
    out.push_back(tri);
    offset += corners;
  }
}

// The file's face number of each of the `count` triangles, and the noun they are named by.
inline std::vector<std::uint32_t> file_triangle_numbers(const tinyobj::ObjReader& reader,
                                                        const tinyobj::ObjReader& polygons, std::size_t count,
                                                        std::string& noun) {
  std::vector<std::uint32_t> numbers = face_numbers(reader, polygons);
  if (numbers.size() == count) {
    noun = "face";
  } else {  // not expected; then at least number the triangles as tinyobjloader made them
    noun = "triangle (after triangulation)";
    numbers.resize(count);
    for (std::size_t t = 0; t < count; ++t) numbers[t] = std::uint32_t(t + 1);
  }
  return numbers;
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
  for (const tinyobj::shape_t& shape : reader.GetShapes()) append_triangles(shape, nv, name, mesh.triangles);
  if (mesh.triangles.empty())
    throw ReadError(rigid::detail::concat("OBJ '", name, "' has no faces (", nv, " vertices)"));
  out.numbering.triangle = file_triangle_numbers(reader, polygons, mesh.triangles.size(), out.numbering.triangle_noun);
  out.numbering.vertex.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) out.numbering.vertex[v] = std::uint32_t(v + 1);
  return weld(std::move(out), options);
}

// Every o/g shape with faces as a piece of its own: its triangles, only the vertices they use
// (renumbered in file order), the file's numbers of both, welded on its own.
template <Scalar T>
std::vector<MeshPiece<T>> pieces_from_tinyobj(const tinyobj::ObjReader& reader, const tinyobj::ObjReader& polygons,
                                              std::string_view name, const ReadOptions<T>& options) {
  if (!reader.Valid())
    throw ReadError(rigid::detail::concat("cannot read OBJ '", name, "': ", reader.Error()));
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const std::size_t nv = attrib.vertices.size() / 3;
  std::vector<std::array<std::uint32_t, 3>> all;
  std::vector<std::size_t> shape_end;  // one past each shape's last triangle in `all`
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    append_triangles(shape, nv, name, all);
    shape_end.push_back(all.size());
  }
  if (all.empty()) throw ReadError(rigid::detail::concat("OBJ '", name, "' has no faces (", nv, " vertices)"));
  std::string noun;
  const std::vector<std::uint32_t> numbers = file_triangle_numbers(reader, polygons, all.size(), noun);
  std::vector<MeshPiece<T>> pieces;
  std::vector<std::uint32_t> local(nv);
  std::size_t begin = 0;
  for (std::size_t s = 0; s < shape_end.size(); begin = shape_end[s++]) {
    if (shape_end[s] == begin) continue;
    NumberedMesh<T> piece;
    piece.numbering.triangle_noun = noun;
    std::vector<bool> used(nv, false);
    for (std::size_t t = begin; t < shape_end[s]; ++t)
      for (const std::uint32_t v : all[t]) used[v] = true;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!used[v]) continue;
      local[v] = std::uint32_t(piece.mesh.vertices.size());
      piece.mesh.vertices.emplace_back(T(attrib.vertices[3 * v]), T(attrib.vertices[3 * v + 1]), T(attrib.vertices[3 * v + 2]));
      piece.numbering.vertex.push_back(std::uint32_t(v + 1));
    }
    for (std::size_t t = begin; t < shape_end[s]; ++t) {
      piece.mesh.triangles.push_back({local[all[t][0]], local[all[t][1]], local[all[t][2]]});
      piece.numbering.triangle.push_back(numbers[t]);
    }
    NumberedMesh<T> welded = weld(std::move(piece), options);
    pieces.push_back(MeshPiece<T>{reader.GetShapes()[s].name, std::move(welded.mesh), std::move(welded.numbering)});
  }
  return pieces;
}

[[nodiscard]] inline tinyobj::ObjReaderConfig obj_config(bool triangulate = true) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = triangulate;
  config.vertex_color = false;
  return config;
}

// The file parsed twice: triangulated, and as its polygons (for the face numbers).
inline void parse_file(const std::filesystem::path& path, tinyobj::ObjReader& reader, tinyobj::ObjReader& polygons) {
  if (!std::filesystem::is_regular_file(path))
    throw ReadError(rigid::detail::concat("cannot open mesh file '", path.string(), "'"));
  reader.ParseFromFile(path.string(), obj_config());
  if (reader.Valid()) polygons.ParseFromFile(path.string(), obj_config(false));
}

// The same for text in memory (materials are not looked up).
inline void parse_text(const std::string& text, tinyobj::ObjReader& reader, tinyobj::ObjReader& polygons) {
  reader.ParseFromString(text, "", obj_config());
  if (reader.Valid()) polygons.ParseFromString(text, "", obj_config(false));
}

}  // namespace detail

/// The mesh in an OBJ file, with the file's numbering (faces and 'v' lines from 1); throws
/// ReadError for a file that cannot be opened or parsed.
template <Scalar T>
[[nodiscard]] NumberedMesh<T> read_obj_numbered(const std::filesystem::path& path, const ReadOptions<T>& options = {}) {
  require_valid(options);
  tinyobj::ObjReader reader, polygons;
  detail::parse_file(path, reader, polygons);
  return detail::from_tinyobj<T>(reader, polygons, path.string(), options);
}

/// The o/g records of an OBJ file as separate pieces (a convex decomposition, as V-HACD
/// writes it), each with only its own vertices and the file's numbering, welded on its own;
/// records without faces are skipped. Nothing is validated here: compound_from_pieces()
/// (collision/compound.hpp) checks each piece as a closed solid on its own, which a file whose
/// pieces share faces passes although read_obj() would give one non-manifold mesh. Throws
/// ReadError for a file that cannot be opened or parsed, or has no faces.
template <Scalar T>
[[nodiscard]] std::vector<MeshPiece<T>> read_obj_pieces(const std::filesystem::path& path,
                                                        const ReadOptions<T>& options = {}) {
  require_valid(options);
  tinyobj::ObjReader reader, polygons;
  detail::parse_file(path, reader, polygons);
  return detail::pieces_from_tinyobj<T>(reader, polygons, path.string(), options);
}

/// OBJ text already in memory as pieces (read_obj_pieces()); `name` only labels messages.
template <Scalar T>
[[nodiscard]] std::vector<MeshPiece<T>> parse_obj_pieces(const std::string& text, const ReadOptions<T>& options = {},
                                                         std::string_view name = "<memory>") {
  require_valid(options);
  tinyobj::ObjReader reader, polygons;
  detail::parse_text(text, reader, polygons);
  return detail::pieces_from_tinyobj<T>(reader, polygons, name, options);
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
  detail::parse_text(text, reader, polygons);
  return detail::from_tinyobj<T>(reader, polygons, name, options);
}

/// OBJ text already in memory (parse_obj_numbered() without the numbering).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> parse_obj(const std::string& text, const ReadOptions<T>& options = {},
                                        std::string_view name = "<memory>") {
  return parse_obj_numbered<T>(text, options, name).mesh;
}

}  // namespace rigid::io
