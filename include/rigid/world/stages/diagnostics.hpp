#pragma once
/// @file
/// Stage 9 of the step: what the step did (StepDiagnostics), from the bodies after it, its
/// contacts and constraints and its impacts.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/collision/contact.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/margins.hpp"

namespace rigid::stages {

/// Energies and momenta of the dynamic bodies, the awake count, the contacts that hold
/// something (touching, or speculative and loaded), the deepest penetration before and after.
/// O(awake bodies + contacts): a sleeping body is at rest (no kinetic energy, no momentum),
/// and its potential energy is summed again only when the sleeping set or gravity changed.
template <Scalar T>
class Diagnostics {
 public:
  /// The step's diagnostics, at world time `time`, with the deepest penetration the position
  /// projection left (m).
  [[nodiscard]] StepDiagnostics<T> operator()(const BodyStore<T>& store, const std::vector<Contact<T>>& contacts,
                                              const std::vector<ContactConstraint<T>>& constraints,
                                              const std::vector<Impact<T>>& impacts, const WorldSettings<T>& settings,
                                              T time, T penetration_after) {
    StepDiagnostics<T> d;
    d.time = time;
    if (store.sleep_changes() != changes_seen_ || settings.gravity != gravity_seen_) {
      sleeping_potential_ = T(0);
      for (std::size_t i = 0; i < store.size(); ++i)
        if (store.alive(BodyIndex(i)) && store.records[i].sleeping)
          sleeping_potential_ -= store.records[i].mass.mass() * settings.gravity.dot(store.states[i].x_world);
      changes_seen_ = store.sleep_changes();
      gravity_seen_ = settings.gravity;
    }
    d.potential_energy = sleeping_potential_;
    for (const BodyIndex i : store.awake()) {
      const BodyRecord<T>& b = store.records[i];
      const auto& s = store.states[i];
      d.kinetic_energy += rigid::kinetic_energy(b.mass, s);
      d.potential_energy -= b.mass.mass() * settings.gravity.dot(s.x_world);
      d.linear_momentum += s.p_world;
      d.angular_momentum += s.x_world.cross(s.p_world) + s.L_world;
    }
    d.awake_bodies = store.awake().size();
    for (const auto& c : contacts) {
      d.max_penetration = std::max(d.max_penetration, c.depth);
      d.touching_contacts += touching(c, settings);
    }
    std::size_t loaded = 0;
    for (const auto& c : constraints) {
      if (!(c.separation > settings.broad_phase_margin)) continue;
      ++d.speculative_contacts;
      loaded += c.impulse_n > T(0);
    }
    d.contact_count = d.touching_contacts + loaded;
    d.max_penetration_after = penetration_after;
    d.impacts = impacts.size();
    return d;
  }

 private:
  std::uint64_t changes_seen_ = ~std::uint64_t(0);
  Vec3<T> gravity_seen_ = Vec3<T>::Constant(std::numeric_limits<T>::quiet_NaN());
  T sleeping_potential_ = T(0);
};

}  // namespace rigid::stages
