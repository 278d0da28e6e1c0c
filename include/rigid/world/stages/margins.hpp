#pragma once
/// @file
/// How far apart two surfaces may be and still be reported, for the step of length h: the one
/// rule the pair finder (box margins) and the narrow phase (pair margins) share, so a pair the
/// narrow phase would report is always a candidate.

#include <algorithm>

#include "rigid/collision/contact.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/settings.hpp"

namespace rigid::stages {

/// The margins of one step (h, s) of a world's bodies.
template <Scalar T>
struct Margins {
  const WorldSettings<T>& settings;  ///< the speculative distance, the touching margin, gravity
  const BodyStore<T>& store;         ///< the bodies' types, velocities and shapes
  T h;                               ///< the step (s); 0 to measure contacts at rest

  /// How far body i can travel towards another within the step: |v| h plus gravity's g h^2.
  [[nodiscard]] T reach(BodyIndex i) const {
    const T speed = store.records[i].type == BodyType::fixed ? T(0) : store.states[i].p_world.norm() * store.records[i].mass.inverse_mass();
    return speed * h + settings.gravity.norm() * h * h;
  }
  /// Body i's box grows by the speculative distance, or its reach in the step if larger, so a
  /// fast body is caught a step before it would pass into another (the other box of the pair
  /// may stay tight: one grown box suffices for the overlap test); with speculative contacts
  /// off, by the touching margin.
  [[nodiscard]] T box(BodyIndex i) const {
    if (!settings.speculative_contacts) return settings.broad_phase_margin;
    return std::max({settings.speculative_distance, settings.broad_phase_margin, T(2) * reach(i)});
  }
  /// Whether a pair gets speculative contacts (WorldSettings::speculative_contacts): every pair
  /// but a triangle mesh against a body other than a sphere or a half-space (the mesh path has
  /// no clipped manifold for surfaces apart; against a half-space every vertex is tested).
  /// Which of an elastic pair's speculative points are solved: stages/speculative.hpp.
  [[nodiscard]] bool speculative(BodyIndex p, BodyIndex q) const {
    const BodyRecord<T>& a = store.records[p];
    const BodyRecord<T>& b = store.records[q];
    if (!settings.speculative_contacts) return false;
    return a.radius != T(0) || b.radius != T(0) || a.half_space || b.half_space || (!a.mesh && !b.mesh);
  }
  /// The narrow phase's margin for a pair. A body resting on a fixed one stays in contact
  /// through its speculative contacts, with or without exact impact times: were the pair left
  /// at the touching margin, a body lifted a few micrometres by the solve would fly the next
  /// step, strike by its exact impact time and be lifted again (a torus mesh on the ground kept
  /// that 4-step cycle and never slept).
  [[nodiscard]] T pair(BodyIndex p, BodyIndex q) const {
    if (!speculative(p, q)) return settings.broad_phase_margin;
    return std::max({settings.speculative_distance, settings.broad_phase_margin, reach(p) + reach(q)});
  }
};

/// A contact whose surfaces meet (within the touching margin), not a speculative one.
template <Scalar T>
[[nodiscard]] bool touching(const Contact<T>& c, const WorldSettings<T>& settings) {
  return c.depth > T(0) || c.separation <= settings.broad_phase_margin;
}

}  // namespace rigid::stages
