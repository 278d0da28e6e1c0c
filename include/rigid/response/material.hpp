#pragma once
/// @file
/// Surface materials and how two of them combine at a contact.
///
/// Combine rule (the one Box2D uses; Catto, Box2D b2MixFriction / b2MixRestitution):
///   friction     mu = sqrt(mu_a mu_b)   (a frictionless surface stays frictionless against
///                                        anything; two equal materials give their own value)
///   restitution  e  = max(e_a, e_b)     (a bouncy ball bounces on any floor)
/// Both are symmetric in A and B, so swapping the bodies of a contact changes nothing.

#include <algorithm>
#include <cmath>

#include "rigid/error.hpp"
#include "rigid/math/types.hpp"

namespace rigid {

/// A surface material.
template <Scalar T>
struct Material {
  T restitution = T(0);  ///< e in [0, 1]: the fraction of the approach speed an impact returns
  T friction = T(0.5);   ///< Coulomb mu >= 0 (static and dynamic alike)
};

/// Throws InvalidArgument naming the value for e outside [0, 1] or a negative or non-finite mu.
template <Scalar T>
void require_valid(const Material<T>& m) {
  if (!(m.restitution >= T(0) && m.restitution <= T(1)))
    throw InvalidArgument(detail::concat("restitution must be in [0, 1], got ", m.restitution));
  if (!(m.friction >= T(0)) || !std::isfinite(m.friction))
    throw InvalidArgument(detail::concat("friction must be finite and >= 0, got ", m.friction));
}

/// The friction coefficient of a contact between materials a and b: sqrt(mu_a mu_b).
template <Scalar T>
[[nodiscard]] T combine_friction(const Material<T>& a, const Material<T>& b) {
  return std::sqrt(a.friction * b.friction);
}

/// The restitution of a contact between materials a and b: max(e_a, e_b).
template <Scalar T>
[[nodiscard]] T combine_restitution(const Material<T>& a, const Material<T>& b) {
  return std::max(a.restitution, b.restitution);
}

}  // namespace rigid
