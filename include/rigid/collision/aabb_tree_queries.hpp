#pragma once
/// @file
/// The AABB tree's queries (aabb_tree.hpp): every proxy whose fat box overlaps a box, and the
/// proxies a segment or a moving box meets, nearest first, with the slab test and the
/// depth-first stack they walk the tree with. Members of AabbTree, defined here so that the
/// reading side of the tree is apart from the side that changes it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "rigid/collision/aabb_tree.hpp"
#include "rigid/collision/filter.hpp"
#include "rigid/error.hpp"

namespace rigid {

template <Scalar T>
template <typename F>
inline void AabbTree<T>::query(const Box& box, F&& f, CollisionFilter filter) const {
  require_box(box, "box given to AabbTree::query");
  visit(box, filter, [&](std::uint32_t slot) {
    const ProxyId id{slot, proxies_[slot].generation};
    if constexpr (std::is_void_v<std::invoke_result_t<F&, ProxyId, BodyIndex>>) {
      f(id, proxies_[slot].body);
      return true;
    } else {
      return static_cast<bool>(f(id, proxies_[slot].body));
    }
  });
}

template <Scalar T>
template <typename F>
inline void AabbTree<T>::ray_cast(const Vec3<T>& from, const Vec3<T>& to, F&& f, T max_fraction,
                                   CollisionFilter filter) const {
  if (!from.allFinite() || !to.allFinite())
    throw InvalidArgument(detail::concat("ray given to AabbTree::ray_cast is not finite: from (", from.x(), ", ",
                                         from.y(), ", ", from.z(), ") to (", to.x(), ", ", to.y(), ", ", to.z(), ")"));
  walk_segment(Ray(from, to, Vec3<T>::Zero()), std::forward<F>(f), max_fraction, filter);
}

template <Scalar T>
template <typename F>
inline void AabbTree<T>::box_cast(const Box& moving, const Vec3<T>& displacement, F&& f, T max_fraction,
                                   CollisionFilter filter) const {
  require_box(moving, "box given to AabbTree::box_cast");
  if (!displacement.allFinite())
    throw InvalidArgument(detail::concat("box cast displacement must be finite, got (", displacement.x(), ", ",
                                         displacement.y(), ", ", displacement.z(), ")"));
  // The moving box touches a box where its centre enters that box grown by its half extents.
  const Vec3<T> centre = T(0.5) * (moving.lo + moving.hi), half = T(0.5) * (moving.hi - moving.lo);
  walk_segment(Ray(centre, centre + displacement, half), std::forward<F>(f), max_fraction, filter);
}

// AabbTree's private helpers, defined out of the class: Doxygen cannot tell that a nested class
// defined here is private, and would ask for its documentation, so it skips them.
/// @cond
// A depth-first stack on the call's own stack: a balanced tree of 2^40 leaves fits in 64
// entries; deeper than that spills into a vector (which only an unbalanced tree would need).
template <Scalar T>
template <typename Item>
class AabbTree<T>::Stack {
 public:
  void push(const Item& x) {
    if (n_ < local_.size()) local_[n_++] = x;
    else spill_.push_back(x);
  }
  Item pop() {
    if (!spill_.empty()) {
      const Item x = spill_.back();
      spill_.pop_back();
      return x;
    }
    return local_[--n_];
  }
  [[nodiscard]] bool empty() const { return n_ == 0 && spill_.empty(); }

 private:
  std::array<Item, 64> local_{};
  std::size_t n_ = 0;
  std::vector<Item> spill_;
};

// The segment's slab test, with the reciprocal direction computed once per cast. An axis
// along which the segment does not move (or moves by less than 1/max of T) only constrains
// the start point.
template <Scalar T>
struct AabbTree<T>::Ray {
  Vec3<T> from, inverse;
  Vec3<T> grow;  // every box is met grown by this on each side (a box cast's half extents)
  std::array<bool, 3> flat{};
  bool any_flat = false;
  Ray(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& g) : from(a), grow(g) {
    for (int k = 0; k < 3; ++k) {
      inverse[k] = T(1) / (b[k] - a[k]);
      flat[k] = !std::isfinite(inverse[k]);
      any_flat = any_flat || flat[k];
    }
  }
  // Whether the segment meets box for s in [0, limit]; enter is the first such s. A segment
  // that moves along every axis (the usual case) takes the three slabs at once, without a
  // branch per axis: a tree walk tests about a hundred boxes, half of which it enters, so
  // branches on the slabs would be mispredicted half the time. Both paths compute the same
  // crossings, (lo - from) / (to - from) per axis, so they agree to the bit.
  bool enters(const Box& tight, T limit, T& enter) const {
    const Box box{tight.lo - grow, tight.hi + grow};
    if (!any_flat) {
      const auto a = ((box.lo - from).array() * inverse.array()).eval();
      const auto b = ((box.hi - from).array() * inverse.array()).eval();
      const T s0 = std::max(T(0), a.min(b).maxCoeff()), s1 = std::min(limit, a.max(b).minCoeff());
      enter = s0;
      return s0 <= s1;
    }
    T s0 = T(0), s1 = limit;
    for (int k = 0; k < 3; ++k) {
      if (flat[k]) {
        if (from[k] < box.lo[k] || from[k] > box.hi[k]) return false;
        continue;
      }
      T a = (box.lo[k] - from[k]) * inverse[k];
      T b = (box.hi[k] - from[k]) * inverse[k];
      if (a > b) std::swap(a, b);
      s0 = std::max(s0, a);
      s1 = std::min(s1, b);
      if (s0 > s1) return false;
    }
    enter = s0;
    return true;
  }
};
/// @endcond

template <Scalar T>
template <typename F>
inline void AabbTree<T>::walk_segment(const Ray& ray, F&& f, T max_fraction, CollisionFilter filter) const {
  if (!(max_fraction >= T(0)) || !std::isfinite(max_fraction))
    throw InvalidArgument(detail::concat("ray max fraction must be finite and >= 0, got ", max_fraction));
  if (root_ == null) return;
  T limit = max_fraction;
  Stack<RayItem> stack;
  T s0 = T(0);
  if (!accepted(nodes_[root_], filter) || !ray.enters(nodes_[root_].box, limit, s0)) return;
  stack.push({root_, s0});
  while (!stack.empty()) {
    const RayItem item = stack.pop();
    if (item.enter > limit) continue;  // clipped since it was pushed
    const Node& n = nodes_[item.node];
    if (n.leaf()) {
      const Proxy& p = proxies_[n.proxy];
      const T r = f(ProxyId{n.proxy, p.generation}, p.body, item.enter);
      if (r < limit) limit = r;
      if (!(limit > T(0))) return;
      continue;
    }
    T s1 = T(0), s2 = T(0);
    const bool in1 = accepted(nodes_[n.child1], filter) && ray.enters(nodes_[n.child1].box, limit, s1);
    const bool in2 = accepted(nodes_[n.child2], filter) && ray.enters(nodes_[n.child2].box, limit, s2);
    // The nearer child goes on top, so a closest hit clips the farther one before it is opened.
    if (in1 && in2) {
      if (s1 <= s2) {
        stack.push({n.child2, s2});
        stack.push({n.child1, s1});
      } else {
        stack.push({n.child1, s1});
        stack.push({n.child2, s2});
      }
    } else if (in1) {
      stack.push({n.child1, s1});
    } else if (in2) {
      stack.push({n.child2, s2});
    }
  }
}

// Calls on_leaf(slot) for every leaf whose box overlaps box and whose filter accepts filter
// both ways, until it returns false.
template <Scalar T>
template <typename F>
inline void AabbTree<T>::visit(const Box& box, CollisionFilter filter, F&& on_leaf) const {
  if (root_ == null) return;
  Stack<std::int32_t> stack;
  stack.push(root_);
  while (!stack.empty()) {
    const Node& n = nodes_[stack.pop()];
    if (!overlap(n.box, box) || !accepted(n, filter)) continue;
    if (n.leaf()) {
      if (!on_leaf(n.proxy)) return;
      continue;
    }
    stack.push(n.child2);
    stack.push(n.child1);
  }
}

}  // namespace rigid
