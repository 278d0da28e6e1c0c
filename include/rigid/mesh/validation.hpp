#pragma once
/// @file
/// Is this triangle mesh the boundary of a solid? Checked before any mass property is
/// computed, in this order, each error naming the first offending triangle, edge or vertex:
///   1. per triangle, in triangle order: indices in range, finite coordinates; zero-area
///      triangles are set aside (or rejected, as the caller asks);
///   2. vertices no triangle uses: finite coordinates;
///   3. per undirected edge of the remaining triangles: exactly two triangles use it (else
///      open boundary, or non-manifold), and they traverse it in opposite directions (else
///      inconsistent winding). Among defective edges the one met first in (triangle, corner)
///      order is named;
///   4. the signed volume: zero (within its round-off) is an error; negative means the
///      triangles wind clockwise seen from outside (inward normals), which is rejected or
///      reported, as the caller asks.
/// A mesh of several closed components passes if each is closed; its volume is their signed
/// sum, so a cavity is an inner component wound inward.
///
/// Zero-area triangles. One adds nothing to the volume or surface integrals, so leaving it
/// out changes no mass property; what it can change is the topology. Without it the mesh is
/// still closed exactly when the other triangles pair its edges among themselves, which is
/// what check 3 on the remaining triangles tests, so DegeneratePolicy::drop_if_closed drops
/// all of them together and accepts the mesh only if that holds. Two shapes occur:
///   - a sliver with two corners on one vertex (i, i, j): its edges i->j and j->i cancel, so
///     the neighbours across them meet each other and dropping it is safe;
///   - a needle with three distinct collinear corners a, m, b: its long edge b->a pairs with
///     one neighbour, its short edges a->m, m->b with others. Unless something else joins
///     them (a second needle the other way round, as the fan triangulation of a face with a
///     vertex on an edge makes), removing it leaves a T-junction: the neighbour's edge a-b
///     against the edges a-m, m-b, which no longer share vertices. That is an open mesh, so
///     the needle is kept and the mesh rejected, naming it and the edge it would open.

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
#include "rigid/mesh/numbering.hpp"
#include "rigid/mesh/operations.hpp"
#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid {

/// Which check a mesh failed (InvalidMesh::defect()).
enum class MeshDefect {
  empty,                 ///< the mesh has no triangles
  index_out_of_range,    ///< a triangle refers to a vertex the mesh does not have
  non_finite_vertex,     ///< a vertex coordinate is NaN or infinite
  degenerate_triangle,   ///< a zero-area triangle that is refused, or cannot be left out
  open_edge,             ///< an edge only one triangle uses: the surface is not closed
  non_manifold_edge,     ///< an edge more than two triangles use
  inconsistent_winding,  ///< two triangles traverse their shared edge in the same direction
  zero_volume,           ///< the signed volume is zero within its round-off
  inward_orientation,    ///< negative signed volume: the triangles wind clockwise seen from outside
};

/// The defect's name in messages ("open boundary edge", ...).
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

/// What validation throws: an InvalidArgument that also says which check failed and where,
/// so a caller can react to, say, an inside-out mesh without parsing the message.
class InvalidMesh : public InvalidArgument {
 public:
  /// triangle() when the defect is not about one triangle.
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  /// The defect, the first offending triangle (mesh index, or npos) and the full message.
  InvalidMesh(MeshDefect defect, std::size_t triangle, const std::string& message)
      : InvalidArgument(message), defect_(defect), triangle_(triangle) {}

  /// Which check failed.
  [[nodiscard]] MeshDefect defect() const noexcept { return defect_; }
  /// The first offending triangle, or npos when the defect is not about one triangle.
  [[nodiscard]] std::size_t triangle() const noexcept { return triangle_; }

 private:
  MeshDefect defect_;
  std::size_t triangle_;
};

/// What to do with a mesh whose triangles wind inward (negative signed volume).
enum class InwardPolicy {
  reject,  ///< throw InvalidMesh(inward_orientation)
  flip,    ///< accept it as if every triangle were flipped, and report that it was
};

/// What to do with a triangle of zero area (collinear or coincident corners).
enum class DegeneratePolicy {
  drop_if_closed,  ///< leave it out if the mesh is closed and consistently wound without it
                   ///< (the header comment says why that is the condition), else reject
  reject,          ///< throw InvalidMesh(degenerate_triangle) for the first one
};

/// How validation treats an inward mesh and zero-area triangles, and how it names them.
struct MeshCheckOptions {
  InwardPolicy inward = InwardPolicy::reject;  ///< an inside-out mesh: refused or taken flipped
  DegeneratePolicy degenerate = DegeneratePolicy::drop_if_closed;  ///< zero-area triangles: dropped or refused
  /// Names for messages (numbering.hpp); the readers provide one. Not owned; may be null.
  const MeshNumbering* numbering = nullptr;
};

/// What validate_solid() found about a mesh that passed.
template <Scalar T>
struct MeshValidation {
  T signed_volume{};                  ///< as the triangles wind (m^3): < 0 for an inward mesh
  T volume_tolerance{};               ///< |signed_volume| below this (m^3) counts as zero
  bool inward = false;                ///< signed_volume < 0 (only with InwardPolicy::flip)
  MeshIntegrals<T> integrals;         ///< solid integrals about the bounding-box centre, as wound,
                                      ///< over the triangles that were kept
  std::vector<std::size_t> dropped;   ///< zero-area triangles left out, ascending mesh indices
};

namespace detail {

// "(x, y, z)" to 17 digits (concat's precision), so corners an ulp apart print apart.
template <Scalar T>
[[nodiscard]] std::string point(const Vec3<T>& v) {
  return concat("(", v.x(), ", ", v.y(), ", ", v.z(), ")");
}

template <Scalar T>
[[nodiscard]] std::string format_triangle(const TriangleMesh<T>& mesh, std::size_t t,
                                          const MeshNumbering* numbering = nullptr) {
  const auto& tri = mesh.triangles[t];
  return concat(triangle_label(numbering, t), " (vertices ", vertex_number(numbering, tri[0]), ", ",
                vertex_number(numbering, tri[1]), ", ", vertex_number(numbering, tri[2]), ")");
}

// A zero-area triangle is one whose doubled area |e x f| is within the round-off of its own
// computation. With e, f the two edges at the corner opposite the longest edge, rounding the
// edge vectors and the cross product is bounded by about 2.5 eps |e| |f|; 4 eps |e| |f| is
// the margin. (Scaling by the longest edge squared instead would call a sliver with one
// float-ulp-short edge degenerate although its area is computed to a few ulps.) Exact
// duplicates (an index used twice, or two coincident vertices) always fall under it.
template <Scalar T>
[[nodiscard]] bool is_degenerate(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) {
  const Vec3<T> ab = b - a, bc = c - b, ca = a - c;
  const T lab = ab.squaredNorm(), lbc = bc.squaredNorm(), lca = ca.squaredNorm();
  Vec3<T> e, f;
  if (lab >= lbc && lab >= lca) {  // longest ab: corner c
    e = ca, f = bc;
  } else if (lbc >= lca) {  // longest bc: corner a
    e = ab, f = ca;
  } else {  // longest ca: corner b
    e = bc, f = ab;
  }
  return !(e.cross(f).norm() > T(4) * std::numeric_limits<T>::epsilon() * e.norm() * f.norm());
}

// Why triangle t has zero area, in the user's numbering.
template <Scalar T>
[[nodiscard]] std::string degenerate_reason(const TriangleMesh<T>& mesh, std::size_t t,
                                            const MeshNumbering* numbering) {
  const auto& tri = mesh.triangles[t];
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t i = tri[k], j = tri[(k + 1) % 3];
    if (i == j)
      return concat("two of its corners are the same vertex ", vertex_number(numbering, i), " = ",
                    point(mesh.vertices[i]));
  }
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t i = tri[k], j = tri[(k + 1) % 3];
    if (mesh.vertices[i] == mesh.vertices[j])
      return concat("its corners ", vertex_number(numbering, i), " and ", vertex_number(numbering, j),
                    " coincide at ", point(mesh.vertices[i]));
  }
  return concat("its corners ", point(mesh.vertices[tri[0]]), ", ", point(mesh.vertices[tri[1]]), ", ",
                point(mesh.vertices[tri[2]]), " are collinear");
}

// Checks 1 and 2. Returns the zero-area triangles in triangle order (under
// DegeneratePolicy::reject it throws at the first instead).
template <Scalar T>
[[nodiscard]] std::vector<std::size_t> check_triangles(const TriangleMesh<T>& mesh, const MeshCheckOptions& options) {
  const MeshNumbering* numbering = options.numbering;
  if (mesh.triangles.empty())
    throw InvalidMesh(MeshDefect::empty, InvalidMesh::npos,
                      concat("mesh has no triangles (", mesh.vertices.size(), " vertices)"));
  require_matching(numbering, mesh.triangles.size(), mesh.vertices.size());
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::size_t> degenerate;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (tri[k] >= nv)
        throw InvalidMesh(MeshDefect::index_out_of_range, t,
                          concat(triangle_label(numbering, t), " refers to vertex ", tri[k],
                                 ", but the mesh has only ", nv, " vertices"));
    for (int k = 0; k < 3; ++k)
      if (!mesh.vertices[tri[k]].allFinite())
        throw InvalidMesh(MeshDefect::non_finite_vertex, t,
                          concat(format_triangle(mesh, t, numbering), " has a non-finite vertex ",
                                 vertex_number(numbering, tri[k]), " = ", point(mesh.vertices[tri[k]])));
    if (!is_degenerate(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]])) continue;
    if (options.degenerate == DegeneratePolicy::reject)
      throw InvalidMesh(MeshDefect::degenerate_triangle, t,
                        concat(format_triangle(mesh, t, numbering), " is degenerate (zero area): ",
                               degenerate_reason(mesh, t, numbering)));
    degenerate.push_back(t);
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (!mesh.vertices[v].allFinite())
      throw InvalidMesh(MeshDefect::non_finite_vertex, InvalidMesh::npos,
                        concat("vertex ", vertex_number(numbering, v), " (used by no triangle) is non-finite: ",
                               point(mesh.vertices[v])));
  if (!degenerate.empty() && degenerate.size() == mesh.triangles.size())
    throw InvalidMesh(MeshDefect::degenerate_triangle, 0,
                      concat("every triangle of the mesh has zero area, ", format_triangle(mesh, 0, numbering),
                             " for one: ", degenerate_reason(mesh, 0, numbering)));
  return degenerate;
}

// Check 3 over the triangles not in `dropped` (ascending). Each undirected edge (lo, hi) is
// filed under its lower vertex by a counting sort (linear in the edge count), and each
// vertex's short list is then sorted by (hi, payload); a group of equal (lo, hi) is then
// every use of one edge. The payload (3 t + corner, then the direction bit) orders the uses
// within a group by triangle, so the result does not depend on any sort's stability. A
// defective edge that is also an edge of a dropped triangle is blamed on that triangle: it
// is defective because the triangle was left out.
template <Scalar T>
void check_edges(const TriangleMesh<T>& mesh, const MeshNumbering* numbering = nullptr,
                 const std::vector<std::size_t>& dropped = {}) {
  const std::size_t n = mesh.triangles.size();
  const std::size_t nv = mesh.vertices.size();
  struct Use {
    std::uint32_t hi;  // the edge's higher vertex (lo is the bucket)
    std::uint64_t payload;
    bool operator<(const Use& o) const {
      return hi != o.hi ? hi < o.hi : payload < o.payload;
    }
  };
  std::vector<char> skip(dropped.empty() ? 0 : n, 0);
  for (const std::size_t t : dropped) skip[t] = 1;
  const auto kept = [&](std::size_t t) { return skip.empty() || !skip[t]; };

  std::vector<std::size_t> start(nv + 1, 0);
  for (std::size_t t = 0; t < n; ++t)
    if (kept(t))
      for (std::size_t k = 0; k < 3; ++k)
        ++start[std::min(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Use> uses(start[nv]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < n; ++t) {
    if (!kept(t)) continue;
    const auto& tri = mesh.triangles[t];
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t i = tri[k], j = tri[(k + 1) % 3];
      uses[fill[std::min(i, j)]++] = Use{std::max(i, j), ((3 * std::uint64_t(t) + k) << 1) | std::uint64_t(i > j)};
    }
  }

  // The dropped triangles' edges (lo, hi, triangle), sorted, to look defective edges up in.
  struct DroppedEdge {
    std::uint32_t lo, hi;
    std::size_t t;
    bool operator<(const DroppedEdge& o) const {
      return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : t < o.t;
    }
  };
  std::vector<DroppedEdge> dropped_edges;
  for (const std::size_t t : dropped)
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t i = mesh.triangles[t][k], j = mesh.triangles[t][(k + 1) % 3];
      if (i != j) dropped_edges.push_back({std::min(i, j), std::max(i, j), t});
    }
  std::sort(dropped_edges.begin(), dropped_edges.end());
  const auto dropped_owner = [&](std::uint32_t lo, std::uint32_t hi) -> std::size_t {
    const auto it = std::lower_bound(dropped_edges.begin(), dropped_edges.end(), DroppedEdge{lo, hi, 0});
    return it != dropped_edges.end() && it->lo == lo && it->hi == hi ? it->t : InvalidMesh::npos;
  };

  struct Defect {
    std::size_t begin = 0, end = 0;  // its group in `uses`; end == 0: none found
    std::uint32_t lo = 0;
    MeshDefect defect = MeshDefect::open_edge;
    std::uint64_t first_use = std::numeric_limits<std::uint64_t>::max();
    std::size_t owner = InvalidMesh::npos;  // the dropped triangle it is blamed on
  };
  Defect worst, worst_blamed;  // the defective groups met first, overall and blamed on a drop
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = uses.begin() + std::ptrdiff_t(start[v]), last = uses.begin() + std::ptrdiff_t(start[v + 1]);
    std::sort(first, last);
    for (std::size_t g = start[v]; g < start[v + 1];) {
      std::size_t e = g + 1;
      while (e < start[v + 1] && uses[e].hi == uses[g].hi) ++e;
      const std::size_t count = e - g;
      const bool defective = count != 2 || (uses[g].payload & 1u) == (uses[g + 1].payload & 1u);
      if (defective) {
        Defect d;
        d.begin = g;
        d.end = e;
        d.lo = std::uint32_t(v);
        d.first_use = uses[g].payload;
        d.defect = count == 1 ? MeshDefect::open_edge
                   : count > 2 ? MeshDefect::non_manifold_edge
                               : MeshDefect::inconsistent_winding;
        if (d.first_use < worst.first_use) worst = d;
        if (!dropped_edges.empty() && d.first_use < worst_blamed.first_use) {
          d.owner = dropped_owner(d.lo, uses[g].hi);
          if (d.owner != InvalidMesh::npos) worst_blamed = d;
        }
      }
      g = e;
    }
  }
  if (worst.end == 0) return;

  const auto triangle_of = [](std::uint64_t payload) { return std::size_t(payload >> 1) / 3; };
  const Defect& d = worst_blamed.end != 0 ? worst_blamed : worst;
  const std::string edge = concat("edge (", vertex_number(numbering, d.lo), ", ",
                                  vertex_number(numbering, uses[d.begin].hi), ")");
  const std::size_t t0 = triangle_of(uses[d.begin].payload);
  const std::size_t count = d.end - d.begin;
  std::string sharers;  // the triangles using a non-manifold edge
  {
    const std::size_t shown = std::min<std::size_t>(count, 8);
    for (std::size_t u = 0; u < shown; ++u)
      sharers += concat(u ? ", " : "", triangle_label(numbering, triangle_of(uses[d.begin + u].payload)));
    if (shown < count) sharers += ", ...";
  }
  const std::size_t t1 = count > 1 ? triangle_of(uses[d.begin + 1].payload) : t0;

  if (d.owner != InvalidMesh::npos) {
    std::string consequence;
    switch (d.defect) {
      case MeshDefect::open_edge:
        consequence = concat(edge, " of ", format_triangle(mesh, t0, numbering),
                             " would be left open (a T-junction: only the zero-area triangle joined it to its "
                             "neighbours)");
        break;
      case MeshDefect::non_manifold_edge:
        consequence = concat(edge, " would still be shared by ", count, " triangles (", sharers, ")");
        break;
      default:
        consequence = concat(format_triangle(mesh, t0, numbering), " and ", format_triangle(mesh, t1, numbering),
                             " would traverse ", edge, " in the same direction");
    }
    throw InvalidMesh(MeshDefect::degenerate_triangle, d.owner,
                      concat(format_triangle(mesh, d.owner, numbering), " is degenerate (zero area): ",
                             degenerate_reason(mesh, d.owner, numbering),
                             "; it cannot be dropped, since without it ", consequence,
                             ", so the mesh would not be closed"));
  }

  // A defect the dropped triangles did not cause; say they were dropped, since the edge
  // counts above are those of the other triangles.
  std::string note;
  if (!dropped.empty()) {
    note = concat(" (", dropped.size(), " zero-area triangle", dropped.size() > 1 ? "s" : "", " left out: ");
    for (std::size_t k = 0; k < std::min<std::size_t>(dropped.size(), 8); ++k)
      note += concat(k ? ", " : "", triangle_label(numbering, dropped[k]));
    note += dropped.size() > 8 ? ", ...)" : ")";
  }
  switch (d.defect) {
    case MeshDefect::open_edge:
      throw InvalidMesh(d.defect, t0,
                        concat(edge, " of ", format_triangle(mesh, t0, numbering),
                               " is an open boundary edge: no other triangle shares it, so the "
                               "mesh is not closed", note));
    case MeshDefect::non_manifold_edge:
      throw InvalidMesh(d.defect, t0,
                        concat(edge, " is non-manifold: ", count, " triangles share it (", sharers,
                               "), a closed surface has two", note));
    default:
      throw InvalidMesh(d.defect, t1,
                        concat("inconsistent winding: ", format_triangle(mesh, t0, numbering), " and ",
                               format_triangle(mesh, t1, numbering), " traverse ", edge,
                               " in the same direction, so one of them is flipped relative to "
                               "its neighbour", note));
  }
}

template <Scalar T>
[[nodiscard]] TriangleMesh<T> without_triangles(const TriangleMesh<T>& mesh, const std::vector<std::size_t>& dropped) {
  TriangleMesh<T> out;
  out.vertices = mesh.vertices;
  out.triangles.reserve(mesh.triangles.size() - dropped.size());
  std::size_t next = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (next < dropped.size() && dropped[next] == t) {
      ++next;
      continue;
    }
    out.triangles.push_back(mesh.triangles[t]);
  }
  return out;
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

// The solid integrals of the triangles that were kept; the reference point is the
// bounding-box centre of all vertices either way.
template <Scalar T>
[[nodiscard]] MeshIntegrals<T> kept_solid_integrals(const TriangleMesh<T>& mesh, const std::vector<std::size_t>& dropped) {
  const Vec3<T> o = bounding_box_centre(mesh);
  if (dropped.empty()) return solid_integrals(mesh, o);
  return solid_integrals(without_triangles(mesh, dropped), o);
}

}  // namespace detail

/// Checks 1-3 of the header comment: the mesh is a closed, consistently wound, manifold
/// surface once its zero-area triangles are left out (or, with DegeneratePolicy::reject, has
/// none). Throws InvalidMesh naming the first defect; returns the triangles left out.
template <Scalar T>
std::vector<std::size_t> validate_closed_surface(const TriangleMesh<T>& mesh, const MeshCheckOptions& options = {}) {
  std::vector<std::size_t> dropped = detail::check_triangles(mesh, options);
  detail::check_edges(mesh, options.numbering, dropped);
  return dropped;
}

/// All four checks. With InwardPolicy::flip an inward mesh passes with inward = true.
template <Scalar T>
MeshValidation<T> validate_solid(const TriangleMesh<T>& mesh, const MeshCheckOptions& options) {
  std::vector<std::size_t> dropped = validate_closed_surface(mesh, options);
  MeshValidation<T> out = detail::check_volume(detail::kept_solid_integrals(mesh, dropped), options.inward);
  out.dropped = std::move(dropped);
  return out;
}

/// All four checks with only the inward policy chosen (zero-area triangles dropped if the mesh stays closed).
template <Scalar T>
MeshValidation<T> validate_solid(const TriangleMesh<T>& mesh, InwardPolicy policy = InwardPolicy::reject) {
  MeshCheckOptions options;
  options.inward = policy;
  return validate_solid(mesh, options);
}

/// The signed volume as the triangles wind (m^3), about the bounding-box centre (so accurate
/// far from the origin), with the surface checks but without the sign checks: a diagnostic for
/// orientation. Throws InvalidMesh for checks 1-3.
template <Scalar T>
[[nodiscard]] T signed_volume(const TriangleMesh<T>& mesh, const MeshCheckOptions& options = {}) {
  return detail::kept_solid_integrals(mesh, validate_closed_surface(mesh, options)).measure;
}

}  // namespace rigid
