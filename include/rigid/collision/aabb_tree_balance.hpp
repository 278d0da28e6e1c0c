#pragma once
/// @file
/// Where a leaf of the AABB tree (aabb_tree.hpp) goes and how the tree stays balanced: the
/// surface-area heuristic's descent, the refit of every ancestor on the way back up, and the
/// rotations past `max_imbalance` (the file comment of aabb_tree.hpp says why that slack).
/// Members of AabbTree, defined here so that the tree's shape rules read apart from its
/// storage and its queries.

#include <algorithm>
#include <cstdint>
#include <utility>

#include "rigid/collision/aabb_tree.hpp"

namespace rigid {

// Box, height and filter unions of an internal node from its children.
template <Scalar T>
inline void AabbTree<T>::refit(std::int32_t i) {
  Node& n = nodes_[i];
  const Node& a = nodes_[n.child1];
  const Node& b = nodes_[n.child2];
  n.box = merge(a.box, b.box);
  n.height = 1 + std::max(a.height, b.height);
  n.groups = a.groups | b.groups;
  n.masks = a.masks | b.masks;
}

template <Scalar T>
inline void AabbTree<T>::replace_child(std::int32_t parent, std::int32_t old_child, std::int32_t new_child) {
  if (parent == null) root_ = new_child;
  else if (nodes_[parent].child1 == old_child) nodes_[parent].child1 = new_child;
  else nodes_[parent].child2 = new_child;
  nodes_[new_child].parent = parent;
}

// Rotates node a if its children's heights differ by more than max_imbalance; returns the node now at
// a's place. The taller child t takes a's place; of t's children the taller stays with t and
// the other goes to a (when they are equally tall, the one that makes a's box smaller).
template <Scalar T>
inline std::int32_t AabbTree<T>::balance(std::int32_t a) {
  const Node& na = nodes_[a];
  if (na.leaf()) return a;  // (a's own height may be stale here: only its children's count)
  const std::int32_t b = na.child1, c = na.child2;
  const int d = nodes_[c].height - nodes_[b].height;
  if (d >= -max_imbalance && d <= max_imbalance) return a;
  const std::int32_t t = d > 0 ? rotate(a, c, b) : rotate(a, b, c);
  // The surface-area heuristic may pair a leaf with a whole subtree, so a can still lean by
  // more than the slack: balancing it again sinks the short side until it fits, which leaves
  // t within the slack as well.
  balance(a);
  refit(t);
  return t;
}

template <Scalar T>
inline std::int32_t AabbTree<T>::rotate(std::int32_t a, std::int32_t tall, std::int32_t other) {
  const std::int32_t f = nodes_[tall].child1, g = nodes_[tall].child2;
  std::int32_t keep = f, give = g;
  const int hf = nodes_[f].height, hg = nodes_[g].height;
  if (hg > hf || (hg == hf && area(merge(nodes_[other].box, nodes_[f].box)) <
                                  area(merge(nodes_[other].box, nodes_[g].box))))
    std::swap(keep, give);
  replace_child(nodes_[a].parent, a, tall);
  nodes_[tall].child1 = a;
  nodes_[tall].child2 = keep;
  nodes_[a].parent = tall;
  nodes_[a].child1 = other;
  nodes_[a].child2 = give;
  nodes_[give].parent = a;
  refit(a);
  refit(tall);
  return tall;
}

template <Scalar T>
inline void AabbTree<T>::fix_upwards(std::int32_t i) {
  while (i != null) {
    i = balance(i);
    refit(i);
    i = nodes_[i].parent;
  }
}

template <Scalar T>
inline void AabbTree<T>::insert_leaf(std::int32_t leaf) {
  if (root_ == null) {
    root_ = leaf;
    nodes_[leaf].parent = null;
    return;
  }
  // Descend towards the sibling of least cost: making node i the sibling costs the new
  // parent's area, twice (two children now share it); going further down costs at least what
  // i's box must grow by, which every ancestor of the new leaf pays as well.
  const Box box = nodes_[leaf].box;
  std::int32_t i = root_;
  while (!nodes_[i].leaf()) {
    const Node& n = nodes_[i];
    const T joined = area(merge(n.box, box));
    const T here = T(2) * joined;
    const T inherited = T(2) * (joined - area(n.box));
    auto descend = [&](std::int32_t c) {
      const Node& nc = nodes_[c];
      const T grown = area(merge(nc.box, box));
      return (nc.leaf() ? grown : grown - area(nc.box)) + inherited;
    };
    const T cost1 = descend(n.child1), cost2 = descend(n.child2);
    if (here < cost1 && here < cost2) break;
    i = cost1 <= cost2 ? n.child1 : n.child2;
  }
  const std::int32_t sibling = i;
  const std::int32_t parent = allocate_node();  // may move the pool: no Node& held across it
  const std::int32_t grand = nodes_[sibling].parent;
  replace_child(grand, sibling, parent);
  nodes_[parent].child1 = sibling;
  nodes_[parent].child2 = leaf;
  nodes_[sibling].parent = parent;
  nodes_[leaf].parent = parent;
  fix_upwards(parent);
}

template <Scalar T>
inline void AabbTree<T>::remove_leaf(std::int32_t leaf) {
  if (leaf == root_) {
    root_ = null;
    return;
  }
  const std::int32_t parent = nodes_[leaf].parent;
  const std::int32_t grand = nodes_[parent].parent;
  const std::int32_t sibling = nodes_[parent].child1 == leaf ? nodes_[parent].child2 : nodes_[parent].child1;
  replace_child(grand, parent, sibling);
  free_node(parent);
  nodes_[leaf].parent = null;
  fix_upwards(grand);
}

}  // namespace rigid
