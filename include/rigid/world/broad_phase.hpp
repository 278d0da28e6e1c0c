#pragma once
// The world's broad phase: sweep and prune (Baraff 1992, "Dynamic simulation of non-penetrating
// rigid bodies", §7; Cohen et al. 1995, I-COLLIDE) on the x extent of world bounding boxes,
// then the y and z extents. Half-spaces (unbounded) are tested against each box by their
// support point instead. Eigen only, deterministic: the sweep order is sorted by (min x, id),
// and the pairs come out sorted by (a, b), so the narrow phase and the solver see contacts in
// an order that depends on the scene alone. All buffers are reused (no allocation per step
// once they have grown).

#include <algorithm>
#include <cmath>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid {

template <Scalar T>
struct Aabb {
  Vec3<T> lo, hi;
};

// The world box of a bounded shape at a pose, grown by margin.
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

struct CandidatePair {
  BodyId a, b;  // a < b
  friend bool operator==(const CandidatePair&, const CandidatePair&) = default;
  friend auto operator<=>(const CandidatePair&, const CandidatePair&) = default;
};

template <Scalar T>
class SweepAndPrune {
 public:
  void reserve(std::size_t n) {
    order_.reserve(n);
    pairs_.reserve(8 * n);
  }

  // boxes[i] for i in `bounded` (ids); keep(i, j) filters a pair that overlaps. Replaces `out`.
  template <typename Keep>
  void pairs(const std::vector<Aabb<T>>& boxes, const std::vector<BodyId>& bounded, Keep&& keep,
             std::vector<CandidatePair>& out) {
    order_.assign(bounded.begin(), bounded.end());
    std::sort(order_.begin(), order_.end(), [&](BodyId x, BodyId y) {
      const T ax = boxes[x].lo.x(), ay = boxes[y].lo.x();
      return ax < ay || (ax == ay && x < y);
    });
    out.clear();
    for (std::size_t i = 0; i < order_.size(); ++i) {
      const BodyId p = order_[i];
      const Aabb<T>& bp = boxes[p];
      for (std::size_t j = i + 1; j < order_.size(); ++j) {
        const BodyId q = order_[j];
        const Aabb<T>& bq = boxes[q];
        if (bq.lo.x() > bp.hi.x()) break;
        if (bq.lo.y() > bp.hi.y() || bp.lo.y() > bq.hi.y() || bq.lo.z() > bp.hi.z() || bp.lo.z() > bq.hi.z())
          continue;
        if (keep(p, q)) out.push_back(p < q ? CandidatePair{p, q} : CandidatePair{q, p});
      }
    }
  }

 private:
  std::vector<BodyId> order_;
  std::vector<CandidatePair> pairs_;
};

// Whether a box can touch the half-space {n.r <= offset} (world), within the margin already
// in the box: its lowest corner along n.
template <Scalar T>
[[nodiscard]] bool touches_half_space(const Aabb<T>& box, const Vec3<T>& n, T offset) {
  Vec3<T> corner;
  for (int k = 0; k < 3; ++k) corner[k] = n[k] >= T(0) ? box.lo[k] : box.hi[k];
  return n.dot(corner) <= offset;
}

}  // namespace rigid
