#pragma once
/// @file
/// Stage 1a of the step, the broad phase: which pairs of bodies the narrow phase tests.
///
/// In:  the bodies' records and states, the step's margins.
/// Out: pairs(), sorted by (a, b), each pair at most once; the boxes of this step (boxes()).
/// Owns the dynamic AABB tree (collision/aabb_tree.hpp) of every bounded body with a shape,
/// and the list of half-spaces, which are tested against each box by their support point (an
/// infinite box would poison the tree's surface-area heuristic).
///
/// Only bodies that move are refitted: fixed and sleeping bodies keep the box computed when
/// they last moved, and their leaf. The tree holds fat boxes (the tree's margin around each
/// body's box of the step), so a body that moves a little keeps its leaf and its pairs; the
/// pairs handed on are those whose boxes of THIS step overlap, so the narrow phase sees the
/// pairs exact boxes give whatever the tree's fattening. A pair is kept only if one of its
/// bodies is dynamic, one moves (measure: every pair), and their filters accept each other.

#include <algorithm>
#include <vector>

#include "rigid/collision/aabb_tree.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/stages/margins.hpp"

namespace rigid::stages {

template <Scalar T>
class PairFinder {
 public:
  /// Room for this many bodies and pairs.
  void reserve(std::size_t bodies, std::size_t pairs) {
    boxes_.reserve(bodies);
    bounded_.reserve(bodies);
    tree_.reserve(bodies, pairs);
    pairs_.reserve(pairs);
  }

  /// Body i was just added with this record and state: its box and leaf (half-spaces: none).
  void add(BodyId i, BodyRecord<T>& b, const Pose<T>& pose, T margin) {
    if (boxes_.size() <= i) boxes_.resize(i + 1);
    if (b.shape && !b.half_space) {
      boxes_[i] = world_aabb(*b.shape, pose, margin);
      b.proxy = tree_.insert(boxes_[i], i, b.filter);
    }
  }

  /// The pairs to test this step (measure_only: every pair that can touch, sleeping included).
  const std::vector<CandidatePair>& find(BodyStore<T>& store, const Margins<T>& margins, bool measure_only) {
    const std::size_t n = store.size();
    bounded_.clear();
    half_spaces_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const BodyRecord<T>& b = store.records[i];
      if (!b.shape) continue;
      const auto id = static_cast<BodyId>(i);
      if (b.half_space) {
        half_spaces_.push_back(id);
        continue;
      }
      if (b.type != BodyType::fixed && (!b.sleeping || measure_only)) {
        boxes_[i] = world_aabb(*b.shape, store.pose(id), margins.box(id));
        tree_.move(b.proxy, boxes_[i], Vec3<T>(margins.h * b.mass.inverse_mass() * store.states[i].p_world));
      }
      bounded_.push_back(id);
    }
    auto keep = [&](BodyId p, BodyId q) {
      const bool dyn = store.records[p].type == BodyType::dynamic || store.records[q].type == BodyType::dynamic;
      return dyn && (measure_only || store.active(p) || store.active(q));
    };
    const std::vector<CandidatePair>& fat_pairs = tree_.update_pairs();
    pairs_.clear();
    for (const CandidatePair& pr : fat_pairs)
      if (overlap(boxes_[pr.a], boxes_[pr.b]) && keep(pr.a, pr.b)) pairs_.push_back(pr);
    for (const BodyId hs : half_spaces_) {
      const Pose<T> ph = store.pose(hs);
      const auto& plane = std::get<HalfSpace<T>>(*store.records[hs].shape);
      const Vec3<T> nw = ph.rotation * plane.normal;
      const T off = plane.offset + nw.dot(ph.position);
      for (const BodyId i : bounded_)
        if (keep(i, hs) && filters_accept(store.records[i].filter, store.records[hs].filter) &&
            touches_half_space(boxes_[i], nw, off))
          pairs_.push_back(i < hs ? CandidatePair{i, hs} : CandidatePair{hs, i});
    }
    std::sort(pairs_.begin(), pairs_.end());
    return pairs_;
  }

  /// Every bounded body with a shape, in id order, as of the last find().
  [[nodiscard]] const std::vector<BodyId>& bounded() const { return bounded_; }
  /// Every half-space, in id order, as of the last find().
  [[nodiscard]] const std::vector<BodyId>& half_spaces() const { return half_spaces_; }
  /// Each body's box as last computed (world, m; the margin of the step it was computed in).
  [[nodiscard]] const std::vector<Aabb<T>>& boxes() const { return boxes_; }

 private:
  AabbTree<T> tree_;
  std::vector<Aabb<T>> boxes_;
  std::vector<BodyId> bounded_, half_spaces_;
  std::vector<CandidatePair> pairs_;
};

}  // namespace rigid::stages
