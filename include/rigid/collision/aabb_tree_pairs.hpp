#pragma once
/// @file
/// The AABB tree's incremental pair list (AabbTree::update_pairs, aabb_tree.hpp): the proxies
/// that moved are queried against the tree, shared out on an executor, and their pairs merged
/// into the sorted list in one pass. Apart from the tree's storage and queries because it is
/// the broad phase's own use of them, with its own order rules (the file comment of
/// aabb_tree.hpp, "Pairs").

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

#include "rigid/collision/aabb_tree.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/executor.hpp"

namespace rigid {

template <Scalar T>
inline const std::vector<CandidatePair>& AabbTree<T>::update_pairs(const ExecutorRef& ex) {
  if (moved_.empty()) {
    moved_pairs_.clear();
    return pairs_;
  }
  // The moved proxies' queries only read the tree: shared out on ex, each range's links
  // sorted in its task, then merged range by range (the order is a total one, so the list
  // is the same for any split of the work).
  const auto less = [](const Link& x, const Link& y) {
    return x.pair < y.pair || (x.pair == y.pair && (x.slot_a < y.slot_a || (x.slot_a == y.slot_a && x.slot_b < y.slot_b)));
  };
  const auto query = [&](std::vector<Link>& out, std::size_t first, std::size_t last) {
    for (std::size_t k = first; k < last; ++k) {
      const std::uint32_t s = moved_[k];
      const Proxy& p = proxies_[s];
      if (p.node == null) continue;  // removed: only its old pairs go
      visit(nodes_[p.node].box, p.filter, [&](std::uint32_t t) {
        const Proxy& q = proxies_[t];
        // A pair of two moved proxies is found from both: kept from the smaller slot.
        if (t == s || (q.moved && t < s) || q.body == p.body) return true;
        out.push_back(p.body < q.body ? Link{{p.body, q.body}, s, t} : Link{{q.body, p.body}, t, s});
        return true;
      });
    }
    std::sort(out.begin(), out.end(), less);
  };
  constexpr std::size_t grain = 64;
  const std::size_t ranges = detail::range_count(ex, moved_.size(), grain);
  found_.clear();
  if (ranges <= 1) {
    query(found_, 0, moved_.size());
  } else {
    if (found_parts_.size() < ranges) found_parts_.resize(ranges), merge_parts_.resize(ranges);
    detail::for_each_numbered_range(ex, moved_.size(), grain, [&](std::size_t k, std::size_t first, std::size_t last) {
      found_parts_[k].clear();
      query(found_parts_[k], first, last);
    });
    // Merged in rounds, the merges of a round side by side: part i takes part i + width.
    for (std::size_t width = 1; width < ranges; width *= 2) {
      const std::size_t merges = (ranges + 2 * width - 1) / (2 * width);
      detail::for_each_range(ex, merges, 1, [&](std::size_t first, std::size_t last) {
        for (std::size_t m = first; m < last; ++m) {
          const std::size_t i = 2 * width * m, j = i + width;
          if (j >= ranges) continue;
          merge_parts_[i].clear();
          std::merge(found_parts_[i].begin(), found_parts_[i].end(), found_parts_[j].begin(), found_parts_[j].end(),
                     std::back_inserter(merge_parts_[i]), less);
          found_parts_[i].swap(merge_parts_[i]);
        }
      });
    }
    found_.swap(found_parts_[0]);
  }
  // Merge: the old pairs without a moved proxy, and the new ones, both sorted.
  merged_pairs_.clear();
  merged_slots_.clear();
  moved_pairs_.clear();
  std::size_t i = 0, j = 0;
  const std::size_t old_count = pairs_.size(), new_count = found_.size();
  while (i < old_count || j < new_count) {
    if (i < old_count && (moved_flags_[pair_slots_[i][0]] || moved_flags_[pair_slots_[i][1]])) {
      ++i;
      continue;
    }
    if (j < new_count && (i == old_count || found_[j].pair < pairs_[i])) {
      merged_pairs_.push_back(found_[j].pair);
      merged_slots_.push_back({found_[j].slot_a, found_[j].slot_b});
      moved_pairs_.push_back(found_[j].pair);
      ++j;
    } else {
      merged_pairs_.push_back(pairs_[i]);
      merged_slots_.push_back(pair_slots_[i]);
      ++i;
    }
  }
  pairs_.swap(merged_pairs_);
  pair_slots_.swap(merged_slots_);
  for (const std::uint32_t s : moved_) proxies_[s].moved = moved_flags_[s] = false;
  moved_.clear();
  return pairs_;
}

}  // namespace rigid
