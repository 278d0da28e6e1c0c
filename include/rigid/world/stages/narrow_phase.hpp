#pragma once
/// @file
/// Stage 1b of the step, the narrow phase: the contacts of the broad phase's pairs at the
/// positions x_n, and the sleeping islands those contacts wake, with their own contacts.
///
/// In:  the pairs (stages/find_pairs.hpp), the bodies' poses, the step's margins, the detector,
///      the executor the pairs are shared out on (a detector that declares itself concurrent).
/// Out: the contacts, sorted by pair (normal from b towards a); the islands woken, awake.

#include <algorithm>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/executor.hpp"
#include "rigid/world/stages/find_pairs.hpp"
#include "rigid/world/stages/margins.hpp"

namespace rigid::stages {

/// True for a detector whose append() may run for different pairs at once (it declares
/// `static constexpr bool concurrent = true`); the narrow phase of any other runs serially.
template <typename D>
inline constexpr bool concurrent_detector = requires { requires D::concurrent; };

/// Buffers the narrow phase keeps between steps: one contact list a task.
template <Scalar T>
using ContactParts = std::vector<std::vector<Contact<T>>>;

/// Appends the detector's contacts of every pair to `found`, in pair order. A plastic pair
/// also reports the far points of its touching features within the speculative distance. A
/// concurrent detector's pairs are shared out on ex in ranges, each range's contacts gathered
/// in range order: the same list as one pass.
template <Scalar T, typename D>
void detect_contacts(D& detector, const BodyStore<T>& store, const std::vector<CandidatePair>& pairs,
                     const Margins<T>& margins, std::vector<Contact<T>>& found, const ExecutorRef& ex = {},
                     ContactParts<T>* parts = nullptr) {
  const auto detect = [&](std::vector<Contact<T>>& out, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const CandidatePair& pr = pairs[k];
      detector.append(pr.a, store.pose(pr.a), pr.b, store.pose(pr.b), out, margins.pair(pr.a, pr.b),
                      margins.speculative(pr.a, pr.b) ? margins.settings.speculative_distance : T(0));
    }
  };
  // A pair of spheres costs ~50 ns, a box pair some microseconds: 64 pairs a task at least.
  if (concurrent_detector<D> && parts != nullptr) detail::gather(ex, pairs.size(), 64, *parts, found, detect);
  else detect(found, 0, pairs.size());
}

/// Wakes the island of every sleeping dynamic body that a contact joins to an awake dynamic
/// body that was moving last step (sleep_time 0) or to a moving kinematic body; appends the
/// bodies woken to `woken` (the awake list is left unsorted: BodyStore::sort_awake).
template <Scalar T>
void wake_touched(BodyStore<T>& store, const std::vector<Contact<T>>& found, std::size_t first,
                  std::vector<BodyIndex>& woken) {
  for (std::size_t k = first; k < found.size(); ++k) {
    const Contact<T>& c = found[k];
    for (int side = 0; side < 2; ++side) {
      const BodyIndex s = side ? c.body_b : c.body_a, o = side ? c.body_a : c.body_b;
      const BodyRecord<T>& bs = store.records[s];
      const BodyRecord<T>& bo = store.records[o];
      if (bs.type == BodyType::dynamic && bs.sleeping &&
          ((bo.type == BodyType::dynamic && !bo.sleeping && bo.sleep_time == T(0)) ||
           (bo.type == BodyType::kinematic && store.active(o))))
        store.wake_island(s, &woken);
    }
  }
}

/// Stage 1 as a whole: the pairs, their contacts, and the islands those contacts wake, whose
/// own contacts (with each other, with fixed bodies) are found in the same step, so a woken
/// island is solved with its supports from its first awake step. `found` is sorted by pair.
/// pairs_found() is called once the broad phase is done (the step's stage clock).
template <Scalar T, typename D, typename PairsFound>
void find_contacts(D& detector, BodyStore<T>& store, PairFinder<T>& pairs, const Margins<T>& margins,
                   std::vector<Contact<T>>& found, std::vector<BodyIndex>& woken, const ExecutorRef& ex,
                   ContactParts<T>& parts, PairsFound&& pairs_found) {
  found.clear();
  const std::vector<CandidatePair>& candidates = pairs.find(store, margins, false, ex);
  pairs_found();
  detect_contacts(detector, store, candidates, margins, found, ex, &parts);
  woken.clear();
  wake_touched(store, found, 0, woken);
  // Woken islands touch fixed bodies and themselves, rarely another island: until none wakes.
  std::size_t done = 0;
  while (done < woken.size()) {
    std::sort(woken.begin() + static_cast<std::ptrdiff_t>(done), woken.end());
    const std::size_t first = found.size();
    const std::vector<CandidatePair>& more = pairs.find_woken(store, woken, done);
    done = woken.size();
    detect_contacts(detector, store, more, margins, found, ex, &parts);
    wake_touched(store, found, first, woken);
    std::inplace_merge(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(first), found.end(),
                       [](const Contact<T>& x, const Contact<T>& y) {
                         return x.body_a < y.body_a || (x.body_a == y.body_a && x.body_b < y.body_b);
                       });
  }
  pairs.end_woken(woken);
  store.sort_awake();
}

}  // namespace rigid::stages
