#pragma once
/// @file
/// The solver's view of the bodies over one step, shared by every constraint batch (contacts,
/// joints): velocities the impulses change and poses the position passes move.
///
///   begin()   every awake body from its state (inverse mass and world inverse inertia,
///             v = p / m, w = I^-1 L), in_contact cleared;
///   reach()   a body a constraint touches that is not awake (fixed, kinematic, asleep):
///             immovable (zero inverse mass and inertia), a sleeping one at rest;
///   kick()    the velocity update v* = v + s h (g + F/m), w* = w + s h I^-1 tau of the bodies
///             a constraint moves (in_contact; the others fly with the integrator), s = 1, or
///             as a batch set it for a body it integrates itself (set_kick(): the joints'
///             RATTLE islands, stages/solve_joints.hpp, take s = 0);
///   commit()  after the position passes, the poses of those bodies back into their states
///             (with the angular momentum the position pass moved).
///
/// In:  the body store. Out: bodies() by slot; entries of bodies no constraint reaches and
///      that are not awake are left as they were and never read.

#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/executor.hpp"
#include "rigid/world/settings.hpp"

namespace rigid::stages {

/// The file comment's solver bodies, by body slot.
template <Scalar T>
class SolverBodies {
 public:
  /// Room for this many bodies.
  void reserve(std::size_t bodies) {
    bodies_.reserve(bodies);
    kick_.reserve(bodies);
  }

  /// Every awake body, in_contact cleared (the file comment).
  void begin(BodyStore<T>& store, const ExecutorRef& ex = {}) {
    if (bodies_.size() < store.size()) bodies_.resize(store.size()), kick_.resize(store.size(), T(1));
    for_each_awake(store, ex, [&](BodyIndex i) { store.records[i].in_contact = false, bodies_[i] = make(store, i), kick_[i] = T(1); });
  }
  /// Body i, which a constraint touches, if it is not awake (the file comment).
  void reach(const BodyStore<T>& store, BodyIndex i) {
    if (store.records[i].type != BodyType::dynamic || store.records[i].sleeping) bodies_[i] = make(store, i);
  }
  /// The velocity update of the awake bodies in contact (the file comment).
  void kick(const BodyStore<T>& store, const WorldSettings<T>& settings, T h, const ExecutorRef& ex = {}) {
    for_each_awake(store, ex, [&](BodyIndex i) {
      const BodyRecord<T>& b = store.records[i];
      if (!b.in_contact) return;
      SolverBody<T>& sb = bodies_[i];
      const T hs = kick_[i] * h;
      sb.dyn.v += hs * (settings.gravity + b.mass.inverse_mass() * b.force);
      if (b.torque != Vec3<T>::Zero()) sb.dyn.w += hs * (sb.dyn.inv_inertia * b.torque);
    });
  }
  /// Body i (awake) gets the share s of the velocity update in kick() this step.
  void set_kick(BodyIndex i, T s) { kick_[i] = s; }
  /// The corrected poses of the awake bodies in contact into their states (the file comment).
  void commit(BodyStore<T>& store, const ExecutorRef& ex = {}) const {
    for_each_awake(store, ex, [&](BodyIndex i) {
      if (!store.records[i].in_contact) return;
      auto& s = store.states[i];
      s.L_world += bodies_[i].L_correction;
      s.x_world = bodies_[i].x;
      s.orientation = bodies_[i].R;
      orthonormalize(s.orientation);
    });
  }

  /// Every body as the solver sees it, by slot (the file comment).
  [[nodiscard]] std::vector<SolverBody<T>>& bodies() { return bodies_; }
  /// The same, read-only.
  [[nodiscard]] const std::vector<SolverBody<T>>& bodies() const { return bodies_; }

 private:
  // f(i) for every awake body, in ranges on ex (each call touches body i alone).
  template <typename F>
  static void for_each_awake(const BodyStore<T>& store, const ExecutorRef& ex, F&& f) {
    const std::vector<BodyIndex>& awake = store.awake();
    detail::for_each_range(ex, awake.size(), 512, [&](std::size_t first, std::size_t last) {
      for (std::size_t k = first; k < last; ++k) f(awake[k]);
    });
  }

  // Body i as the solver sees it: a sleeping, fixed or kinematic body cannot respond (zero
  // inverse mass and inertia); a sleeping one is at rest.
  [[nodiscard]] static SolverBody<T> make(const BodyStore<T>& store, std::size_t i) {
    const BodyRecord<T>& b = store.records[i];
    const auto& s = store.states[i];
    SolverBody<T> sb;
    sb.x = s.x_world;
    sb.R = s.orientation;
    sb.dyn.v = s.p_world * b.mass.inverse_mass();
    sb.dyn.w = rigid::angular_velocity(b.mass, s);
    if (b.type == BodyType::dynamic && !b.sleeping) {
      sb.dyn.inv_mass = b.mass.inverse_mass();
      // Isotropic bodies (spheres, cubes) skip the sandwich R I0^-1 R^T: it is I0^-1 itself.
      if (b.mass.isotropic())
        sb.dyn.inv_inertia = Mat3<T>::Identity() * b.mass.I_body_inverse()(0, 0);
      else
        sb.dyn.inv_inertia = s.orientation * b.mass.I_body_inverse() * s.orientation.transpose();
    }
    if (b.type == BodyType::dynamic && b.sleeping) sb.dyn.v.setZero(), sb.dyn.w.setZero();
    return sb;
  }

  std::vector<SolverBody<T>> bodies_;
  std::vector<T> kick_;  // by slot: the share of the velocity update kick() gives
};

}  // namespace rigid::stages
