#pragma once
/// @file
/// Stage 1a of the step, the broad phase: which pairs of bodies the narrow phase tests.
///
/// In:  the bodies' records and states and their sets (world/body_store.hpp), the margins.
/// Out: the pairs, sorted by (a, b), each at most once: the pairs whose boxes of this step
///      overlap (touching counts), one of which is dynamic and one moving (measure: every
///      pair), whose filters accept each other; each body's box (boxes()).
///
/// Owns the dynamic AABB tree (collision/aabb_tree.hpp) of every bounded body with a shape.
/// The tree holds fat boxes, so a body that moves a little keeps its leaf; only moving bodies
/// are refitted (awake and kinematic ones), fixed and sleeping bodies keep the box computed
/// when they last moved. The pairs come from one of two searches, which give the same set:
///   list   the tree's own incremental pair list (only re-inserted leaves are queried, the
///          rest merged in one linear pass), filtered to the pairs that matter this step:
///          linear in the number of fat pairs, the cheaper when most bodies move;
///   query  one tree query per moving body: O(m log n) for m moving bodies of n, the cheaper
///          when few move (a world mostly asleep costs what its awake part does; a world all
///          asleep, nothing). The tree's pair list then waits: its next update catches up.
/// Half-spaces (unbounded: an infinite box would poison the tree's surface-area heuristic)
/// are tested against the box of each moving body by their support point.

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <vector>

#include "rigid/collision/aabb_tree.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/executor.hpp"
#include "rigid/world/stages/margins.hpp"

namespace rigid::stages {

/// Stage 1a (the file comment): the AABB tree, each body's box, and the pairs.
template <Scalar T>
class PairFinder {
 public:
  /// Room for this many bodies and pairs.
  void reserve(std::size_t bodies, std::size_t pairs) {
    boxes_.reserve(bodies);
    moving_.reserve(bodies);
    tree_.reserve(bodies, pairs);
    pairs_.reserve(pairs);
    merged_.reserve(pairs);
  }

  /// Body i was just added with this record and state: its box and leaf (half-spaces: none).
  void add(BodyIndex i, BodyRecord<T>& b, const Pose<T>& pose, T margin) {
    if (boxes_.size() <= i) boxes_.resize(i + 1);
    if (b.shape && !b.half_space) {
      boxes_[i] = world_aabb(*b.shape, pose, margin);
      b.proxy = tree_.insert(boxes_[i], i, b.filter);
    }
  }

  /// A body with a bounded shape leaves the tree (remove_body).
  void remove(BodyRecord<T>& b) {
    tree_.remove(b.proxy);
    b.proxy = ProxyId{};
  }

  /// The pairs of the file comment (measure_only: every pair that can touch, sleeping included).
  /// The boxes, the tree's pair queries and the filtering of its pairs are shared out on ex
  /// (the tree's re-insertions stay on the calling thread); the pairs are the same for any.
  const std::vector<CandidatePair>& find(BodyStore<T>& store, const Margins<T>& margins, bool measure_only,
                                         const ExecutorRef& ex = {}) {
    // The bodies whose boxes are refitted: moving ones (kinematic ones every step, so that a
    // kinematic body stopped by hand gets its box of rest).
    moving_.clear();
    if (measure_only) {
      for (std::size_t i = 0; i < store.size(); ++i)
        if (store.alive(BodyIndex(i)) && store.records[i].type != BodyType::fixed) moving_.push_back(BodyIndex(i));
    } else {
      std::merge(store.awake().begin(), store.awake().end(), store.kinematic().begin(), store.kinematic().end(),
                 std::back_inserter(moving_));
    }
    detail::for_each_range(ex, moving_.size(), 256, [&](std::size_t first, std::size_t last) {
      for (std::size_t k = first; k < last; ++k) {
        const BodyIndex i = moving_[k];
        const BodyRecord<T>& b = store.records[i];
        if (b.shape && !b.half_space) boxes_[i] = world_aabb(*b.shape, store.pose(i), margins.box(i));
      }
    });
    for (const BodyIndex i : moving_) {
      const BodyRecord<T>& b = store.records[i];
      if (!b.shape || b.half_space) continue;
      tree_.move(b.proxy, boxes_[i], Vec3<T>(margins.h * b.mass.inverse_mass() * store.states[i].p_world));
    }
    auto keep = [&](BodyIndex p, BodyIndex q) {
      const bool dyn = store.records[p].type == BodyType::dynamic || store.records[q].type == BodyType::dynamic;
      return dyn && (measure_only || store.active(p) || store.active(q));
    };
    pairs_.clear();
    std::size_t from_sorted_list = 0;  // pairs_[..this] come sorted from the tree's pair list
    // Measured on a settling pile of 1 000 spheres: a query (a descent visiting the nodes its
    // box overlaps, tens in a pile) costs about what 64 fat pairs of the list search do.
    constexpr std::size_t query_cost = 64;
    if (!measure_only && moving_.size() * query_cost < tree_.pairs().size() + tree_.pending()) {
      for (const BodyIndex i : moving_) {
        const BodyRecord<T>& b = store.records[i];
        if (!b.shape || b.half_space || !store.active(i)) continue;
        tree_.query(
            boxes_[i],
            [&](ProxyId, BodyIndex j) {
              // A pair of two moving bodies is found from both: kept from the smaller index.
              if (j == i || (store.active(j) && j < i)) return;
              if (overlap(boxes_[i], boxes_[j]) && keep(i, j))
                pairs_.push_back(i < j ? CandidatePair{i, j} : CandidatePair{j, i});
            },
            b.filter);
      }
    } else {
      const std::vector<CandidatePair>& fat = tree_.update_pairs(ex);
      detail::gather(ex, fat.size(), 1024, parts_, pairs_, [&](std::vector<CandidatePair>& out, std::size_t first, std::size_t last) {
        for (std::size_t k = first; k < last; ++k)
          if (overlap(boxes_[fat[k].a], boxes_[fat[k].b]) && keep(fat[k].a, fat[k].b)) out.push_back(fat[k]);
      });
      from_sorted_list = pairs_.size();
    }
    for (const BodyIndex hs : store.half_spaces()) {
      const WorldPlane<T> plane = store.plane(hs);
      const auto test = [&](BodyIndex i) {
        const BodyRecord<T>& b = store.records[i];
        if (b.shape && !b.half_space && keep(i, hs) && filters_accept(b.filter, store.records[hs].filter) &&
            touches_half_space(boxes_[i], plane.normal, plane.offset))
          pairs_.push_back(i < hs ? CandidatePair{i, hs} : CandidatePair{hs, i});
      };
      // A half-space at rest pairs with moving bodies only; a moving one with every body.
      if (measure_only || store.active(hs)) {
        for (std::size_t i = 0; i < store.size(); ++i)
          if (store.alive(BodyIndex(i))) test(BodyIndex(i));
      } else {
        for (const BodyIndex i : moving_) test(i);
      }
    }
    // The tree's pair list is sorted and has no half-space: only the half-space pairs need
    // sorting, then one merge (a sort of every pair was 7 % of a 10 648-sphere pile's step).
    const auto sorted_end = pairs_.begin() + static_cast<std::ptrdiff_t>(from_sorted_list);
    std::sort(sorted_end, pairs_.end());
    if (from_sorted_list > 0 && sorted_end != pairs_.end()) {
      merged_.clear();
      std::merge(pairs_.begin(), sorted_end, sorted_end, pairs_.end(), std::back_inserter(merged_));
      pairs_.swap(merged_);
    }
    return pairs_;
  }

  /// The pairs of bodies woken within the step, woken[from..] (ascending; woken[..from] were
  /// handed in before), that find() did not see: those with a body neither moving at find()
  /// nor woken before. Their boxes stay those they fell asleep with, which find() used too.
  const std::vector<CandidatePair>& find_woken(const BodyStore<T>& store, const std::vector<BodyIndex>& woken,
                                               std::size_t from) {
    if (batch_.size() < store.size()) batch_.resize(store.size(), 0);
    ++batches_;
    for (std::size_t k = from; k < woken.size(); ++k) batch_[woken[k]] = batches_;
    // find() saw every pair with a body moving then: a body active now that was not woken.
    const auto seen_by_find = [&](BodyIndex j) { return batch_[j] == 0 && store.active(j); };
    more_.clear();
    for (std::size_t k = from; k < woken.size(); ++k) {
      const BodyIndex i = woken[k];
      const BodyRecord<T>& b = store.records[i];
      if (!b.shape || b.half_space) continue;
      tree_.query(
          boxes_[i],
          [&](ProxyId, BodyIndex j) {
            if (j == i || seen_by_find(j) || (batch_[j] != 0 && batch_[j] < batches_) ||
                (batch_[j] == batches_ && j < i))
              return;
            // i is dynamic and moves now: the pair is kept whatever j is.
            if (overlap(boxes_[i], boxes_[j])) more_.push_back(i < j ? CandidatePair{i, j} : CandidatePair{j, i});
          },
          b.filter);
      for (const BodyIndex hs : store.half_spaces()) {
        if (store.active(hs)) continue;  // find() tested it against every body
        const WorldPlane<T> plane = store.plane(hs);
        if (filters_accept(b.filter, store.records[hs].filter) &&
            touches_half_space(boxes_[i], plane.normal, plane.offset))
          more_.push_back(i < hs ? CandidatePair{i, hs} : CandidatePair{hs, i});
      }
    }
    std::sort(more_.begin(), more_.end());
    return more_;
  }

  /// Forgets the bodies find_woken() was given (the end of the step's stage 1).
  void end_woken(const std::vector<BodyIndex>& woken) {
    for (const BodyIndex i : woken) batch_[i] = 0;
    batches_ = 0;
  }

  /// Each body's box as last computed (world, m; the margin of the step it was computed in).
  [[nodiscard]] const std::vector<Aabb<T>>& boxes() const { return boxes_; }

  /// The tree of every bounded body with a shape: each leaf's fat box holds its body's shape at
  /// the body's current pose (cover() keeps it so between steps), which the scene queries
  /// (world/queries.hpp) rely on.
  [[nodiscard]] const AabbTree<T>& tree() const { return tree_; }

  /// Body i has moved since its box was computed (a step, set_pose): its leaf's fat box grows
  /// to hold its shape at its pose now, if it does not already, and with keep_step_box also
  /// boxes()[i], which find_woken() relies on the leaf holding. A leaf holds its body's box
  /// of the step's start until the next find() refits it, so without this a body that moved
  /// past its margin within the step would be missed by a query until then.
  void cover(const BodyStore<T>& store, BodyIndex i, bool keep_step_box) {
    const BodyRecord<T>& b = store.records[i];
    if (!b.shape || b.half_space) return;
    Aabb<T> now = world_aabb(*b.shape, store.pose(i), T(0));
    const auto& fat = tree_.fat_box(b.proxy);
    if ((fat.lo.array() <= now.lo.array()).all() && (now.hi.array() <= fat.hi.array()).all()) return;
    if (keep_step_box) {
      now.lo = now.lo.cwiseMin(boxes_[i].lo);
      now.hi = now.hi.cwiseMax(boxes_[i].hi);
    }
    tree_.move(b.proxy, now);
  }

 private:
  AabbTree<T> tree_;
  std::vector<Aabb<T>> boxes_;
  std::vector<BodyIndex> moving_;
  std::vector<CandidatePair> pairs_, more_, merged_;
  std::vector<std::vector<CandidatePair>> parts_;  // the filtered pairs, one list a task
  std::vector<std::uint32_t> batch_;  // by body: the find_woken() call that woke it (0: none)
  std::uint32_t batches_ = 0;
};

}  // namespace rigid::stages
