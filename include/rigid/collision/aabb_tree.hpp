#pragma once
/// @file
/// A dynamic bounding volume tree of fat axis-aligned boxes, the kind Box2D and Bullet keep for
/// their broad phase: one leaf per proxy (a body's box with its id and collision filter), every
/// internal node the exact union of its two children. Eigen only.
///
/// Fat boxes. A proxy's leaf holds its tight box grown by a margin on every side and, ahead of
/// the displacement given to move(), by `prediction` times that displacement. move() touches the
/// tree only when the tight box leaves the fat box (or the fat box has grown far larger than it
/// needs to be), so a pile of bodies that jiggle in place costs nothing to refit.
///
/// Balance. A new leaf goes next to the sibling that the surface-area heuristic prefers (the
/// area of the new parent, plus the growth it forces on every ancestor), found by descending
/// from the root; on the way back up every ancestor is refitted, and rotated when its
/// children's heights differ by more than `max_imbalance` (4), as an AVL tree does at 1. A
/// bounding volume tree has no order to keep, so a rotation takes the taller grandchild up and
/// sends the other down to join the shorter side, sinking it further while that side still
/// leans. The slack is the measured compromise: rotating at every difference of one (strict AVL)
/// spoils the heuristic's grouping (a 2 m box query among 10 000 random boxes took 3x longer, the
/// nodes' summed area tripled); no rotation at all lets sorted inserts build a list. With the
/// slack, a tree of height h has at least L(h) = L(h-1) + L(h-5) leaves, so h stays below
/// about 2.5 log2(n).
///
/// Pairs. update_pairs() keeps the sorted list of every pair of proxies whose fat boxes overlap
/// and whose filters accept each other: only the proxies inserted, re-inserted, re-filtered or
/// removed since the last call are queried against the tree, their old pairs dropped and their
/// new ones merged in, in one linear pass. The list is sorted by body id (a < b) with no
/// duplicate, so for a given set of fat boxes and filters it is the same whatever the tree's
/// shape, i.e. whatever the order of the operations that built it; the fat boxes themselves
/// depend on when each proxy was last re-inserted, so the list is a function of the sequence of
/// operations (the same sequence, the same list, on any machine). The order in which box and
/// ray queries call back depends on the tree's shape (deterministic for the same sequence).
///
/// Memory. Nodes live in one pool with a free list, proxies in a table with a free list; once
/// they (and the pair lists) have grown to a scene's size no operation allocates.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "rigid/collision/filter.hpp"
#include "rigid/error.hpp"
#include "rigid/world/broad_phase.hpp"  // Aabb and CandidatePair: the world's own box and pair
#include "rigid/world/executor.hpp"

namespace rigid {

/// A proxy's handle in an AabbTree: its slot, and the slot's generation when it was inserted.
struct ProxyId {
  /// The value of `index` in a handle that names no proxy.
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t index = none;   ///< the proxy's slot
  std::uint32_t generation = 0;  ///< bumped each time the slot's proxy is removed, so old handles are refused
  /// The same slot and generation.
  friend bool operator==(const ProxyId&, const ProxyId&) = default;
};

/// How fat an AabbTree makes its boxes.
template <Scalar T>
struct AabbTreeSettings {
  /// m added to every side of a tight box; a body that moves less than this stays in its leaf.
  T margin = T(0.05);
  /// The fat box reaches this many times move()'s displacement further ahead (0: no prediction).
  T prediction = T(2);
};

/// A dynamic AABB tree of fat boxes with pair finding, box queries and ray casts (see the file).
template <Scalar T>
class AabbTree {
 public:
  /// The box type (world frame, m).
  using Box = Aabb<T>;
  /// The most by which two siblings' heights may differ before a rotation (see the file).
  static constexpr int max_imbalance = 4;

  /// An empty tree; throws InvalidArgument unless margin and prediction are finite and >= 0.
  explicit AabbTree(AabbTreeSettings<T> settings = {}) : settings_(settings) {
    if (!(settings.margin >= T(0)) || !std::isfinite(settings.margin))
      throw InvalidArgument(detail::concat("AABB tree margin must be finite and >= 0, got ", settings.margin));
    if (!(settings.prediction >= T(0)) || !std::isfinite(settings.prediction))
      throw InvalidArgument(
          detail::concat("AABB tree prediction factor must be finite and >= 0, got ", settings.prediction));
  }

  /// Grows the pools for `proxies` proxies and the pair lists for `pairs` pairs, so that a scene
  /// of that size never allocates again.
  void reserve(std::size_t proxies, std::size_t pairs = 0) {
    proxies_.reserve(proxies);
    moved_flags_.reserve(proxies);
    free_proxies_.reserve(proxies);
    moved_.reserve(proxies);
    if (proxies > 0) grow_nodes(2 * proxies - 1);
    pairs_.reserve(pairs);
    pair_slots_.reserve(pairs);
    merged_pairs_.reserve(pairs);
    merged_slots_.reserve(pairs);
    moved_pairs_.reserve(pairs);
    found_.reserve(pairs);
  }

  /// Adds a proxy for body `body` with tight box `tight` (finite, lo <= hi) and its filter; it
  /// pairs at the next update_pairs(). Throws InvalidArgument for a bad box.
  ProxyId insert(const Box& tight, BodyIndex body, CollisionFilter filter = {}) {
    require_box(tight, "box inserted into the AABB tree");
    std::uint32_t slot;
    if (!free_proxies_.empty()) {
      slot = free_proxies_.back();
      free_proxies_.pop_back();
    } else {
      slot = static_cast<std::uint32_t>(proxies_.size());
      proxies_.emplace_back();
      moved_flags_.push_back(false);
    }
    const std::int32_t leaf = allocate_node();
    Node& n = nodes_[leaf];
    n.box = fatten(tight, Vec3<T>::Zero());
    n.child1 = n.child2 = null;
    n.height = 0;
    n.proxy = slot;
    n.groups = filter.group;
    n.masks = filter.mask;
    Proxy& p = proxies_[slot];
    p.node = leaf;
    p.body = body;
    p.filter = filter;
    insert_leaf(leaf);
    mark_moved(slot);
    ++size_;
    return ProxyId{slot, p.generation};
  }

  /// Removes proxy `id`; its pairs leave the list at the next update_pairs(). Throws
  /// InvalidArgument if `id` is not in the tree (removed already, or never inserted).
  void remove(ProxyId id) {
    const std::uint32_t slot = slot_of(id, "remove");
    Proxy& p = proxies_[slot];
    remove_leaf(p.node);
    free_node(p.node);
    p.node = null;
    ++p.generation;
    mark_moved(slot);
    free_proxies_.push_back(slot);
    --size_;
  }

  /// Gives proxy `id` its new tight box and the displacement (m, world) it moved by this step.
  /// Returns true if the leaf was re-inserted (the tight box left the fat box, or the fat box
  /// was more than 4 margins too large on a side); false leaves the tree and the pairs as they
  /// were. Throws InvalidArgument for a bad id, box or displacement.
  bool move(ProxyId id, const Box& tight, const Vec3<T>& displacement = Vec3<T>::Zero()) {
    const std::uint32_t slot = slot_of(id, "move");
    require_box(tight, "box given to AabbTree::move");
    if (!displacement.allFinite())
      throw InvalidArgument(detail::concat("displacement given to AabbTree::move is not finite: (",
                                           displacement.x(), ", ", displacement.y(), ", ", displacement.z(), ")"));
    const std::int32_t leaf = proxies_[slot].node;
    const Box fat = fatten(tight, displacement);
    const Box& old = nodes_[leaf].box;
    // A box left far larger by a fast move is shrunk back, or it would collect pairs for ever.
    const T slack = T(4) * settings_.margin;
    Box loose = fat;
    loose.lo.array() -= slack;
    loose.hi.array() += slack;
    if (contains(old, tight) && contains(loose, old)) return false;
    remove_leaf(leaf);
    nodes_[leaf].box = fat;
    insert_leaf(leaf);
    mark_moved(slot);
    return true;
  }

  /// Changes proxy `id`'s filter; its pairs are found again at the next update_pairs().
  void set_filter(ProxyId id, CollisionFilter filter) {
    const std::uint32_t slot = slot_of(id, "set_filter");
    Proxy& p = proxies_[slot];
    p.filter = filter;
    nodes_[p.node].groups = filter.group;
    nodes_[p.node].masks = filter.mask;
    fix_upwards(nodes_[p.node].parent);
    mark_moved(slot);
  }

  /// Proxy `id` is in the tree (a removed proxy's id is not, even once its slot is reused).
  [[nodiscard]] bool contains(ProxyId id) const {
    return id.index < proxies_.size() && proxies_[id.index].node != null &&
           proxies_[id.index].generation == id.generation;
  }
  /// The body proxy `id` stands for; throws InvalidArgument for an id not in the tree.
  [[nodiscard]] BodyIndex body(ProxyId id) const { return proxies_[slot_of(id, "body")].body; }
  /// Proxy `id`'s fat box (world, m); throws InvalidArgument for an id not in the tree.
  [[nodiscard]] const Box& fat_box(ProxyId id) const { return nodes_[proxies_[slot_of(id, "fat_box")].node].box; }
  /// Proxy `id`'s filter; throws InvalidArgument for an id not in the tree.
  [[nodiscard]] CollisionFilter filter(ProxyId id) const { return proxies_[slot_of(id, "filter")].filter; }
  /// The number of proxies.
  [[nodiscard]] std::size_t size() const { return size_; }
  /// The number of edges from the root to the deepest leaf (0 for one proxy or none).
  [[nodiscard]] int height() const { return root_ == null ? 0 : nodes_[root_].height; }
  /// The number of proxies inserted, re-inserted, re-filtered or removed since update_pairs().
  [[nodiscard]] std::size_t pending() const { return moved_.size(); }
  /// The sum of the internal nodes' surface areas over the root's (m^2 / m^2): the tree's
  /// quality, lower is better.
  [[nodiscard]] T area_ratio() const {
    if (root_ == null || nodes_[root_].leaf()) return T(0);
    T sum = T(0);
    for (const Node& n : nodes_)
      if (n.height > 0) sum += area(n.box);
    return sum / area(nodes_[root_].box);
  }
  /// The settings the tree was made with.
  [[nodiscard]] const AabbTreeSettings<T>& settings() const { return settings_; }

  /// Brings the pair list up to date (see the file) and returns it: every pair of bodies whose
  /// fat boxes overlap (touching counts) and whose filters accept each other, sorted, a < b, no
  /// duplicate. Each body is expected to have one proxy (two proxies of one body never pair).
  const std::vector<CandidatePair>& update_pairs(const ExecutorRef& ex = {}) {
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
  /// The pair list as the last update_pairs() left it.
  [[nodiscard]] const std::vector<CandidatePair>& pairs() const { return pairs_; }
  /// The pairs the last update_pairs() found by querying its moved proxies against the tree
  /// (each has at least one proxy inserted, re-inserted or re-filtered since the call before),
  /// sorted, no duplicate: what a cache of persistent contacts would add.
  [[nodiscard]] const std::vector<CandidatePair>& moved_pairs() const { return moved_pairs_; }

  /// Calls f(ProxyId, BodyIndex) for every proxy whose fat box overlaps `box` (touching counts)
  /// and whose filter and `filter` accept each other; f returns void, or bool (false stops).
  template <typename F>
  void query(const Box& box, F&& f, CollisionFilter filter = CollisionFilter::everything()) const {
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

  /// Casts the segment from + s (to - from), s in [0, max_fraction] (world, m), through the fat
  /// boxes nearest first, calling f(ProxyId, BodyIndex, s_enter) for each proxy whose fat box it
  /// enters at s_enter <= the current maximum and whose filter and `filter` accept each other.
  /// f returns the new maximum: its hit's fraction to clip the ray (a closest-hit query then
  /// skips everything behind it), +infinity to go on as before, 0 to stop (any hit).
  template <typename F>
  void ray_cast(const Vec3<T>& from, const Vec3<T>& to, F&& f, T max_fraction = T(1),
                CollisionFilter filter = CollisionFilter::everything()) const {
    if (!from.allFinite() || !to.allFinite())
      throw InvalidArgument(detail::concat("ray given to AabbTree::ray_cast is not finite: from (", from.x(), ", ",
                                           from.y(), ", ", from.z(), ") to (", to.x(), ", ", to.y(), ", ", to.z(), ")"));
    walk_segment(Ray(from, to, Vec3<T>::Zero()), std::forward<F>(f), max_fraction, filter);
  }

  /// Sweeps the box `moving` (world, m) along s displacement, s in [0, max_fraction], through
  /// the fat boxes nearest first, as ray_cast does a point: f(ProxyId, BodyIndex, s_enter) for
  /// each proxy whose fat box the moving box first touches at s_enter <= the current maximum and
  /// whose filter and `filter` accept each other, f returning the new maximum as for ray_cast.
  /// The candidates of a shape cast.
  template <typename F>
  void box_cast(const Box& moving, const Vec3<T>& displacement, F&& f, T max_fraction = T(1),
                CollisionFilter filter = CollisionFilter::everything()) const {
    require_box(moving, "box given to AabbTree::box_cast");
    if (!displacement.allFinite())
      throw InvalidArgument(detail::concat("box cast displacement must be finite, got (", displacement.x(), ", ",
                                           displacement.y(), ", ", displacement.z(), ")"));
    // The moving box touches a box where its centre enters that box grown by its half extents.
    const Vec3<T> centre = T(0.5) * (moving.lo + moving.hi), half = T(0.5) * (moving.hi - moving.lo);
    walk_segment(Ray(centre, centre + displacement, half), std::forward<F>(f), max_fraction, filter);
  }

 private:
  struct Ray;

  template <typename F>
  void walk_segment(const Ray& ray, F&& f, T max_fraction, CollisionFilter filter) const {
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

 public:
  /// Checks every invariant of the tree and throws LogicError naming the first that fails:
  /// parent and child links, leaf and proxy links, heights and their balance, each internal box
  /// the exact union of its children's, the filter unions, the node and proxy counts, the free
  /// lists, the pending list and the pair list's order. Costs O(n + pairs): for tests and debugging.
  void validate() const {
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

 private:
  static constexpr std::int32_t null = -1;

  struct Node {
    Box box{Vec3<T>::Zero(), Vec3<T>::Zero()};
    std::int32_t parent = null;  // the next free node while on the free list
    std::int32_t child1 = null;  // null: a leaf
    std::int32_t child2 = null;
    std::int32_t height = -1;    // 0 for a leaf, -1 while free
    std::uint32_t proxy = 0;     // a leaf's proxy slot
    std::uint32_t groups = 0;    // the union of the groups below: a filter that none accepts skips the subtree
    std::uint32_t masks = 0;     // the union of the masks below
    [[nodiscard]] bool leaf() const { return child1 == null; }
  };
  struct Proxy {
    std::int32_t node = null;  // null: a free slot
    std::uint32_t generation = 0;
    BodyIndex body = 0;
    CollisionFilter filter{};
    bool moved = false;  // in moved_
  };
  struct Link {
    CandidatePair pair;
    std::uint32_t slot_a, slot_b;  // the proxies of pair.a and pair.b
  };
  struct RayItem {
    std::int32_t node;
    T enter;
  };

  // A depth-first stack on the call's own stack: a balanced tree of 2^40 leaves fits in 64
  // entries; deeper than that spills into a vector (which only an unbalanced tree would need).
  template <typename Item>
  class Stack {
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
  struct Ray {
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

  static bool contains(const Box& outer, const Box& inner) {
    return (outer.lo.array() <= inner.lo.array()).all() && (inner.hi.array() <= outer.hi.array()).all();
  }
  static Box merge(const Box& a, const Box& b) { return {a.lo.cwiseMin(b.lo), a.hi.cwiseMax(b.hi)}; }
  // The surface area (m^2): the chance that a random ray or box meets a box grows with it.
  static T area(const Box& b) {
    const Vec3<T> d = b.hi - b.lo;
    return T(2) * (d.x() * d.y() + d.y() * d.z() + d.z() * d.x());
  }
  // Some leaf below n may accept filter (exact at a leaf, a necessary condition above).
  static bool accepted(const Node& n, CollisionFilter filter) {
    return (filter.mask & n.groups) != 0 && (n.masks & filter.group) != 0;
  }

  static void require_box(const Box& b, const char* what) {
    if (!b.lo.allFinite() || !b.hi.allFinite() || !(b.lo.array() <= b.hi.array()).all()) refuse_box(b, what);
  }
  [[noreturn]] RIGID_COLD static void refuse_box(const Box& b, const char* what) {
    throw InvalidArgument(detail::concat(what, " must be finite with lo <= hi, got lo (", b.lo.x(), ", ", b.lo.y(),
                                         ", ", b.lo.z(), ") hi (", b.hi.x(), ", ", b.hi.y(), ", ", b.hi.z(), ")"));
  }
  [[nodiscard]] std::uint32_t slot_of(ProxyId id, const char* what) const {
    if (!contains(id)) refuse_id(id, what);
    return id.index;
  }
  [[noreturn]] RIGID_COLD void refuse_id(ProxyId id, const char* what) const {
    if (id.index < proxies_.size() && proxies_[id.index].generation != id.generation)
      throw InvalidArgument(detail::concat("AabbTree::", what, ": proxy ", id.index, " of generation ", id.generation,
                                           " was removed (the slot is at generation ",
                                           proxies_[id.index].generation, ")"));
    throw InvalidArgument(detail::concat("AabbTree::", what, ": proxy ", id.index, " of generation ", id.generation,
                                         " is not in the tree"));
  }

  [[nodiscard]] Box fatten(const Box& tight, const Vec3<T>& displacement) const {
    Box fat{(tight.lo.array() - settings_.margin).matrix(), (tight.hi.array() + settings_.margin).matrix()};
    for (int k = 0; k < 3; ++k) {
      const T ahead = settings_.prediction * displacement[k];
      if (ahead < T(0)) fat.lo[k] += ahead;
      else fat.hi[k] += ahead;
    }
    return fat;
  }

  void mark_moved(std::uint32_t slot) {
    if (!proxies_[slot].moved) {
      proxies_[slot].moved = moved_flags_[slot] = true;
      moved_.push_back(slot);
    }
  }

  // Doubles the pool (or grows it to `at_least`), threading the new nodes onto the free list.
  void grow_nodes(std::size_t at_least) {
    const std::size_t old = nodes_.size();
    if (at_least <= old) return;
    nodes_.resize(at_least);
    for (std::size_t i = at_least; i-- > old;) {
      nodes_[i].parent = free_node_;
      free_node_ = static_cast<std::int32_t>(i);
    }
  }
  std::int32_t allocate_node() {
    if (free_node_ == null) grow_nodes(std::max<std::size_t>(16, 2 * nodes_.size()));
    const std::int32_t i = free_node_;
    Node& n = nodes_[i];
    free_node_ = n.parent;
    n.parent = n.child1 = n.child2 = null;
    n.height = 0;
    return i;
  }
  void free_node(std::int32_t i) {
    Node& n = nodes_[i];
    n.child1 = n.child2 = null;
    n.height = -1;
    n.parent = free_node_;
    free_node_ = i;
  }

  // Box, height and filter unions of an internal node from its children.
  void refit(std::int32_t i) {
    Node& n = nodes_[i];
    const Node& a = nodes_[n.child1];
    const Node& b = nodes_[n.child2];
    n.box = merge(a.box, b.box);
    n.height = 1 + std::max(a.height, b.height);
    n.groups = a.groups | b.groups;
    n.masks = a.masks | b.masks;
  }
  void replace_child(std::int32_t parent, std::int32_t old_child, std::int32_t new_child) {
    if (parent == null) root_ = new_child;
    else if (nodes_[parent].child1 == old_child) nodes_[parent].child1 = new_child;
    else nodes_[parent].child2 = new_child;
    nodes_[new_child].parent = parent;
  }
  // Rotates node a if its children's heights differ by more than max_imbalance; returns the node now at
  // a's place. The taller child t takes a's place; of t's children the taller stays with t and
  // the other goes to a (when they are equally tall, the one that makes a's box smaller).
  std::int32_t balance(std::int32_t a) {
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
  std::int32_t rotate(std::int32_t a, std::int32_t tall, std::int32_t other) {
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
  void fix_upwards(std::int32_t i) {
    while (i != null) {
      i = balance(i);
      refit(i);
      i = nodes_[i].parent;
    }
  }

  void insert_leaf(std::int32_t leaf) {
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

  void remove_leaf(std::int32_t leaf) {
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

  // Calls on_leaf(slot) for every leaf whose box overlaps box and whose filter accepts filter
  // both ways, until it returns false.
  template <typename F>
  void visit(const Box& box, CollisionFilter filter, F&& on_leaf) const {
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

  AabbTreeSettings<T> settings_;
  std::vector<Node> nodes_;
  std::int32_t root_ = null;
  std::int32_t free_node_ = null;
  std::vector<Proxy> proxies_;
  std::vector<std::uint32_t> free_proxies_;
  std::vector<std::uint32_t> moved_;
  std::vector<bool> moved_flags_;  // Proxy::moved again, packed: the merge reads it for every pair
  std::size_t size_ = 0;
  std::vector<CandidatePair> pairs_, merged_pairs_, moved_pairs_;
  std::vector<std::array<std::uint32_t, 2>> pair_slots_, merged_slots_;
  std::vector<Link> found_;
  std::vector<std::vector<Link>> found_parts_, merge_parts_;  // update_pairs' links, one list a task
};

}  // namespace rigid
