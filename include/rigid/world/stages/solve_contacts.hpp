#pragma once
/// @file
/// Stages 3, 4 and 6 of the step, the contact solve (the order of Guendelman, Bridson and
/// Fedkiw 2003, "Nonconvex rigid bodies with stacking": collisions, velocity update, contact;
/// the contact step as Catto's sequential impulses, response/contact_solver.hpp):
///   velocities()  the solver's view of every body; the constraints prepared and culled (a
///                 pair no body of which can respond, a speculative point the solve must not
///                 see: stages/speculative.hpp); manifolds and their friction; the collision
///                 pass with the velocities before this step's forces; the velocity update
///                 v* = v + h (g + F/m), w* = w + h I^-1 tau of the bodies in contact; warm
///                 start, the velocity iterations, shock propagation.
///   positions()   after the position update: the position projection (NGS, positions only:
///                 no energy added), then the corrected poses back into the states.
///
/// In:  the constraints (stages/build_constraints.hpp), the bodies' records and states.
/// Out: bodies() (solved velocities, then corrected poses), the constraints' impulses; every
///      body a kept constraint touches gets in_contact.

#include <cstdint>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/build_constraints.hpp"
#include "rigid/world/stages/contact_levels.hpp"
#include "rigid/world/stages/speculative.hpp"

namespace rigid::stages {

/// Stages 3, 4 and 6 (the file comment), with the solver's view of the bodies.
template <Scalar T>
class ContactSolve {
 public:
  /// Room for this many bodies.
  void reserve(std::size_t bodies) {
    bodies_.reserve(bodies);
    level_.reserve(bodies);
  }

  /// Stages 3 and 4 (the file comment).
  void velocities(BodyStore<T>& store, ContactCache<T>& cache, const WorldSettings<T>& settings, T h) {
    std::vector<ContactConstraint<T>>& constraints = cache.constraints();
    // The solver's bodies by index: the awake ones, and those the constraints reach (fixed,
    // kinematic, asleep: immovable). Other entries are left as they were and never read.
    if (bodies_.size() < store.size()) bodies_.resize(store.size()), level_.resize(store.size(), -1);
    for (const BodyIndex i : store.awake()) store.records[i].in_contact = false, bodies_[i] = solver_body(store, i);
    for (const auto& c : constraints)
      for (const BodyIndex i : {c.a, c.b})
        if (store.records[i].type != BodyType::dynamic || store.records[i].sleeping) bodies_[i] = solver_body(store, i);
    ContactSolver<T>::prepare(constraints, bodies_, settings.solver);
    // Contacts between two bodies that cannot respond (a body still asleep against the
    // ground) are kept for the diagnostics but not solved.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < constraints.size(); ++i) {
      auto& c = constraints[i];
      if (!(bodies_[c.a].dyn.inv_mass > T(0) || bodies_[c.b].dyn.inv_mass > T(0))) continue;
      if (!speculative_target(c, bodies_, store, settings, h)) continue;
      if (kept != i) constraints[kept] = c;
      ++kept;
      auto& ra = store.records[c.a];
      auto& rb = store.records[c.b];
      ra.in_contact = ra.type == BodyType::dynamic || ra.in_contact;
      rb.in_contact = rb.type == BodyType::dynamic || rb.in_contact;
    }
    constraints.resize(kept);
    ContactSolver<T>::find_manifolds(constraints, manifold_starts_);
    ContactSolver<T>::prepare_friction(constraints, bodies_, manifold_starts_);
    cache.anchor_friction(bodies_, manifold_starts_, settings, h);
    ContactSolver<T>::resolve_collisions(constraints, bodies_, settings.solver);
    // The velocity update of the bodies in contact (the others fly with the integrator).
    for (const BodyIndex i : store.awake()) {
      const BodyRecord<T>& b = store.records[i];
      if (!b.in_contact) continue;
      SolverBody<T>& sb = bodies_[i];
      sb.dyn.v += h * (settings.gravity + b.mass.inverse_mass() * b.force);
      if (b.torque != Vec3<T>::Zero()) sb.dyn.w += h * (sb.dyn.inv_inertia * b.torque);
    }
    if (settings.warm_starting) ContactSolver<T>::warm_start(constraints, bodies_);
    else for (auto& c : constraints) c.impulse_n = c.impulse_t1 = c.impulse_t2 = T(0);
    ContactSolver<T>::prepare_blocks(constraints, bodies_, manifold_starts_, block_inverses_);
    ContactSolver<T>::solve_velocities(constraints, bodies_, settings.solver.velocity_iterations, manifold_starts_,
                                       block_inverses_);
    shock_ = settings.solver.shock_iterations > 0 && !constraints.empty();
    if (shock_) {
      contact_levels(constraints, bodies_, level_scratch_, level_);
      ContactSolver<T>::shock_propagation(constraints, bodies_, level_, settings.solver.shock_iterations,
                                          manifold_starts_, order_scratch_, shock_blocks_);
    }
  }

  /// Stage 6 (the file comment); returns the deepest penetration left at the constraints (m).
  /// With shock propagation on, the positions get its level-by-level pass too (the levels and
  /// the sorted manifolds are those velocities() left).
  T positions(BodyStore<T>& store, std::vector<ContactConstraint<T>>& constraints, const WorldSettings<T>& settings) {
    const T after = ContactSolver<T>::solve_positions(constraints, bodies_, settings.solver, shock_ ? &level_ : nullptr,
                                                      shock_ ? &order_scratch_ : nullptr,
                                                      shock_ ? &manifold_starts_ : nullptr);
    for (const BodyIndex i : store.awake()) {
      if (!store.records[i].in_contact) continue;
      auto& s = store.states[i];
      s.L_world += bodies_[i].L_correction;
      s.x_world = bodies_[i].x;
      s.orientation = bodies_[i].R;
      orthonormalize(s.orientation);
    }
    return after;
  }

  /// Every body as the solver sees it (by index): the solved velocities after velocities(),
  /// the poses the position update sets and positions() corrects.
  [[nodiscard]] std::vector<SolverBody<T>>& bodies() { return bodies_; }

 private:
  // Body i as the solver sees it: a sleeping, fixed or kinematic body cannot respond (zero
  // inverse mass and inertia); a sleeping one is at rest.
  [[nodiscard]] static SolverBody<T> solver_body(const BodyStore<T>& store, std::size_t i) {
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
  std::vector<std::uint32_t> manifold_starts_, order_scratch_;
  std::vector<typename ContactSolver<T>::Mat4> block_inverses_, shock_blocks_;
  std::vector<int> level_;
  ContactLevelScratch level_scratch_;
  bool shock_ = false;
};

}  // namespace rigid::stages
