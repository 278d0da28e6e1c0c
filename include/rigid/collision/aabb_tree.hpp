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
///
/// The class is declared here with its storage (the node pool, the proxy table) and the
/// operations that change it; the rest of its members are defined in headers of their own,
/// included at the end of this one: aabb_tree_balance.hpp (where a leaf goes, and the
/// rotations that keep the tree balanced), aabb_tree_pairs.hpp (the incremental pair list),
/// aabb_tree_queries.hpp (box queries, ray and box casts) and aabb_tree_validate.hpp (the
/// invariants, for tests). They are defined `inline`, as they were in the class, so that the
/// compiler weighs them for inlining as it did.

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
  const std::vector<CandidatePair>& update_pairs(const ExecutorRef& ex = {});
  /// The pair list as the last update_pairs() left it.
  [[nodiscard]] const std::vector<CandidatePair>& pairs() const { return pairs_; }
  /// The pairs the last update_pairs() found by querying its moved proxies against the tree
  /// (each has at least one proxy inserted, re-inserted or re-filtered since the call before),
  /// sorted, no duplicate: what a cache of persistent contacts would add.
  [[nodiscard]] const std::vector<CandidatePair>& moved_pairs() const { return moved_pairs_; }

  /// Calls f(ProxyId, BodyIndex) for every proxy whose fat box overlaps `box` (touching counts)
  /// and whose filter and `filter` accept each other; f returns void, or bool (false stops).
  template <typename F>
  void query(const Box& box, F&& f, CollisionFilter filter = CollisionFilter::everything()) const;

  /// Casts the segment from + s (to - from), s in [0, max_fraction] (world, m), through the fat
  /// boxes nearest first, calling f(ProxyId, BodyIndex, s_enter) for each proxy whose fat box it
  /// enters at s_enter <= the current maximum and whose filter and `filter` accept each other.
  /// f returns the new maximum: its hit's fraction to clip the ray (a closest-hit query then
  /// skips everything behind it), +infinity to go on as before, 0 to stop (any hit).
  template <typename F>
  void ray_cast(const Vec3<T>& from, const Vec3<T>& to, F&& f, T max_fraction = T(1),
                CollisionFilter filter = CollisionFilter::everything()) const;

  /// Sweeps the box `moving` (world, m) along s displacement, s in [0, max_fraction], through
  /// the fat boxes nearest first, as ray_cast does a point: f(ProxyId, BodyIndex, s_enter) for
  /// each proxy whose fat box the moving box first touches at s_enter <= the current maximum and
  /// whose filter and `filter` accept each other, f returning the new maximum as for ray_cast.
  /// The candidates of a shape cast.
  template <typename F>
  void box_cast(const Box& moving, const Vec3<T>& displacement, F&& f, T max_fraction = T(1),
                CollisionFilter filter = CollisionFilter::everything()) const;

 private:
  struct Ray;

  template <typename F>
  void walk_segment(const Ray& ray, F&& f, T max_fraction, CollisionFilter filter) const;

 public:
  /// Checks every invariant of the tree and throws LogicError naming the first that fails:
  /// parent and child links, leaf and proxy links, heights and their balance, each internal box
  /// the exact union of its children's, the filter unions, the node and proxy counts, the free
  /// lists, the pending list and the pair list's order. Costs O(n + pairs): for tests and debugging.
  void validate() const;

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

  // The depth-first stack the queries walk the tree with (aabb_tree_queries.hpp).
  template <typename Item>
  class Stack;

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

  // Where a leaf goes and how the tree stays balanced (aabb_tree_balance.hpp).
  void refit(std::int32_t i);
  void replace_child(std::int32_t parent, std::int32_t old_child, std::int32_t new_child);
  std::int32_t balance(std::int32_t a);
  std::int32_t rotate(std::int32_t a, std::int32_t tall, std::int32_t other);
  void fix_upwards(std::int32_t i);
  void insert_leaf(std::int32_t leaf);
  void remove_leaf(std::int32_t leaf);

  // Every leaf a box overlaps, for the queries and the pairs (aabb_tree_queries.hpp).
  template <typename F>
  void visit(const Box& box, CollisionFilter filter, F&& on_leaf) const;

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

#include "rigid/collision/aabb_tree_balance.hpp"
#include "rigid/collision/aabb_tree_pairs.hpp"
#include "rigid/collision/aabb_tree_queries.hpp"
#include "rigid/collision/aabb_tree_validate.hpp"
