#pragma once
/// @file
/// The world's joints: JointId (slot and generation, stale after remove_joint, as BodyId) and
/// the store of every joint's model, bodies and last step's impulses (its warm start and its
/// reaction). Bodies are by slot; a joint to the static world has body b = static_world.

#include <algorithm>
#include <array>
#include <compare>
#include <cstdint>
#include <optional>
#include <ostream>
#include <utility>
#include <variant>
#include <vector>

#include "rigid/error.hpp"
#include "rigid/joints/ball.hpp"
#include "rigid/joints/distance.hpp"
#include "rigid/joints/fixed.hpp"
#include "rigid/joints/hinge.hpp"
#include "rigid/joints/slider.hpp"
#include "rigid/world/body_id.hpp"

namespace rigid {

/// A joint's handle in a World: its slot and the slot's generation (the file comment).
struct JointId {
  std::uint32_t index = 0xffffffffu;  ///< the joint's slot
  std::uint32_t generation = 0;       ///< the slot's generation when the joint was added
  /// Same slot and generation.
  friend bool operator==(JointId, JointId) = default;
  /// Ordered by slot, then generation.
  friend auto operator<=>(JointId, JointId) = default;
};

/// "joint index", with " (generation g)" for a slot reused g times.
inline std::ostream& operator<<(std::ostream& out, JointId id) {
  out << "joint " << id.index;
  if (id.generation != 0) out << " (generation " << id.generation << ")";
  return out;
}

/// Body b of a joint that holds to the static world.
inline constexpr BodyIndex static_world = 0xffffffffu;

/// The force and torque a joint applied to its body a over the last step, world frame: the
/// step's constraint impulses divided by h (N; N m about body a's anchor).
template <Scalar T>
struct JointReaction {
  Vec3<T> force = Vec3<T>::Zero();   ///< N
  Vec3<T> torque = Vec3<T>::Zero();  ///< N m, about body a's anchor
};

/// Every joint type's model, one alternative each.
template <Scalar T>
using JointModel = std::variant<BallModel<T>, HingeModel<T>, SliderModel<T>, FixedModel<T>, DistanceModel<T>>;

/// The most rows a joint makes.
inline constexpr int max_joint_rows = 8;

/// One joint as the world keeps it.
template <Scalar T>
struct JointRecord {
  JointModel<T> model;                    ///< its type and geometry
  BodyIndex a{};                          ///< body a's slot
  BodyIndex b{};                          ///< body b's slot (static_world for the world)
  bool collide = false;                   ///< whether a and b still collide
  std::array<T, max_joint_rows> impulse{};  ///< last step's accumulated impulse of each row (warm start)
  JointReaction<T> reaction{};            ///< over the last step it was solved in
};

/// The joints by slot, with generations and a free list (the file comment).
template <Scalar T>
class JointStore {
 public:
  /// Stores r and returns its id (the last freed slot first).
  JointId add(JointRecord<T> r) {
    std::uint32_t i;
    if (!free_.empty()) {
      i = free_.back();
      free_.pop_back();
      records_[i] = std::move(r);
    } else {
      i = static_cast<std::uint32_t>(records_.size());
      records_.push_back(std::move(r));
      generations_.push_back(0);
    }
    ++count_;
    pairs_dirty_ = true;
    return {i, generations_[i]};
  }
  /// Frees joint i's slot; its id is stale from now on.
  void remove(std::uint32_t i) {
    records_[i].reset();
    ++generations_[i];
    free_.push_back(i);
    --count_;
    pairs_dirty_ = true;
  }
  /// The slot of id; InvalidArgument for an id the world does not have or a stale one.
  [[nodiscard]] std::uint32_t index(JointId id) const {
    if (id.index >= records_.size())
      throw InvalidArgument(detail::concat(id, " does not exist (the world has ", records_.size(), " joint slots)"));
    if (generations_[id.index] != id.generation || !records_[id.index])
      throw InvalidArgument(detail::concat(id, " is stale: that joint was removed"));
    return id.index;
  }
  /// Whether slot i holds a joint.
  [[nodiscard]] bool alive(std::uint32_t i) const { return i < records_.size() && records_[i].has_value(); }
  /// The id of the joint in slot i.
  [[nodiscard]] JointId id(std::uint32_t i) const { return {i, generations_[i]}; }
  /// Joint i (alive).
  [[nodiscard]] JointRecord<T>& operator[](std::uint32_t i) { return *records_[i]; }
  /// The same, read-only.
  [[nodiscard]] const JointRecord<T>& operator[](std::uint32_t i) const { return *records_[i]; }
  /// Slots, alive or free.
  [[nodiscard]] std::size_t size() const { return records_.size(); }
  /// Joints in the world.
  [[nodiscard]] std::size_t count() const { return count_; }

  /// Whether a contact between bodies i and j is dropped: a joint without `collide` joins them.
  [[nodiscard]] bool ignores(BodyIndex i, BodyIndex j) {
    if (pairs_dirty_) rebuild_pairs();
    return std::binary_search(no_collide_.begin(), no_collide_.end(), std::pair<BodyIndex, BodyIndex>(std::minmax(i, j)));
  }
  /// Whether any joint drops its bodies' contacts.
  [[nodiscard]] bool ignores_any() {
    if (pairs_dirty_) rebuild_pairs();
    return !no_collide_.empty();
  }

 private:
  void rebuild_pairs() {
    no_collide_.clear();
    for (const auto& r : records_)
      if (r && !r->collide && r->b != static_world) no_collide_.emplace_back(std::minmax(r->a, r->b));
    std::sort(no_collide_.begin(), no_collide_.end());
    pairs_dirty_ = false;
  }

  std::vector<std::optional<JointRecord<T>>> records_;
  std::vector<std::uint32_t> generations_, free_;
  std::size_t count_ = 0;
  std::vector<std::pair<BodyIndex, BodyIndex>> no_collide_;
  bool pairs_dirty_ = false;
};

}  // namespace rigid
