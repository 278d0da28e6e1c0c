#pragma once
/// @file
/// The world's bodies: what each one is (BodyRecord: type, mass, shape, material, filter, the
/// loads applied for the next step, sleep state) and where it is (its State), kept in two
/// arrays indexed alike so that the step's passes over states read memory in sequence.

#include <optional>
#include <vector>

#include "rigid/body/state.hpp"
#include "rigid/collision/aabb_tree.hpp"
#include "rigid/collision/filter.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/response/material.hpp"
#include "rigid/world/body.hpp"

namespace rigid {

/// One body as the world keeps it, apart from its state.
template <Scalar T>
struct BodyRecord {
  BodyType type = BodyType::dynamic;
  /// Unit mass properties for fixed and kinematic bodies: their state then stores the
  /// velocities as p = v and L = w, and contacts see them as infinitely heavy.
  MassProperties<T> mass = MassProperties<T>::from_principal(T(1), Vec3<T>::Ones());
  std::optional<Shape<T>> shape;  ///< body frame; none: the body never collides
  Material<T> material{};
  bool half_space = false;        ///< an unbounded shape: tested against every box, never in the tree
  T radius = 0;                   ///< a sphere's radius, 0 for other shapes
  bool mesh = false;              ///< a triangle mesh (possibly non-convex)
  CollisionFilter filter{};       ///< groups and masks (BodyDesc::filter)
  ProxyId proxy{};                ///< its leaf in the broad phase (bounded shapes only)
  ///@{
  Vec3<T> force = Vec3<T>::Zero(), torque = Vec3<T>::Zero();  ///< loads for the next step (world, N and N m)
  ///@}
  bool sleeping = false;
  T sleep_time = 0;         ///< s the body has been slower than the sleep speeds
  bool in_contact = false;  ///< scratch of the step: it has a contact the solver sees
};

/// The records and states of a world's bodies, body i at index i of both.
template <Scalar T>
struct BodyStore {
  using State = rigid::State<MatrixOrientation<T>>;  ///< x_world, R_wb, p_world, L_world

  std::vector<BodyRecord<T>> records;
  std::vector<State> states;

  [[nodiscard]] std::size_t size() const { return records.size(); }
  /// Body i's pose: its centre of mass (world, m) and R_wb.
  [[nodiscard]] Pose<T> pose(BodyId i) const { return {states[i].x_world, states[i].orientation}; }
  /// Whether body i moves this step: an awake dynamic body, or a kinematic one with a velocity.
  [[nodiscard]] bool active(BodyId i) const {
    const BodyRecord<T>& b = records[i];
    if (b.type == BodyType::dynamic) return !b.sleeping;
    if (b.type == BodyType::kinematic) return states[i].p_world != Vec3<T>::Zero() || states[i].L_world != Vec3<T>::Zero();
    return false;
  }
  /// Body i's velocity (world, m/s).
  [[nodiscard]] Vec3<T> velocity(BodyId i) const { return states[i].p_world * records[i].mass.inverse_mass(); }
};

}  // namespace rigid
