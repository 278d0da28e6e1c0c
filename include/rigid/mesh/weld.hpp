#pragma once
/// @file
/// Vertex welding: STL stores every triangle's corners separately, so shared corners must be
/// merged before the mesh has any topology. Vertex i is merged into the lowest-numbered
/// earlier kept vertex within `tolerance` of it (Euclidean distance, inclusive), else kept;
/// the result therefore depends only on the input order. A tolerance of 0 merges exact
/// duplicates only (-0 and +0 are equal). Non-finite vertices are never merged, so
/// validation still sees and names them. Triangles are kept as they are, even when welding
/// collapses one: validation then sees it as degenerate (validation.hpp decides whether it
/// can be dropped). Each kept vertex is a copy of the first input vertex of its group, which
/// `first_input` records, so that messages can name the vertex of the file.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rigid/error.hpp"
#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid {

/// tolerance = relative * (diagonal of the finite vertices' bounding box), in the mesh's
/// units (m); throws InvalidArgument unless relative is finite and >= 0.
template <Scalar T>
[[nodiscard]] T relative_weld_tolerance(const TriangleMesh<T>& mesh, T relative) {
  if (!(relative >= T(0)) || !std::isfinite(relative))
    throw InvalidArgument(detail::concat("relative weld tolerance must be finite and >= 0, got ", relative));
  bool any = false;
  Vec3<T> lo = Vec3<T>::Zero(), hi = Vec3<T>::Zero();
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) continue;
    lo = any ? Vec3<T>(lo.cwiseMin(v)) : v;
    hi = any ? Vec3<T>(hi.cwiseMax(v)) : v;
    any = true;
  }
  return relative * (hi - lo).norm();
}

namespace detail {

struct CellKey {
  std::int64_t x, y, z;
  friend bool operator==(const CellKey&, const CellKey&) = default;
};
struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const noexcept {
    // Large odd multipliers spread neighbouring cells over the table.
    return std::size_t(k.x * 0x9E3779B97F4A7C15ull ^ k.y * 0xC2B2AE3D27D4EB4Full ^ k.z * 0x165667B19E3779F9ull);
  }
};

template <Scalar T>
struct ExactKey {
  T x, y, z;
  friend bool operator==(const ExactKey&, const ExactKey&) = default;
};
template <Scalar T>
struct ExactKeyHash {
  std::size_t operator()(const ExactKey<T>& k) const noexcept {
    const std::hash<T> h;
    return h(k.x) ^ (h(k.y) * 0x9E3779B97F4A7C15ull) ^ (h(k.z) * 0xC2B2AE3D27D4EB4Full);
  }
};

}  // namespace detail

/// The mesh with every vertex within `tolerance` (m, the mesh's units; >= 0) of an earlier
/// kept one merged into it, as the file comment says. first_input, when given, receives for
/// each output vertex the index of the input vertex it is a copy of (the lowest-numbered one
/// of those merged into it).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> weld_vertices(const TriangleMesh<T>& mesh, T tolerance,
                                            std::vector<std::uint32_t>* first_input = nullptr) {
  if (!(tolerance >= T(0)) || !std::isfinite(tolerance))
    throw InvalidArgument(detail::concat("weld tolerance must be finite and >= 0, got ", tolerance));
  const std::size_t n = mesh.vertices.size();
  std::vector<std::uint32_t> remap(n);
  TriangleMesh<T> out;
  out.vertices.reserve(n);
  std::vector<std::uint32_t> source;
  source.reserve(n);
  const auto keep = [&](std::size_t i) {
    remap[i] = std::uint32_t(out.vertices.size());
    out.vertices.push_back(mesh.vertices[i]);
    source.push_back(std::uint32_t(i));
  };

  if (tolerance == T(0)) {
    std::unordered_map<detail::ExactKey<T>, std::uint32_t, detail::ExactKeyHash<T>> seen;
    seen.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3<T>& v = mesh.vertices[i];
      if (!v.allFinite()) {
        keep(i);
        continue;
      }
      // Adding +0 turns -0 into +0, so the two zeros hash alike.
      const detail::ExactKey<T> key{v.x() + T(0), v.y() + T(0), v.z() + T(0)};
      const auto [it, inserted] = seen.try_emplace(key, std::uint32_t(out.vertices.size()));
      if (inserted) keep(i); else remap[i] = it->second;
    }
  } else {
    // A grid of cells of side `tolerance` relative to the bounding box's low corner: any
    // vertex within the tolerance lies in one of the 27 cells around.
    bool any = false;
    Vec3<T> lo = Vec3<T>::Zero(), hi = Vec3<T>::Zero();
    for (const auto& v : mesh.vertices) {
      if (!v.allFinite()) continue;
      lo = any ? Vec3<T>(lo.cwiseMin(v)) : v;
      hi = any ? Vec3<T>(hi.cwiseMax(v)) : v;
      any = true;
    }
    const T cells = (hi - lo).maxCoeff() / tolerance;
    if (!(cells < T(std::int64_t(1) << 52)))
      throw InvalidArgument(detail::concat("weld tolerance ", tolerance,
                                           " is too small for a mesh spanning ", (hi - lo).maxCoeff(),
                                           ": more than 2^52 cells per side"));
    const auto cell_of = [&](const Vec3<T>& v) {
      const Vec3<T> c = (v - lo) / tolerance;
      return detail::CellKey{std::int64_t(std::floor(c.x())), std::int64_t(std::floor(c.y())),
                             std::int64_t(std::floor(c.z()))};
    };
    std::unordered_map<detail::CellKey, std::vector<std::uint32_t>, detail::CellKeyHash> grid;
    grid.reserve(n);
    const T tol2 = tolerance * tolerance;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3<T>& v = mesh.vertices[i];
      if (!v.allFinite()) {
        keep(i);
        continue;
      }
      const detail::CellKey c = cell_of(v);
      std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
            if (it == grid.end()) continue;
            for (const std::uint32_t k : it->second)
              if (k < best && (out.vertices[k] - v).squaredNorm() <= tol2) best = k;
          }
      if (best != std::numeric_limits<std::uint32_t>::max()) {
        remap[i] = best;
      } else {
        grid[c].push_back(std::uint32_t(out.vertices.size()));
        keep(i);
      }
    }
  }

  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 3> r{};
    for (int k = 0; k < 3; ++k) {
      if (t[k] >= n)
        throw InvalidArgument(detail::concat("triangle ", &t - mesh.triangles.data(), " refers to vertex ",
                                             t[k], ", but the mesh has only ", n, " vertices"));
      r[k] = remap[t[k]];
    }
    out.triangles.push_back(r);
  }
  if (first_input) *first_input = std::move(source);
  return out;
}

}  // namespace rigid
