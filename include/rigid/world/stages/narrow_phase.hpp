#pragma once
/// @file
/// Stage 1b of the step, the narrow phase: the contacts of the broad phase's pairs at the
/// positions x_n, and the sleeping bodies those contacts wake.
///
/// In:  the pairs (stages/find_pairs.hpp), the bodies' poses, the step's margins, the detector.
/// Out: the contacts, pair by pair in the pairs' order (normal from b towards a); bodies woken.

#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/stages/margins.hpp"

namespace rigid::stages {

/// The detector's contacts of every pair into `found` (cleared first). A plastic pair also
/// reports the far points of its touching features within the speculative distance.
template <Scalar T, typename D>
void detect_contacts(D& detector, const BodyStore<T>& store, const std::vector<CandidatePair>& pairs,
                     const Margins<T>& margins, std::vector<Contact<T>>& found) {
  found.clear();
  for (const auto& pr : pairs)
    detector.append(pr.a, store.pose(pr.a), pr.b, store.pose(pr.b), found, margins.pair(pr.a, pr.b),
                    margins.speculative(pr.a, pr.b) ? margins.settings.speculative_distance : T(0));
}

/// Wakes every sleeping dynamic body that a contact joins to an awake dynamic body that was
/// moving last step (sleep_time 0) or to a moving kinematic body (the awake list is left
/// unsorted: BodyStore::sort_awake).
template <Scalar T>
void wake_touched(BodyStore<T>& store, const std::vector<Contact<T>>& found) {
  for (const auto& c : found) {
    for (int side = 0; side < 2; ++side) {
      const BodyId s = side ? c.body_b : c.body_a, o = side ? c.body_a : c.body_b;
      const BodyRecord<T>& bs = store.records[s];
      const BodyRecord<T>& bo = store.records[o];
      if (bs.type == BodyType::dynamic && bs.sleeping &&
          ((bo.type == BodyType::dynamic && !bo.sleeping && bo.sleep_time == T(0)) ||
           (bo.type == BodyType::kinematic && store.active(o))))
        store.wake_body(s);
    }
  }
}

}  // namespace rigid::stages
