#pragma once
/// @file
/// Surface materials and how two of them combine at a contact.
///
/// Each material may name the rule by which its friction and its restitution combine with
/// another's (PhysX's combine modes, plus the geometric mean). When the two materials of a
/// contact name different rules, the one later in this list wins, as in PhysX:
///
///     library default < average < geometric < min < multiply < max
///
/// The library default (neither material names a rule) is the one Box2D uses (Catto,
/// b2MixFriction / b2MixRestitution):
///   friction     mu = sqrt(mu_a mu_b)   (a frictionless surface stays frictionless against
///                                        anything; two equal materials give their own value)
///   restitution  e  = max(e_a, e_b)     (a bouncy ball bounces on any floor)
/// Every rule is symmetric in A and B, so swapping the bodies of a contact changes nothing.
///
/// Write materials with their field names: `Material<double>{.restitution = 0.5, .friction = 0.3}`.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "rigid/error.hpp"
#include "rigid/math/types.hpp"

namespace rigid {

/// How two materials' values combine at a contact (see the file comment for the precedence).
enum class Combine : std::uint8_t {
  library_default,  ///< friction: geometric; restitution: max
  average,          ///< (a + b) / 2
  geometric,        ///< sqrt(a b)
  min,              ///< the smaller
  multiply,         ///< a b
  max               ///< the larger
};

/// A surface material.
template <Scalar T>
struct Material {
  T restitution = T(0);  ///< e in [0, 1]: the fraction of the approach speed an impact returns
  T friction = T(0.5);   ///< Coulomb mu >= 0 (static and dynamic alike)
  Combine friction_combine = Combine::library_default;     ///< how friction combines with another's
  Combine restitution_combine = Combine::library_default;  ///< how restitution combines with another's
};

/// Throws InvalidArgument naming the value for e outside [0, 1], a negative or non-finite mu,
/// or a combine rule that is not one of Combine's values.
template <Scalar T>
void require_valid(const Material<T>& m) {
  if (!(m.restitution >= T(0) && m.restitution <= T(1)))
    throw InvalidArgument(detail::concat("restitution must be in [0, 1], got ", m.restitution));
  if (!(m.friction >= T(0)) || !std::isfinite(m.friction))
    throw InvalidArgument(detail::concat("friction must be finite and >= 0, got ", m.friction));
  for (const Combine c : {m.friction_combine, m.restitution_combine})
    if (static_cast<std::uint8_t>(c) > static_cast<std::uint8_t>(Combine::max))
      throw InvalidArgument(detail::concat("unknown combine rule ", static_cast<int>(c)));
}

/// The value a and b give under `rule` (library_default: `fallback`).
template <Scalar T>
[[nodiscard]] T combine(Combine rule, T a, T b, Combine fallback) {
  switch (rule == Combine::library_default ? fallback : rule) {
    case Combine::average: return T(0.5) * (a + b);
    case Combine::min: return std::min(a, b);
    case Combine::multiply: return a * b;
    case Combine::max: return std::max(a, b);
    case Combine::geometric:
    case Combine::library_default: break;
  }
  return std::sqrt(a * b);
}

/// The rule a contact between materials naming x and y uses: the later one in Combine.
[[nodiscard]] inline Combine combine_rule(Combine x, Combine y) {
  return static_cast<std::uint8_t>(x) >= static_cast<std::uint8_t>(y) ? x : y;
}

/// The friction coefficient of a contact between materials a and b.
template <Scalar T>
[[nodiscard]] T combine_friction(const Material<T>& a, const Material<T>& b) {
  return combine(combine_rule(a.friction_combine, b.friction_combine), a.friction, b.friction, Combine::geometric);
}

/// The restitution of a contact between materials a and b.
template <Scalar T>
[[nodiscard]] T combine_restitution(const Material<T>& a, const Material<T>& b) {
  return combine(combine_rule(a.restitution_combine, b.restitution_combine), a.restitution, b.restitution,
                 Combine::max);
}

}  // namespace rigid
