#pragma once
/// @file
/// AabbTree::validate (aabb_tree.hpp): every invariant of the tree checked in O(n + pairs),
/// for tests and debugging. Apart from the tree because no step calls it, and it restates
/// every rule the other members keep.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rigid/collision/aabb_tree.hpp"
#include "rigid/error.hpp"

namespace rigid {

template <Scalar T>
inline void AabbTree<T>::validate() const {
  std::size_t leaves = 0, internal = 0;
  if (root_ == null) {
    RIGID_CHECK(size_ == 0, "AABB tree: no root but ", size_, " proxies");
  } else {
    RIGID_CHECK(nodes_[root_].parent == null, "AABB tree: the root ", root_, " has a parent");
    std::vector<std::int32_t> stack{root_};
    while (!stack.empty()) {
      const std::int32_t i = stack.back();
      stack.pop_back();
      RIGID_CHECK(i >= 0 && std::size_t(i) < nodes_.size(), "AABB tree: node index ", i, " out of the pool");
      const Node& n = nodes_[i];
      RIGID_CHECK(n.height >= 0, "AABB tree: node ", i, " is in the tree and on the free list");
      if (n.leaf()) {
        ++leaves;
        RIGID_CHECK(n.child2 == null && n.height == 0, "AABB tree: leaf ", i, " has a second child or a height");
        RIGID_CHECK(n.proxy < proxies_.size() && proxies_[n.proxy].node == i, "AABB tree: leaf ", i,
                    " and its proxy ", n.proxy, " do not point at each other");
        const Proxy& p = proxies_[n.proxy];
        RIGID_CHECK(n.groups == p.filter.group && n.masks == p.filter.mask, "AABB tree: leaf ", i,
                    " does not carry its proxy's filter");
        RIGID_CHECK((n.box.lo.array() <= n.box.hi.array()).all(), "AABB tree: leaf ", i, " has an inverted box");
        continue;
      }
      ++internal;
      RIGID_CHECK(n.child2 != null, "AABB tree: node ", i, " has one child");
      const Node& a = nodes_[n.child1];
      const Node& b = nodes_[n.child2];
      RIGID_CHECK(a.parent == i && b.parent == i, "AABB tree: a child of node ", i, " does not point back");
      RIGID_CHECK(n.height == 1 + std::max(a.height, b.height), "AABB tree: node ", i, " has height ", n.height,
                  ", its children ", a.height, " and ", b.height);
      RIGID_CHECK(std::abs(a.height - b.height) <= max_imbalance, "AABB tree: node ", i, " is out of balance (children ",
                  a.height, " and ", b.height, ")");
      RIGID_CHECK(contains(n.box, a.box) && contains(n.box, b.box), "AABB tree: node ", i,
                  "'s box does not contain its children's");
      const Box u = merge(a.box, b.box);
      RIGID_CHECK(u.lo == n.box.lo && u.hi == n.box.hi, "AABB tree: node ", i, "'s box is not its children's union");
      RIGID_CHECK(n.groups == (a.groups | b.groups) && n.masks == (a.masks | b.masks), "AABB tree: node ", i,
                  "'s filter unions are not its children's");
      stack.push_back(n.child1);
      stack.push_back(n.child2);
    }
    RIGID_CHECK(internal + 1 == leaves, "AABB tree: ", leaves, " leaves but ", internal, " internal nodes");
  }
  RIGID_CHECK(leaves == size_, "AABB tree: ", leaves, " leaves but ", size_, " proxies");
  std::size_t free_nodes = 0;
  for (std::int32_t i = free_node_; i != null; i = nodes_[i].parent) {
    RIGID_CHECK(nodes_[i].height == -1, "AABB tree: free node ", i, " is marked as in use");
    RIGID_CHECK(++free_nodes <= nodes_.size(), "AABB tree: the free node list has a cycle");
  }
  RIGID_CHECK(free_nodes + leaves + internal == nodes_.size(), "AABB tree: ", nodes_.size(), " nodes in the pool, ",
              free_nodes, " free, ", leaves + internal, " in the tree");
  std::size_t live = 0, moved = 0;
  for (const Proxy& p : proxies_) {
    live += p.node != null;
    moved += p.moved;
  }
  RIGID_CHECK(live == size_ && live + free_proxies_.size() == proxies_.size(), "AABB tree: ", live,
              " live proxies, ", free_proxies_.size(), " free slots, ", proxies_.size(), " slots");
  RIGID_CHECK(moved == moved_.size(), "AABB tree: ", moved, " proxies flagged as moved, ", moved_.size(), " pending");
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    RIGID_CHECK(pairs_[k].a < pairs_[k].b, "AABB tree: pair ", k, " is not ordered");
    RIGID_CHECK(k == 0 || pairs_[k - 1] < pairs_[k], "AABB tree: the pair list is not sorted at ", k);
  }
}

}  // namespace rigid
