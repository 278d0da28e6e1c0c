#pragma once
// Is this triangle mesh the boundary of a solid? Checked before any mass property is
// computed, in this order, each error naming the first offending triangle, edge or vertex:
//   1. per triangle, in triangle order: indices in range, finite coordinates, non-zero area;
//   2. vertices no triangle uses: finite coordinates;
//   3. per undirected edge: exactly two triangles use it (else open boundary, or
//      non-manifold), and they traverse it in opposite directions (else inconsistent
//      winding). Among defective edges the one met first in (triangle, corner) order is named;
//   4. the signed volume: zero (within its round-off) is an error; negative means the
//      triangles wind clockwise seen from outside (inward normals), which is rejected or
//      reported, as the caller asks.
// A mesh of several closed components passes if each is closed; its volume is their signed
// sum, so a cavity is an inner component wound inward.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rigid/error.hpp"
#include "rigid/mesh/integrals.hpp"
#include "rigid/mesh/operations.hpp"
#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid {

enum class MeshDefect {
  empty,
  index_out_of_range,
  non_finite_vertex,
  degenerate_triangle,
  open_edge,
  non_manifold_edge,
  inconsistent_winding,
  zero_volume,
  inward_orientation,
};

[[nodiscard]] constexpr std::string_view to_string(MeshDefect d) {
  switch (d) {
    case MeshDefect::empty: return "empty mesh";
    case MeshDefect::index_out_of_range: return "vertex index out of range";
    case MeshDefect::non_finite_vertex: return "non-finite vertex";
    case MeshDefect::degenerate_triangle: return "degenerate triangle";
    case MeshDefect::open_edge: return "open boundary edge";
    case MeshDefect::non_manifold_edge: return "non-manifold edge";
    case MeshDefect::inconsistent_winding: return "inconsistent winding";
    case MeshDefect::zero_volume: return "zero volume";
    case MeshDefect::inward_orientation: return "inward orientation";
  }
  return "unknown mesh defect";
}

// What validation throws: an InvalidArgument that also says which check failed and where,
// so a caller can react to, say, an inside-out mesh without parsing the message.
class InvalidMesh : public InvalidArgument {
 public:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  InvalidMesh(MeshDefect defect, std::size_t triangle, const std::string& message)
      : InvalidArgument(message), defect_(defect), triangle_(triangle) {}

  [[nodiscard]] MeshDefect defect() const noexcept { return defect_; }
  // The first offending triangle, or npos when the defect is not about one triangle.
  [[nodiscard]] std::size_t triangle() const noexcept { return triangle_; }

 private:
  MeshDefect defect_;
  std::size_t triangle_;
};

// What to do with a mesh whose triangles wind inward (negative signed volume).
enum class InwardPolicy {
  reject,  // throw InvalidMesh(inward_orientation)
  flip,    // accept it as if every triangle were flipped, and report that it was
};

template <Scalar T>
struct MeshValidation {
  T signed_volume{};           // as the triangles wind: < 0 for an inward mesh
  T volume_tolerance{};        // |signed_volume| below this counts as zero
  bool inward = false;         // signed_volume < 0 (only with InwardPolicy::flip)
  MeshIntegrals<T> integrals;  // the solid integrals about the bounding-box centre, as wound
};

namespace detail {

template <Scalar T>
[[nodiscard]] std::string format_triangle(const TriangleMesh<T>& mesh, std::size_t t) {
  const auto& tri = mesh.triangles[t];
  return concat("triangle ", t, " (vertices ", tri[0], ", ", tri[1], ", ", tri[2], ")");
}

// A zero-area triangle is one whose doubled area |e1 x e2| is within the round-off of its own
// computation from the edge vectors: a few ulps of the longest edge squared. Exact duplicates
// (an index used twice, or two coincident vertices) always fall under it.
template <Scalar T>
[[nodiscard]] bool is_degenerate(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) {
  const Vec3<T> e0 = b - a, e1 = c - a, e2 = c - b;
  const T longest2 = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
  return !(e0.cross(e1).norm() > T(4) * std::numeric_limits<T>::epsilon() * longest2);
}

template <Scalar T>
void check_triangles(const TriangleMesh<T>& mesh) {
  if (mesh.triangles.empty())
    throw InvalidMesh(MeshDefect::empty, InvalidMesh::npos,
                      concat("mesh has no triangles (", mesh.vertices.size(), " vertices)"));
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (tri[k] >= nv)
        throw InvalidMesh(MeshDefect::index_out_of_range, t,
                          concat(format_triangle(mesh, t), " refers to vertex ", tri[k],
                                 ", but the mesh has only ", nv, " vertices"));
    for (int k = 0; k < 3; ++k)
      if (!mesh.vertices[tri[k]].allFinite())
        throw InvalidMesh(MeshDefect::non_finite_vertex, t,
                          concat(format_triangle(mesh, t), " has a non-finite vertex ", tri[k],
                                 " = (", mesh.vertices[tri[k]].transpose(), ")"));
    const Vec3<T>& a = mesh.vertices[tri[0]];
    const Vec3<T>& b = mesh.vertices[tri[1]];
    const Vec3<T>& c = mesh.vertices[tri[2]];
    if (is_degenerate(a, b, c))
      throw InvalidMesh(MeshDefect::degenerate_triangle, t,
                        concat(format_triangle(mesh, t),
                               " is degenerate (zero area): its corners (", a.transpose(), "), (",
                               b.transpose(), "), (", c.transpose(), ") are collinear or coincide"));
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (!mesh.vertices[v].allFinite())
      throw InvalidMesh(MeshDefect::non_finite_vertex, InvalidMesh::npos,
                        concat("vertex ", v, " (used by no triangle) is non-finite: (",
                               mesh.vertices[v].transpose(), ")"));
}

// Each undirected edge (lo, hi) is filed under its lower vertex by a counting sort (linear
// in the edge count), and each vertex's short list is then sorted by (hi, payload); a group
// of equal (lo, hi) is then every use of one edge. The payload (3 t + corner, then the
// direction bit) orders the uses within a group by triangle, so the result does not depend
// on any sort's stability.
template <Scalar T>
void check_edges(const TriangleMesh<T>& mesh) {
  const std::size_t n = mesh.triangles.size();
  const std::size_t nv = mesh.vertices.size();
  struct Use {
    std::uint32_t hi;  // the edge's higher vertex (lo is the bucket)
    std::uint64_t payload;
    bool operator<(const Use& o) const {
      return hi != o.hi ? hi < o.hi : payload < o.payload;
    }
  };
  std::vector<std::size_t> start(nv + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (std::size_t k = 0; k < 3; ++k) ++start[std::min(tri[k], tri[(k + 1) % 3]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Use> uses(3 * n);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[t];
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t i = tri[k], j = tri[(k + 1) % 3];
      uses[fill[std::min(i, j)]++] = Use{std::max(i, j), ((3 * std::uint64_t(t) + k) << 1) | std::uint64_t(i > j)};
    }
  }

  std::size_t worst_begin = 0, worst_end = 0;  // the defective group met first
  std::uint32_t worst_lo = 0;
  MeshDefect worst_defect = MeshDefect::open_edge;
  std::uint64_t worst_use = std::numeric_limits<std::uint64_t>::max();
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = uses.begin() + std::ptrdiff_t(start[v]), last = uses.begin() + std::ptrdiff_t(start[v + 1]);
    std::sort(first, last);
    for (std::size_t g = start[v]; g < start[v + 1];) {
      std::size_t e = g + 1;
      while (e < start[v + 1] && uses[e].hi == uses[g].hi) ++e;
      const std::size_t count = e - g;
      const bool defective = count != 2 || (uses[g].payload & 1u) == (uses[g + 1].payload & 1u);
      if (defective && uses[g].payload < worst_use) {
        worst_use = uses[g].payload;
        worst_begin = g;
        worst_end = e;
        worst_lo = std::uint32_t(v);
        worst_defect = count == 1  ? MeshDefect::open_edge
                       : count > 2 ? MeshDefect::non_manifold_edge
                                   : MeshDefect::inconsistent_winding;
      }
      g = e;
    }
  }
  if (worst_end == 0) return;

  const auto triangle_of = [](std::uint64_t payload) { return std::size_t(payload >> 1) / 3; };
  const std::string edge = concat("edge (", worst_lo, ", ", uses[worst_begin].hi, ")");
  const std::size_t t0 = triangle_of(uses[worst_begin].payload);
  switch (worst_defect) {
    case MeshDefect::open_edge:
      throw InvalidMesh(worst_defect, t0,
                        concat(edge, " of ", format_triangle(mesh, t0),
                               " is an open boundary edge: no other triangle shares it, so the "
                               "mesh is not closed"));
    case MeshDefect::non_manifold_edge: {
      std::string list;
      const std::size_t shown = std::min<std::size_t>(worst_end - worst_begin, 8);
      for (std::size_t u = 0; u < shown; ++u)
        list += concat(u ? ", " : "", triangle_of(uses[worst_begin + u].payload));
      if (shown < worst_end - worst_begin) list += ", ...";
      throw InvalidMesh(worst_defect, t0,
                        concat(edge, " is non-manifold: ", worst_end - worst_begin,
                               " triangles share it (", list, "), a closed surface has two"));
    }
    default: {
      const std::size_t t1 = triangle_of(uses[worst_begin + 1].payload);
      throw InvalidMesh(worst_defect, t1,
                        concat("inconsistent winding: ", format_triangle(mesh, t0), " and ",
                               format_triangle(mesh, t1), " traverse ", edge,
                               " in the same direction, so one of them is flipped relative to "
                               "its neighbour"));
    }
  }
}

// The blocked sum of n terms carries at most (kBlock + n / kBlock) eps of the sum of their
// magnitudes, plus a few ulps for each term's own rounding: a signed volume below that
// cannot be told from zero.
template <Scalar T>
[[nodiscard]] T volume_tolerance(const MeshIntegrals<T>& in) {
  const T n = T(in.terms);
  const T block = T(kIntegralBlock);
  const T terms = T(8) + std::min(n, block) + n / block;
  return terms * std::numeric_limits<T>::epsilon() * in.magnitude;
}

template <Scalar T>
MeshValidation<T> check_volume(const MeshIntegrals<T>& integrals, InwardPolicy policy) {
  MeshValidation<T> out;
  out.integrals = integrals;
  out.signed_volume = integrals.measure;
  out.volume_tolerance = volume_tolerance(integrals);
  if (!(std::abs(out.signed_volume) > out.volume_tolerance))
    throw InvalidMesh(MeshDefect::zero_volume, InvalidMesh::npos,
                      concat("mesh encloses zero volume: signed volume ", out.signed_volume,
                             " is within its round-off ", out.volume_tolerance,
                             " (a flat or self-cancelling surface)"));
  out.inward = out.signed_volume < T(0);
  if (out.inward && policy == InwardPolicy::reject)
    throw InvalidMesh(MeshDefect::inward_orientation, InvalidMesh::npos,
                      concat("mesh is oriented inward: signed volume ", out.signed_volume,
                             " < 0, its triangles wind clockwise seen from outside; flip it "
                             "(flip_orientation, or InwardPolicy::flip)"));
  return out;
}

}  // namespace detail

// Checks 1-3 of the header comment: the mesh is a closed, consistently wound, manifold
// surface of non-degenerate triangles. Throws InvalidMesh naming the first defect.
template <Scalar T>
void validate_closed_surface(const TriangleMesh<T>& mesh) {
  detail::check_triangles(mesh);
  detail::check_edges(mesh);
}

// All four checks. With InwardPolicy::flip an inward mesh passes with inward = true.
template <Scalar T>
MeshValidation<T> validate_solid(const TriangleMesh<T>& mesh, InwardPolicy policy = InwardPolicy::reject) {
  validate_closed_surface(mesh);
  return detail::check_volume(solid_integrals(mesh, bounding_box_centre(mesh)), policy);
}

// The signed volume as the triangles wind, about the bounding-box centre (so accurate far
// from the origin), with the surface checks but without the sign checks: a diagnostic for
// orientation. Throws InvalidMesh for checks 1-3.
template <Scalar T>
[[nodiscard]] T signed_volume(const TriangleMesh<T>& mesh) {
  validate_closed_surface(mesh);
  return solid_integrals(mesh, bounding_box_centre(mesh)).measure;
}

}  // namespace rigid
