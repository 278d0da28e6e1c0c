#pragma once
/// @file
/// The world's bodies: what each one is (BodyRecord: type, mass, shape, material, filter, the
/// loads applied for the next step, sleep state) and where it is (its State), kept in two
/// arrays indexed alike, and the sets the step runs over, so that its cost follows the bodies
/// that move, not the bodies there are:
///   awake        the awake dynamic bodies (ascending index): every per-body pass of the step
///   kinematic    every kinematic body (ascending): moved at its set velocity
///   half_spaces  every half-space (ascending): tested against the boxes of moving bodies
///   fixed_bounded  every fixed body with a bounded shape: the exact impact times' targets
///   islands      the sleeping islands: bodies joined by contacts that fell asleep together
///                and keep their island until woken (a sleeping body is in exactly one)
/// A sleeping body is in no per-step list: a world asleep costs nothing per step.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rigid/body/state.hpp"
#include "rigid/collision/aabb_tree.hpp"
#include "rigid/collision/filter.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/error.hpp"
#include "rigid/response/material.hpp"
#include "rigid/world/body.hpp"
#include "rigid/world/body_id.hpp"
#include "rigid/world/broad_phase.hpp"

namespace rigid {

/// An index into the world's sleeping islands.
using IslandIndex = std::uint32_t;
/// No island: the body is awake, fixed or kinematic.
inline constexpr IslandIndex no_island = std::numeric_limits<IslandIndex>::max();

/// One body as the world keeps it, apart from its state.
template <Scalar T>
struct BodyRecord {
  BodyType type = BodyType::dynamic;  ///< how it moves
  /// Unit mass properties for fixed and kinematic bodies: their state then stores the
  /// velocities as p = v and L = w, and contacts see them as infinitely heavy.
  MassProperties<T> mass = MassProperties<T>::from_principal(T(1), Vec3<T>::Ones());
  std::optional<Shape<T>> shape;  ///< body frame; none: the body never collides
  Material<T> material{};         ///< its surface
  bool half_space = false;        ///< an unbounded shape: tested against every box, never in the tree
  T radius = 0;                   ///< a sphere's radius, 0 for other shapes
  bool mesh = false;              ///< a triangle mesh (possibly non-convex), or a compound with one
  bool bullet = false;            ///< BodyDesc::bullet: swept every step
  T thickness = 0;                ///< the shape's inner radius (shapes.hpp; 0 for a mesh or no shape)
  T outer_radius = 0;             ///< the shape's bounding radius about the centre of mass (m)
  CollisionFilter filter{};       ///< groups and masks (BodyDesc::filter)
  ProxyId proxy{};                ///< its leaf in the broad phase (bounded shapes only)
  ///@{
  Vec3<T> force = Vec3<T>::Zero(), torque = Vec3<T>::Zero();  ///< loads for the next step (world, N and N m)
  ///@}
  bool sleeping = false;        ///< asleep: in island, in no per-step list
  T sleep_time = 0;             ///< s the body has been slower than the sleep speeds
  IslandIndex island = no_island;  ///< its sleeping island
  bool in_contact = false;      ///< scratch of the step: it has a contact the solver sees
  bool swept = false;           ///< scratch of the step: continuous collision sweeps it
};

/// The records and states of a world's bodies, body i at index i of both, and the sets of the
/// file comment.
template <Scalar T>
class BodyStore {
 public:
  using State = rigid::State<MatrixOrientation<T>>;  ///< x_world, R_wb, p_world, L_world

  std::vector<BodyRecord<T>> records;  ///< by index
  std::vector<State> states;           ///< by index

  /// Room for this many bodies.
  void reserve(std::size_t n) {
    records.reserve(n);
    states.reserve(n);
    generations_.reserve(n);
    alive_.reserve(n);
    awake_.reserve(n);
  }

  /// Adds a body (awake if dynamic) in the last freed slot, or a new one; returns its index.
  BodyIndex add(BodyRecord<T> record, const State& state) {
    BodyIndex i;
    if (!free_slots_.empty()) {
      i = free_slots_.back();
      free_slots_.pop_back();
      // Built in place, not assigned: GCC 12 at -O3 warns (falsely) that a shape variant's
      // index may be uninitialised in a move-assignment.
      std::destroy_at(&records[i]);
      std::construct_at(&records[i], std::move(record));
      states[i] = state;
      alive_[i] = true;
    } else {
      i = static_cast<BodyIndex>(records.size());
      records.push_back(std::move(record));
      states.push_back(state);
      generations_.push_back(0);
      alive_.push_back(true);
    }
    ++count_;
    const BodyRecord<T>& b = records[i];
    if (b.type == BodyType::dynamic) {
      if (!awake_.empty() && awake_.back() > i) awake_sorted_ = false;
      awake_.push_back(i);
    }
    if (b.type == BodyType::kinematic) insert_sorted(kinematic_, i);
    if (b.half_space) insert_sorted(half_spaces_, i);
    if (b.type == BodyType::fixed && b.shape && !b.half_space) insert_sorted(fixed_bounded_, i);
    return i;
  }

  /// Removes body i (awake, fixed or kinematic: a sleeping body's island is woken first by the
  /// caller); its slot's generation moves on, so its id is stale from now on.
  void remove(BodyIndex i) {
    RIGID_ASSERT(alive_[i] && !records[i].sleeping);
    erase_value(awake_, i);
    erase_value(kinematic_, i);
    erase_value(half_spaces_, i);
    erase_value(fixed_bounded_, i);
    records[i] = BodyRecord<T>{};
    alive_[i] = false;
    ++generations_[i];
    free_slots_.push_back(i);
    --count_;
    ++sleep_changes_;
  }

  /// Whether slot i holds a body.
  [[nodiscard]] bool alive(BodyIndex i) const { return i < alive_.size() && alive_[i]; }
  /// The id of the body in slot i (alive(i)).
  [[nodiscard]] BodyId id(BodyIndex i) const { return {i, generations_[i]}; }
  /// The number of bodies.
  [[nodiscard]] std::size_t count() const { return count_; }
  /// The slot of body `id`; throws InvalidArgument naming it if the world has no such body
  /// (never had it, or it was removed).
  [[nodiscard]] BodyIndex index(BodyId id) const {
    if (id.index >= records.size())
      throw InvalidArgument(detail::concat("unknown body id ", id, " (the world has ", count_, " bodies, in slots 0 to ",
                                           records.size(), ")"));
    if (!alive_[id.index] || generations_[id.index] != id.generation)
      throw InvalidArgument(detail::concat("body id ", id, " is stale: that body was removed",
                                           alive_[id.index] ? detail::concat("; its slot now holds body ", this->id(id.index))
                                                            : std::string()));
    return id.index;
  }

  /// The number of slots (bodies and freed slots): every index is below it.
  [[nodiscard]] std::size_t size() const { return records.size(); }
  /// Body i's pose: its centre of mass (world, m) and R_wb.
  [[nodiscard]] Pose<T> pose(BodyIndex i) const { return {states[i].x_world, states[i].orientation}; }
  /// Half-space body i's plane in the world frame (half_spaces()).
  [[nodiscard]] WorldPlane<T> plane(BodyIndex i) const {
    return world_plane(std::get<HalfSpace<T>>(*records[i].shape), pose(i));
  }
  /// Whether body i moves this step: an awake dynamic body, or a kinematic one with a velocity.
  [[nodiscard]] bool active(BodyIndex i) const {
    const BodyRecord<T>& b = records[i];
    if (b.type == BodyType::dynamic) return !b.sleeping;
    if (b.type == BodyType::kinematic) return states[i].p_world != Vec3<T>::Zero() || states[i].L_world != Vec3<T>::Zero();
    return false;
  }

  /// The awake dynamic bodies, ascending (sort_awake() after waking bodies).
  [[nodiscard]] const std::vector<BodyIndex>& awake() const { return awake_; }
  /// Every kinematic body, ascending.
  [[nodiscard]] const std::vector<BodyIndex>& kinematic() const { return kinematic_; }
  /// Every half-space, ascending.
  [[nodiscard]] const std::vector<BodyIndex>& half_spaces() const { return half_spaces_; }
  /// Every fixed body with a bounded shape, ascending.
  [[nodiscard]] const std::vector<BodyIndex>& fixed_bounded() const { return fixed_bounded_; }

  /// Wakes body i's whole island if it sleeps (an island wakes as a whole: a sleeping stack
  /// pushed at the top wakes entirely), else restarts i's time to sleep; appends the bodies
  /// woken to `woken` if given.
  void wake_island(BodyIndex i, std::vector<BodyIndex>* woken = nullptr) {
    if (!records[i].sleeping) {
      records[i].sleep_time = T(0);
      return;
    }
    scratch_.assign(islands_[records[i].island].begin(), islands_[records[i].island].end());
    for (const BodyIndex j : scratch_) {
      wake_body(j);
      if (woken) woken->push_back(j);
    }
  }

  /// Puts the awake bodies `bodies` (ascending) to sleep as one island, with the bodies of
  /// every sleeping island `merged` (they touched): momenta zeroed, out of the awake list.
  void fall_asleep(const std::vector<BodyIndex>& bodies, const std::vector<IslandIndex>& merged) {
    const IslandIndex k = new_island();
    std::vector<BodyIndex>& members = islands_[k];
    for (const BodyIndex i : bodies) {
      BodyRecord<T>& b = records[i];
      RIGID_ASSERT(b.type == BodyType::dynamic && !b.sleeping);
      b.sleeping = true;
      b.island = k;
      states[i].p_world.setZero();
      states[i].L_world.setZero();
      members.push_back(i);
    }
    for (const IslandIndex m : merged) {
      for (const BodyIndex i : islands_[m]) records[i].island = k, members.push_back(i);
      islands_[m].clear();
      free_islands_.push_back(m);
    }
    std::sort(members.begin(), members.end());
    leaving_ += bodies.size();
    ++sleep_changes_;
  }

  /// Drops the bodies that fell asleep from the awake list (after the fall_asleep calls of a
  /// step), and sorts it if bodies were woken.
  void sort_awake() {
    if (leaving_ > 0) {
      awake_.erase(std::remove_if(awake_.begin(), awake_.end(), [&](BodyIndex i) { return records[i].sleeping; }),
                   awake_.end());
      leaving_ = 0;
    }
    if (!awake_sorted_) std::sort(awake_.begin(), awake_.end()), awake_sorted_ = true;
  }

  /// From here to end_wake_log() the bodies wake_island() wakes are logged, so that
  /// undo_wakes() can put them back to sleep as they were (a failed step).
  void begin_wake_log() {
    wake_log_.clear();
    logging_ = true;
  }
  /// Stops logging wakes.
  void end_wake_log() { logging_ = false; }
  /// Puts every body woken since begin_wake_log() back to sleep in its island, with the state
  /// and sleep time it had, latest first; then stops logging.
  void undo_wakes() {
    for (auto e = wake_log_.rbegin(); e != wake_log_.rend(); ++e) {
      BodyRecord<T>& b = records[e->body];
      std::vector<BodyIndex>& members = islands_[e->island];
      if (members.empty()) free_islands_.erase(std::find(free_islands_.begin(), free_islands_.end(), e->island));
      members.insert(std::lower_bound(members.begin(), members.end(), e->body), e->body);
      b.sleeping = true;
      b.island = e->island;
      b.sleep_time = e->sleep_time;
      states[e->body] = e->state;
      awake_.erase(std::find(awake_.begin(), awake_.end(), e->body));
      ++sleep_changes_;
    }
    wake_log_.clear();
    logging_ = false;
  }

  /// Counts the changes of the sleeping set (a body woken or put to sleep): a figure kept
  /// over the sleeping bodies is stale when this has changed since.
  [[nodiscard]] std::uint64_t sleep_changes() const { return sleep_changes_; }

 private:
  /// Wakes sleeping body i alone (it leaves its island) and restarts its time to sleep; an
  /// awake body only restarts its time. The awake list is left unsorted: sort_awake(). Bodies wake by island (wake_island).
  void wake_body(BodyIndex i) {
    BodyRecord<T>& b = records[i];
    if (!b.sleeping) {
      b.sleep_time = T(0);
      return;
    }
    RIGID_ASSERT(b.island != no_island);
    if (logging_) wake_log_.push_back({i, b.island, b.sleep_time, states[i]});
    std::vector<BodyIndex>& members = islands_[b.island];
    members.erase(std::find(members.begin(), members.end(), i));
    if (members.empty()) free_islands_.push_back(b.island);
    b.sleep_time = T(0);
    b.sleeping = false;
    b.island = no_island;
    awake_.push_back(i);
    awake_sorted_ = false;
    ++sleep_changes_;
  }

  static void insert_sorted(std::vector<BodyIndex>& v, BodyIndex i) { v.insert(std::lower_bound(v.begin(), v.end(), i), i); }
  static void erase_value(std::vector<BodyIndex>& v, BodyIndex i) {
    const auto it = std::find(v.begin(), v.end(), i);
    if (it != v.end()) v.erase(it);
  }

  IslandIndex new_island() {
    if (!free_islands_.empty()) {
      const IslandIndex k = free_islands_.back();
      free_islands_.pop_back();
      return k;
    }
    islands_.emplace_back();
    return static_cast<IslandIndex>(islands_.size() - 1);
  }

  struct Wake {
    BodyIndex body;
    IslandIndex island;
    T sleep_time;
    State state;
  };
  std::vector<std::uint32_t> generations_;  // by slot
  std::vector<bool> alive_;                  // by slot
  std::vector<BodyIndex> free_slots_;
  std::size_t count_ = 0;
  std::vector<BodyIndex> awake_, kinematic_, half_spaces_, fixed_bounded_;
  std::vector<Wake> wake_log_;
  std::vector<BodyIndex> scratch_;
  bool logging_ = false;
  std::vector<std::vector<BodyIndex>> islands_;
  std::vector<IslandIndex> free_islands_;
  bool awake_sorted_ = true;
  std::size_t leaving_ = 0;
  std::uint64_t sleep_changes_ = 0;
};

}  // namespace rigid
