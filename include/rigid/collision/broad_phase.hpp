#pragma once
/// @file
/// The broad phase: an incremental FCL DynamicAABBTreeCollisionManager over the bounded bodies,
/// and the (few) half-spaces tested against each body's box directly — an infinite box in the
/// tree would poison its surface-area heuristic with inf - inf.
///
/// A pair is a candidate only if it can matter:
///   - at least one of the two is dynamic (static-static, static-kinematic and
///     kinematic-kinematic pairs get no response, so they are never tested), and
///   - at least one of the two is awake and not static (sleeping-sleeping and
///     sleeping-static pairs are never tested; a body that wakes is tested again), and
///   - their collision filters accept each other: (a.group & b.mask) && (b.group & a.mask).
/// Boxes are FCL's world AABBs grown by the contact margin, so every pair the narrow phase
/// would report within the margin is a candidate.
///
/// update() refits only the bodies whose pose changed since the last query (the manager's
/// incremental update), then rebalances the tree as FCL sees fit.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rigid/collision/filter.hpp"
#include "rigid/collision/narrow_phase.hpp"

namespace rigid {

/// How a body moves, for pairing: dynamic bodies pair with anything, others only with dynamic ones.
enum class Motion : std::uint8_t { dynamic, kinematic, fixed };

/// A candidate pair of body ids, ordered.
struct BodyPair {
  BodyIndex a;  ///< the smaller id
  BodyIndex b;  ///< the larger id
  /// Equal ids.
  friend bool operator==(const BodyPair&, const BodyPair&) = default;
  /// Ordered by a, then b.
  friend auto operator<=>(const BodyPair&, const BodyPair&) = default;
};

/// What the broad phase knows of a body besides its geometry.
struct BroadPhaseBody {
  /// dynamic, kinematic or fixed.
  Motion motion = Motion::dynamic;
  /// A sleeping body pairs only with awake dynamic ones.
  bool sleeping = false;
  /// Its groups and mask.
  CollisionFilter filter{};
  /// Moving and awake.
  [[nodiscard]] bool active() const { return motion != Motion::fixed && !sleeping; }
};

/// The rule above, for any two bodies (also what a brute-force reference uses).
[[nodiscard]] inline bool may_collide(const BroadPhaseBody& x, const BroadPhaseBody& y) {
  return (x.motion == Motion::dynamic || y.motion == Motion::dynamic) && (x.active() || y.active()) &&
         x.filter.accepts(y.filter) && y.filter.accepts(x.filter);
}

/// An FCL dynamic AABB tree over the bodies: candidate pairs each step, then their contacts.
template <Scalar T>
class BroadPhase {
 public:
  /// margin (m): boxes are inflated by it, so pairs within it are found (speculative contacts).
  explicit BroadPhase(T margin = ContactOptions<T>{}.margin) : margin_(double(margin)) {
    if (!(margin >= T(0)) || !std::isfinite(margin))
      throw InvalidArgument(detail::concat("broad-phase margin must be finite and >= 0, got ", margin));
  }
  /// margin (m): boxes are inflated by it, so pairs within it are found (speculative contacts).
  BroadPhase(const BroadPhase&) = delete;
  BroadPhase& operator=(const BroadPhase&) = delete;

  /// Adds body id with its collider at pose (world); throws InvalidArgument if id is taken.
  void add(BodyIndex id, const Collider<T>& collider, const Pose<T>& pose, BroadPhaseBody props = {}) {
    if (slot_of_.count(id)) throw InvalidArgument(detail::concat("body ", id, " is already in the broad phase"));
    require_valid_pose(pose, "pose of a body added to the broad phase");
    const bool bounded = is_bounded(collider.shape());
    if (!bounded && props.motion == Motion::dynamic)
      throw InvalidArgument(detail::concat("body ", id, " is a half-space: it can only be static or kinematic"));
    std::uint32_t slot;
    if (!free_.empty()) slot = free_.back(), free_.pop_back();
    else slot = static_cast<std::uint32_t>(entries_.size()), entries_.emplace_back();
    Entry& e = entries_[slot];
    e = Entry{};
    e.id = id;
    e.props = props;
    e.collider = std::make_unique<Collider<T>>(collider);
    e.pose = pose;
    e.object = std::make_unique<Object>(collider.geometry(), detail::to_fcl(pose));
    e.object->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(slot)));
    e.object->refit(margin_);
    e.bounded = bounded;
    e.alive = true;
    slot_of_[id] = slot;
    if (bounded) manager_.registerObject(e.object.get());
    else unbounded_.push_back(slot);
    ++count_;
  }

  /// Removes body id.
  void remove(BodyIndex id) {
    const std::uint32_t slot = slot_at(id);
    Entry& e = entries_[slot];
    if (e.bounded) manager_.unregisterObject(e.object.get());
    else unbounded_.erase(std::find(unbounded_.begin(), unbounded_.end(), slot));
    dirty_.erase(std::remove(dirty_.begin(), dirty_.end(), slot), dirty_.end());
    e = Entry{};
    free_.push_back(slot);
    slot_of_.erase(id);
    --count_;
  }

  /// Moves body id to pose (world).
  void set_pose(BodyIndex id, const Pose<T>& pose) {
    require_valid_pose(pose, "pose given to the broad phase");
    const std::uint32_t slot = slot_at(id);
    Entry& e = entries_[slot];
    e.pose = pose;
    e.object->setTransform(detail::to_fcl(pose));
    if (!e.dirty) e.dirty = true, dirty_.push_back(slot);
  }
  /// Marks body id asleep or awake.
  void set_sleeping(BodyIndex id, bool sleeping) { entries_[slot_at(id)].props.sleeping = sleeping; }
  /// Changes how body id moves.
  void set_motion(BodyIndex id, Motion m) {
    Entry& e = entries_[slot_at(id)];
    if (!e.bounded && m == Motion::dynamic) throw InvalidArgument("a half-space cannot be dynamic");
    e.props.motion = m;
  }
  /// Changes body id's groups and mask.
  void set_filter(BodyIndex id, CollisionFilter f) { entries_[slot_at(id)].props.filter = f; }

  /// The number of bodies.
  [[nodiscard]] std::size_t size() const { return count_; }
  /// Body id is in the broad phase.
  [[nodiscard]] bool contains(BodyIndex id) const { return slot_of_.count(id) != 0; }
  /// Body id's motion, sleeping flag and filter.
  [[nodiscard]] const BroadPhaseBody& properties(BodyIndex id) const { return entries_[slot_at(id)].props; }
  /// Body id's pose (world).
  [[nodiscard]] const Pose<T>& pose(BodyIndex id) const { return entries_[slot_at(id)].pose; }
  /// Body id's collider.
  [[nodiscard]] const Collider<T>& collider(BodyIndex id) const { return *entries_[slot_at(id)].collider; }

  /// Refits the boxes of the bodies moved since the last call.
  void update() {
    if (!dirty_.empty()) {
      thread_local std::vector<fcl::CollisionObjectd*> moved;
      moved.clear();
      for (const std::uint32_t slot : dirty_) {
        Entry& e = entries_[slot];
        e.object->refit(margin_);
        e.dirty = false;
        if (e.bounded) moved.push_back(e.object.get());
      }
      dirty_.clear();
      if (!moved.empty()) manager_.update(moved);
    }
    manager_.setup();
  }

  /// Candidate pairs, each once with a < b, sorted (so the order is deterministic). Replaces
  /// the contents of `out`.
  void candidate_pairs(std::vector<BodyPair>& out) {
    update();
    out.clear();
    Query q{this, &out};
    manager_.collide(&q, &BroadPhase::on_overlap);
    for (const std::uint32_t hs : unbounded_) {
      const Entry& h = entries_[hs];
      const auto& plane = std::get<HalfSpace<T>>(h.collider->shape());
      const Vec3<T> n = h.pose.rotation * plane.normal;
      const T level = n.dot(h.pose.position) + plane.offset;
      for (std::uint32_t s = 0; s < entries_.size(); ++s) {
        const Entry& e = entries_[s];
        if (!e.alive || s == hs || !may_collide(e.props, h.props)) continue;
        if (!e.bounded) continue;  // two half-spaces: never dynamic, never a pair
        // The box's lowest corner along -n: below the plane (plus margin) means overlap.
        const fcl::AABBd& box = e.object->getAABB();
        Vec3<T> corner;
        for (int k = 0; k < 3; ++k) corner[k] = T(n[k] >= T(0) ? box.min_[k] : box.max_[k]);
        if (n.dot(corner) - level <= T(margin_)) push_pair(out, e.id, h.id);
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  /// Broad phase then narrow phase: every contact of every candidate pair, appended to `out`
  /// (cleared first). Body A of each contact is the pair's smaller id.
  void contacts(std::vector<Contact<T>>& out, const ContactOptions<T>& options = {}) {
    candidate_pairs(pairs_);
    out.clear();
    for (const BodyPair& p : pairs_) {
      const Entry& a = entries_[slot_at(p.a)];
      const Entry& b = entries_[slot_at(p.b)];
      append_contacts(*a.collider, a.pose, a.id, *b.collider, b.pose, b.id, out, options);
    }
  }
  /// The candidate pairs of the last query, ordered.
  [[nodiscard]] const std::vector<BodyPair>& last_pairs() const { return pairs_; }

 private:
  /// FCL keeps the world box in a protected member; this lets the broad phase grow it by the
  /// contact margin after FCL has computed it.
  struct Object : fcl::CollisionObjectd {
    using fcl::CollisionObjectd::CollisionObjectd;
    void refit(double margin) {
      computeAABB();
      aabb.min_.array() -= margin;
      aabb.max_.array() += margin;
    }
  };
  struct Entry {
    BodyIndex id{};
    BroadPhaseBody props{};
    std::unique_ptr<Collider<T>> collider;
    Pose<T> pose{};
    std::unique_ptr<Object> object;
    bool bounded = true;
    bool alive = false;
    bool dirty = false;
  };
  struct Query {
    BroadPhase* self;
    std::vector<BodyPair>* out;
  };

  static void push_pair(std::vector<BodyPair>& out, BodyIndex x, BodyIndex y) {
    out.push_back(x < y ? BodyPair{x, y} : BodyPair{y, x});
  }

  static bool on_overlap(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* q = static_cast<Query*>(data);
    const auto s1 = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(o1->getUserData()));
    const auto s2 = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(o2->getUserData()));
    if (s1 == s2) return false;
    const Entry& e1 = q->self->entries_[s1];
    const Entry& e2 = q->self->entries_[s2];
    if (may_collide(e1.props, e2.props)) push_pair(*q->out, e1.id, e2.id);
    return false;  // false: keep going
  }

  [[nodiscard]] std::uint32_t slot_at(BodyIndex id) const {
    const auto it = slot_of_.find(id);
    if (it == slot_of_.end()) throw InvalidArgument(detail::concat("body ", id, " is not in the broad phase"));
    return it->second;
  }

  double margin_;
  fcl::DynamicAABBTreeCollisionManagerd manager_;
  std::vector<Entry> entries_;
  std::vector<std::uint32_t> free_;
  std::vector<std::uint32_t> unbounded_;
  std::vector<std::uint32_t> dirty_;
  std::unordered_map<BodyIndex, std::uint32_t> slot_of_;
  std::vector<BodyPair> pairs_;
  std::size_t count_ = 0;
};

}  // namespace rigid
