#pragma once
/// @file
/// What the narrow phase (narrow_phase.hpp) is asked for: the margin within which surfaces
/// count as touching, the merge distance, the cylinder rim's polygon and the manifold reach.
/// Apart from the narrow phase because the per-shape-pair kernels (mesh_contacts.hpp) read the
/// options too, and a caller that only configures contacts needs neither FCL nor the kernels.

#include <cmath>

#include "rigid/error.hpp"
#include "rigid/math/types.hpp"

namespace rigid {

/// What the narrow phase reports as touching, and how it thins and widens a pair's contacts.
template <Scalar T>
struct ContactOptions {
  T margin = T(1e-6);          ///< m: separations up to this are reported, with depth 0
  T merge_distance = T(1e-6);  ///< m: contacts of one pair closer than this are one contact
  int cylinder_rim_points = 8; ///< a cylinder cap in contact is this regular polygon (3..32)
  T manifold_reach = T(0);     ///< m: points of touching features this far apart are reported too
};

/// Throws InvalidArgument naming a distance that is negative or not finite. (The rim point
/// count is clamped into 3..32 where it is used.)
template <Scalar T>
void require_valid(const ContactOptions<T>& options) {
  if (!(options.margin >= T(0)) || !std::isfinite(options.margin))
    throw InvalidArgument(detail::concat("contact margin must be finite and >= 0, got ", options.margin));
  if (!(options.merge_distance >= T(0)) || !std::isfinite(options.merge_distance))
    throw InvalidArgument(detail::concat("contact merge distance must be finite and >= 0, got ", options.merge_distance));
  if (!(options.manifold_reach >= T(0)) || !std::isfinite(options.manifold_reach))
    throw InvalidArgument(detail::concat("contact manifold reach must be finite and >= 0, got ", options.manifold_reach));
}

}  // namespace rigid
