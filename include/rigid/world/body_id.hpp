#pragma once
/// @file
/// BodyId, a body's handle in a World: the slot the body occupies and the slot's generation
/// when the body was added. Removing a body bumps its slot's generation, so an id kept after
/// remove_body() is stale and every World function refuses it with InvalidArgument naming
/// it, even once the slot holds another body: a stale id never reads another body's data.

#include <compare>
#include <cstdint>
#include <ostream>

#include "rigid/collision/contact.hpp"

namespace rigid {

/// A body's handle in a World (the file comment). Default-constructed: no body.
struct BodyId {
  BodyIndex index = 0xffffffffu;  ///< the body's slot (Contact::body_a and the constraints' a, b)
  std::uint32_t generation = 0;   ///< the slot's generation when the body was added
  /// Same slot and generation.
  friend bool operator==(BodyId, BodyId) = default;
  /// Ordered by slot, then generation (the world's body order).
  friend auto operator<=>(BodyId, BodyId) = default;
};

/// "index" for a first-generation id, "index (generation g)" for a slot reused g times.
inline std::ostream& operator<<(std::ostream& out, BodyId id) {
  out << id.index;
  if (id.generation != 0) out << " (generation " << id.generation << ")";
  return out;
}

}  // namespace rigid
