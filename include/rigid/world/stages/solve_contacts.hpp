#pragma once
/// @file
/// The contact batch of the step (stages/constraint_batch.hpp), stages 2-4 and 6 for contacts,
/// in the order of Guendelman, Bridson and Fedkiw 2003 ("Nonconvex rigid bodies with
/// stacking": collisions, velocity update, contact), the contact step as Catto's sequential
/// impulses (response/contact_solver.hpp):
///   prepare()          this step's constraints (stages/build_constraints.hpp, kept in cache())
///                      prepared and culled (a pair no body of which can respond, a speculative
///                      point the solve must not see: stages/speculative.hpp); manifolds and
///                      their friction; the collision pass with the velocities before this
///                      step's forces
///   warm_start(), solve_velocity()   the contact solve, one sweep a call
///   finish_velocity()  shock propagation
///   solve_position()   after the position update: the position projection (NGS, positions
///                      only: no energy added)
///   store()            the constraints become the cache the next step warm-starts from
///
/// In:  the contacts, the bodies' records and states. Out: the solver bodies' velocities and
///      poses, the constraints' impulses; every body a kept constraint touches gets in_contact.

#include <cstdint>
#include <vector>

#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/build_constraints.hpp"
#include "rigid/world/stages/constraint_batch.hpp"
#include "rigid/world/stages/contact_levels.hpp"
#include "rigid/world/stages/solver_bodies.hpp"
#include "rigid/world/stages/speculative.hpp"

namespace rigid::stages {

/// The contact batch (the file comment), with the warm-start cache it builds from.
template <Scalar T>
class ContactSolve {
 public:
  /// Room for this many bodies and contacts.
  void reserve(std::size_t bodies, std::size_t contacts) {
    level_.reserve(bodies);
    cache_.reserve(contacts);
  }

  /// The warm-start cache and this step's constraints (stages/build_constraints.hpp).
  [[nodiscard]] ContactCache<T>& cache() { return cache_; }
  /// The same, read-only.
  [[nodiscard]] const ContactCache<T>& cache() const { return cache_; }

  /// Culling, manifolds, friction and the collision pass (the file comment).
  void prepare(const StepContext<T>& step, SolverBodies<T>& solver) {
    BodyStore<T>& store = step.store;
    const WorldSettings<T>& settings = step.settings;
    std::vector<ContactConstraint<T>>& constraints = cache_.constraints();
    std::vector<SolverBody<T>>& bodies = solver.bodies();
    if (level_.size() < store.size()) level_.resize(store.size(), -1);
    for (const auto& c : constraints) solver.reach(store, c.a), solver.reach(store, c.b);
    ContactSolver<T>::prepare(constraints, bodies, settings.solver);
    // Contacts between two bodies that cannot respond (a body still asleep against the
    // ground) are kept for the diagnostics but not solved.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < constraints.size(); ++i) {
      auto& c = constraints[i];
      if (!(bodies[c.a].dyn.inv_mass > T(0) || bodies[c.b].dyn.inv_mass > T(0))) continue;
      if (!speculative_target(c, bodies, store, settings, step.h)) continue;
      if (kept != i) constraints[kept] = c;
      ++kept;
      auto& ra = store.records[c.a];
      auto& rb = store.records[c.b];
      ra.in_contact = ra.type == BodyType::dynamic || ra.in_contact;
      rb.in_contact = rb.type == BodyType::dynamic || rb.in_contact;
    }
    constraints.resize(kept);
    ContactSolver<T>::find_manifolds(constraints, manifold_starts_);
    ContactSolver<T>::prepare_friction(constraints, bodies, manifold_starts_);
    cache_.anchor_friction(bodies, manifold_starts_, settings, step.h);
    ContactSolver<T>::resolve_collisions(constraints, bodies, settings.solver);
    ContactSolver<T>::prepare_blocks(constraints, bodies, manifold_starts_, block_inverses_);
    warm_starting_ = settings.warm_starting;
    shock_iterations_ = settings.solver.shock_iterations;
  }

  /// Last step's impulses (or none, with warm starting off).
  void warm_start(SolverBodies<T>& solver) {
    if (warm_starting_) ContactSolver<T>::warm_start(cache_.constraints(), solver.bodies());
    else for (auto& c : cache_.constraints()) c.impulse_n = c.impulse_t1 = c.impulse_t2 = T(0);
  }

  /// One sweep of the contact solve.
  void solve_velocity(SolverBodies<T>& solver) {
    ContactSolver<T>::solve_velocities(cache_.constraints(), solver.bodies(), 1, manifold_starts_, block_inverses_);
  }

  /// Shock propagation, if on.
  void finish_velocity(const StepContext<T>&, SolverBodies<T>& solver) {
    std::vector<ContactConstraint<T>>& constraints = cache_.constraints();
    shock_ = shock_iterations_ > 0 && !constraints.empty();
    if (!shock_) return;
    contact_levels(constraints, solver.bodies(), level_scratch_, level_);
    ContactSolver<T>::shock_propagation(constraints, solver.bodies(), level_, shock_iterations_, manifold_starts_,
                                        order_scratch_, shock_blocks_);
  }

  /// The position projection; returns the deepest penetration left at the constraints (m).
  /// With shock propagation on, the positions get its level-by-level pass too (the levels and
  /// the sorted manifolds are those finish_velocity() left).
  T solve_position(const StepContext<T>& step, SolverBodies<T>& solver) {
    return ContactSolver<T>::solve_positions(cache_.constraints(), solver.bodies(), step.settings.solver,
                                             shock_ ? &level_ : nullptr, shock_ ? &order_scratch_ : nullptr,
                                             shock_ ? &manifold_starts_ : nullptr);
  }

  /// This step's constraints become the warm-start cache.
  void store(const StepContext<T>&, SolverBodies<T>&) { cache_.commit(); }

 private:
  ContactCache<T> cache_;
  std::vector<std::uint32_t> manifold_starts_, order_scratch_;
  std::vector<typename ContactSolver<T>::Mat4> block_inverses_, shock_blocks_;
  std::vector<int> level_;
  ContactLevelScratch level_scratch_;
  bool shock_ = false, warm_starting_ = true;
  int shock_iterations_ = 0;
};

static_assert(ConstraintBatch<ContactSolve<double>, double>);

}  // namespace rigid::stages
