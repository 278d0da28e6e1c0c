#pragma once
/// @file
/// One entry point for mesh files, by extension (case-insensitive): .obj or .stl.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

#include "rigid/io/obj_reader.hpp"
#include "rigid/io/read_options.hpp"
#include "rigid/io/stl_reader.hpp"

namespace rigid::io {

/// The mesh in an .obj or .stl file, with the file's numbering; throws ReadError for any
/// other extension, or a file that cannot be read.
template <Scalar T>
[[nodiscard]] NumberedMesh<T> read_mesh_numbered(const std::filesystem::path& path, const ReadOptions<T>& options = {}) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".obj") return read_obj_numbered<T>(path, options);
  if (ext == ".stl") return read_stl_numbered<T>(path, options);
  throw ReadError(rigid::detail::concat("cannot read '", path.string(), "': unknown extension '", ext,
                                        "' (expected .obj or .stl)"));
}

/// The mesh in an .obj or .stl file (read_mesh_numbered() without the numbering).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> read_mesh(const std::filesystem::path& path, const ReadOptions<T>& options = {}) {
  return read_mesh_numbered<T>(path, options).mesh;
}

}  // namespace rigid::io
