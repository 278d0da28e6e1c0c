#pragma once
/// @file
/// What the mesh readers share: their error type, their welding options and the numbering of
/// what they read.

#include <cmath>
#include <limits>
#include <string>

#include "rigid/error.hpp"
#include "rigid/math/types.hpp"
#include "rigid/mesh/numbering.hpp"
#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid::io {

/// A file that cannot be opened or parsed. An InvalidArgument, since the caller passed it;
/// the message names the file and, for text formats, the line.
class ReadError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// How the readers weld corners into vertices (rigid/mesh/weld.hpp).
///
/// The default merges corners whose coordinates are
/// identical and nothing else. That is what STL needs: it repeats every corner of every facet,
/// and an exporter writes one vertex's copies with the same bits (binary) or the same text
/// (ASCII), so exact matching finds every shared corner. Any tolerance would also merge
/// distinct corners closer than it, and valid files have them: two corners one float32 ulp
/// apart (1.2e-7 at 1 m) are within any tolerance of "about float precision" (the former
/// default, 1e-7 of the diagonal), and merging them collapses the triangles between them
/// into slivers. A tolerance is therefore a repair the
/// caller asks for, for files whose copies of a corner disagree: an absolute one in the
/// file's units, or one relative to the mesh's size, whichever is larger.
template <Scalar T>
struct ReadOptions {
  /// Absolute weld tolerance, file units (metres for a file in metres); >= 0.
  T weld_tolerance = T(0);
  /// Tolerance as a fraction of the bounding-box diagonal; 0 adds none, < 0 disables welding
  /// altogether (every corner its own vertex, as in the file).
  T weld_relative_tolerance = T(0);
};

/// Throws ReadError for a weld tolerance that is NaN or +infinity (any finite value, and
/// -infinity, which disables welding like any negative one, are meaningful), or an absolute
/// one that is negative or not finite. The readers check it before reading anything.
template <Scalar T>
void require_valid(const ReadOptions<T>& options) {
  const T w = options.weld_relative_tolerance;
  if (std::isnan(w) || w == std::numeric_limits<T>::infinity())
    throw ReadError(rigid::detail::concat("weld_relative_tolerance must be a finite number (< 0 disables welding), got ", w));
  const T a = options.weld_tolerance;
  if (!(a >= T(0)) || !std::isfinite(a))
    throw ReadError(rigid::detail::concat("weld_tolerance must be finite and >= 0, got ", a));
}

/// A mesh as read, with how the file numbers its triangles and vertices (1-based, file order,
/// before welding) for messages: pass &numbering in MeshMassOptions or MeshCheckOptions.
template <Scalar T>
struct NumberedMesh {
  TriangleMesh<T> mesh;     ///< the welded mesh, in the file's coordinates and units
  MeshNumbering numbering;  ///< the file's number of each of its triangles and vertices
};

}  // namespace rigid::io
