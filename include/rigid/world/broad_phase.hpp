#pragma once
/// @file
/// The world's broad phase: sweep and prune (Baraff 1992, "Dynamic simulation of non-penetrating
/// rigid bodies", §7; Cohen et al. 1995, I-COLLIDE) on one extent of world bounding boxes (the
/// axis along which their centres spread most, SweepAndPrune::pairs), then the other two
/// extents. Half-spaces (unbounded) are tested against each box by their support point instead.
/// Eigen only, deterministic: the sweep order is sorted by (min on that axis, id), and the pairs
/// come out sorted by (a, b), so the narrow phase and the solver see contacts in an order that
/// depends on the scene alone. All buffers are reused (no allocation per step once they have
/// grown).

#include <algorithm>
#include <cmath>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid {

/// An axis-aligned box in the world frame.
template <Scalar T>
struct Aabb {
  ///@{
  Vec3<T> lo, hi;  ///< the lowest and highest corner (world, m)
  ///@}
};

/// The world box of a bounded shape at a pose, grown by margin (m).
template <Scalar T>
[[nodiscard]] Aabb<T> world_aabb(const Shape<T>& shape, const Pose<T>& pose, T margin) {
  Vec3<T> half;
  Vec3<T> centre = pose.position;
  if (const auto* s = std::get_if<Sphere<T>>(&shape)) {
    half.setConstant(s->radius);
  } else if (const auto* b = std::get_if<Box<T>>(&shape)) {
    half = pose.rotation.cwiseAbs() * b->half_extents();
  } else {
    // Support points along +-e_k (in the body frame R^T e_k): exact for any convex shape.
    Vec3<T> hi, lo;
    for (int k = 0; k < 3; ++k) {
      const Vec3<T> d = pose.rotation.row(k).transpose();
      hi[k] = pose.rotation.row(k).dot(support(shape, d));
      lo[k] = pose.rotation.row(k).dot(support(shape, Vec3<T>(-d)));
    }
    centre += T(0.5) * (hi + lo);
    half = T(0.5) * (hi - lo);
  }
  half.array() += margin;
  return {centre - half, centre + half};
}

/// A pair of body ids whose boxes overlap.
struct CandidatePair {
  ///@{
  BodyIndex a, b;  ///< a < b
  ///@}
  /// Equal ids.
  friend bool operator==(const CandidatePair&, const CandidatePair&) = default;
  /// Ordered by a, then b.
  friend auto operator<=>(const CandidatePair&, const CandidatePair&) = default;
};

/// The world's broad phase (the file comment): the candidate pairs of a set of world boxes.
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

/// Whether two boxes overlap, faces touching included (closed intervals on every axis).
template <Scalar T>
[[nodiscard]] bool overlap(const Aabb<T>& x, const Aabb<T>& y) {
  return !((x.lo.array() > y.hi.array()).any() || (y.lo.array() > x.hi.array()).any());
}

/// Whether a box can touch the half-space {n.r <= offset} (world; offset in m), within the margin
/// already in the box: its lowest corner along n.
template <Scalar T>
[[nodiscard]] bool touches_half_space(const Aabb<T>& box, const Vec3<T>& n, T offset) {
  Vec3<T> corner;
  for (int k = 0; k < 3; ++k) corner[k] = n[k] >= T(0) ? box.lo[k] : box.hi[k];
  return n.dot(corner) <= offset;
}

}  // namespace rigid
