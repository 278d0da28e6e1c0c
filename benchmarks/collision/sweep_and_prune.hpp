#pragma once
// Sweep and prune on one axis (Baraff 1992; Cohen et al. 1995, I-COLLIDE): the world's broad
// phase before the dynamic AABB tree replaced it, kept here as the benchmark's baseline. The
// sweep runs along the axis on which the box centres spread most; pairs come out sorted.

#include <algorithm>
#include <vector>

#include "rigid/world/broad_phase.hpp"

namespace rigid::bench {

/// The candidate pairs of a set of world boxes (the file comment).
template <Scalar T>
class SweepAndPrune {
 public:
  /// Room for n boxes, so that pairs() does not allocate.
  void reserve(std::size_t n) { sweep_.reserve(n); }

  /// boxes[i] for i in `bounded` (ids); keep(i, j) filters a pair that overlaps. Replaces `out`.
  /// The sweep runs along the axis on which the box centres spread most (Bullet's and
  /// PhysX's choice): along x, a pile's columns would put a tenth of the bodies in every
  /// body's interval. The boxes are copied into one array in sweep order, so the inner loop
  /// reads memory in sequence.
  template <typename Keep>
  void pairs(const std::vector<Aabb<T>>& boxes, const std::vector<BodyIndex>& bounded, Keep&& keep,
             std::vector<CandidatePair>& out) {
    out.clear();
    if (bounded.empty()) return;
    Vec3<T> mean = Vec3<T>::Zero(), mean2 = Vec3<T>::Zero();
    for (const BodyIndex id : bounded) {
      const Vec3<T> c = boxes[id].lo + boxes[id].hi;
      mean += c;
      mean2 += c.cwiseProduct(c);
    }
    int axis = 0;
    (mean2 - mean.cwiseProduct(mean) / T(bounded.size())).maxCoeff(&axis);
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    sweep_.clear();
    for (const BodyIndex id : bounded) {
      const Aabb<T>& b = boxes[id];
      sweep_.push_back({b.lo[axis], b.hi[axis], b.lo[u], b.hi[u], b.lo[v], b.hi[v], id});
    }
    std::sort(sweep_.begin(), sweep_.end(),
              [](const Entry& x, const Entry& y) { return x.lo < y.lo || (x.lo == y.lo && x.id < y.id); });
    for (std::size_t i = 0; i < sweep_.size(); ++i) {
      const Entry& p = sweep_[i];
      for (std::size_t j = i + 1; j < sweep_.size(); ++j) {
        const Entry& q = sweep_[j];
        if (q.lo > p.hi) break;
        if (q.lo_u > p.hi_u || p.lo_u > q.hi_u || q.lo_v > p.hi_v || p.lo_v > q.hi_v) continue;
        if (keep(p.id, q.id)) out.push_back(p.id < q.id ? CandidatePair{p.id, q.id} : CandidatePair{q.id, p.id});
      }
    }
  }

 private:
  struct Entry {
    T lo, hi, lo_u, hi_u, lo_v, hi_v;  // the sweep axis, then the other two
    BodyIndex id;
  };
  std::vector<Entry> sweep_;
};

}  // namespace rigid::bench
