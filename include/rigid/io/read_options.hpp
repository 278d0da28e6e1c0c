#pragma once
// What the mesh readers share: their error type and their welding option.

#include <cmath>
#include <limits>
#include <string>

#include "rigid/error.hpp"
#include "rigid/math/types.hpp"

namespace rigid::io {

// A file that cannot be opened or parsed. An InvalidArgument, since the caller passed it;
// the message names the file and, for text formats, the line.
class ReadError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

template <Scalar T>
struct ReadOptions {
  // Corners closer than weld_relative_tolerance times the bounding-box diagonal are one
  // vertex (rigid/mesh/weld.hpp). 1e-7 is about one float ulp of the mesh's size: binary STL
  // stores float32, so copies of one corner agree to that, while distinct corners of any
  // sensible mesh are much farther apart. 0 welds exact duplicates only; < 0 disables welding.
  T weld_relative_tolerance = T(1e-7);
};

// Throws ReadError for a weld tolerance that is NaN or +infinity (any finite value, and
// -infinity, which disables welding like any negative one, are meaningful). The readers check
// it before reading anything.
template <Scalar T>
void require_valid(const ReadOptions<T>& options) {
  const T w = options.weld_relative_tolerance;
  if (std::isnan(w) || w == std::numeric_limits<T>::infinity())
    throw ReadError(rigid::detail::concat("weld_relative_tolerance must be a finite number (< 0 disables welding), got ", w));
}

}  // namespace rigid::io
