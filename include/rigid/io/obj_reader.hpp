#pragma once
// Wavefront OBJ through tinyobjloader (the double-precision build, target
// tinyobjloader::tinyobjloader_double, so no digit of the file is lost). All shapes ('o' and
// 'g' groups) go into one mesh; polygons are fan-triangulated by tinyobjloader, which is
// exact for convex faces; lines, points, normals, texture coordinates and materials are
// ignored. Vertices are welded (ReadOptions) since some exporters duplicate them per face.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>

#include <tiny_obj_loader.h>

#include "rigid/io/read_options.hpp"
#include "rigid/io/stl_reader.hpp"
#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid::io {

static_assert(std::is_same_v<tinyobj::real_t, double>,
              "rigid/io/obj_reader.hpp needs tinyobjloader built with TINYOBJLOADER_USE_DOUBLE: "
              "link rigid::io (tinyobjloader::tinyobjloader_double)");

namespace detail {

template <Scalar T>
TriangleMesh<T> from_tinyobj(const tinyobj::ObjReader& reader, std::string_view name,
                             const ReadOptions<T>& options) {
  if (!reader.Valid())
    throw ReadError(rigid::detail::concat("cannot read OBJ '", name, "': ", reader.Error()));
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  TriangleMesh<T> mesh;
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
  return weld(std::move(mesh), options);
}

[[nodiscard]] inline tinyobj::ObjReaderConfig obj_config() {
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  return config;
}

}  // namespace detail

template <Scalar T>
[[nodiscard]] TriangleMesh<T> read_obj(const std::filesystem::path& path, const ReadOptions<T>& options = {}) {
  require_valid(options);
  if (!std::filesystem::is_regular_file(path))
    throw ReadError(rigid::detail::concat("cannot open mesh file '", path.string(), "'"));
  tinyobj::ObjReader reader;
  reader.ParseFromFile(path.string(), detail::obj_config());
  return detail::from_tinyobj<T>(reader, path.string(), options);
}

// OBJ text already in memory (materials are not looked up).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> parse_obj(const std::string& text, const ReadOptions<T>& options = {},
                                        std::string_view name = "<memory>") {
  require_valid(options);
  tinyobj::ObjReader reader;
  reader.ParseFromString(text, "", detail::obj_config());
  return detail::from_tinyobj<T>(reader, name, options);
}

}  // namespace rigid::io
