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
///                      step's forces; the rows the sweeps read (response/contact_rows.hpp)
///   warm_start(), solve_velocity()   the contact solve on the rows, one sweep a call
///   finish_velocity()  the rows' impulses back to the constraints; shock propagation
///   solve_position()   after the position update: the position projection (NGS, positions
///                      only: no energy added)
///   store()            the constraints become the cache the next step warm-starts from
///
/// Every pass goes manifold by manifold in the order of stages/solve_schedule.hpp: a large
/// solve colour by colour, each colour's manifolds shared out on the step's executor (each
/// manifold writes only its own rows and its own moving bodies: an immovable body it touches
/// is read through a copy; the passes read a copy of the constraints laid out in that order),
/// a small one in pair order on the calling thread. Which of the two depends on the contacts
/// alone, so the result is the same on any number of threads.
///
/// In:  the contacts, the bodies' records and states. Out: the solver bodies' velocities and
///      poses, the constraints' impulses; every body a kept constraint touches gets in_contact.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "rigid/math/counting_sort.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/build_constraints.hpp"
#include "rigid/world/stages/constraint_batch.hpp"
#include "rigid/world/stages/contact_levels.hpp"
#include "rigid/world/stages/solve_schedule.hpp"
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
    rows_.reserve(contacts);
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
    executor_ = &step.executor;
    bodies_ = &bodies;
    levels_known_ = false;
    if (level_.size() < store.size()) level_.resize(store.size(), -1);
    for (const auto& c : constraints) solver.reach(store, c.a), solver.reach(store, c.b);
    // Contacts between two bodies that cannot respond (a body still asleep against the
    // ground) are kept for the diagnostics but not solved.
    keep_.resize(constraints.size());
    detail::for_each_range(*executor_, constraints.size(), point_grain, [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) {
        auto& c = constraints[k];
        ContactSolver<T>::prepare_point(c, bodies);
        keep_[k] = (bodies[c.a].dyn.inv_mass > T(0) || bodies[c.b].dyn.inv_mass > T(0)) &&
                   speculative_target(c, bodies, store, settings, step.h);
      }
    });
    std::size_t kept = 0;
    for (std::size_t i = 0; i < constraints.size(); ++i) {
      auto& c = constraints[i];
      if (!keep_[i]) continue;
      if (kept != i) constraints[kept] = c;
      ++kept;
      auto& ra = store.records[c.a];
      auto& rb = store.records[c.b];
      ra.in_contact = ra.type == BodyType::dynamic || ra.in_contact;
      rb.in_contact = rb.type == BodyType::dynamic || rb.in_contact;
    }
    constraints.resize(kept);
    ContactSolver<T>::find_manifolds(constraints, manifold_starts_);
    const std::size_t manifolds = manifold_starts_.size() - 1;
    coloured_ = manifolds >= std::size_t(settings.solver.colouring_min_manifolds);
    schedule_.begin(bodies.size());
    if (coloured_) {
      // Level by level from the ground up (the contact levels of shock propagation), each
      // level's manifolds coloured: the sweep is bottom-up Gauss-Seidel, the order in which a
      // support reaches what rests on it, with the colours of one level solved at once. A
      // cluster touching nothing immovable (level -1) comes last.
      contact_levels(constraints, bodies, level_scratch_, level_);
      levels_known_ = true;
      all_.resize(manifolds);
      for (std::uint32_t m = 0; m < manifolds; ++m) all_[m] = m;
      sort_by_level(constraints, all_, [](int key) { return key < 0 ? std::numeric_limits<int>::max() : key; });
      colour_levels(constraints, all_, schedule_, [&](BodyIndex i, int) { return bodies[i].dyn.inv_mass > T(0); },
                    [](int) {});
    }
    detail::for_each_range(*executor_, manifolds, manifold_grain, [&](std::size_t b, std::size_t e) {
      ContactSolver<T>::prepare_friction(constraints, bodies, manifold_starts_, b, e);
    });
    cache_.anchor_friction(bodies, manifold_starts_, settings, step.h);
    if (coloured_) gather_in_schedule_order(constraints);
    if (settings.solver.collision_sweeps > 0) {
      if (!coloured_) {
        ContactSolver<T>::resolve_collisions(constraints, bodies, settings.solver);
      } else {
        for (int sweep = 0; sweep < settings.solver.collision_sweeps; ++sweep) {
          std::atomic<bool> any{false};  // an OR: the same whichever task sets it
          for_each_manifold([&](std::size_t k) { return copy_pair(k); },
                            [&](std::uint32_t k, ImpulseBody<T>& A, ImpulseBody<T>& B) {
                              if (ContactSolver<T>::collide_points(&ordered_[ordered_starts_[k]], count_of(k), A, B,
                                                                   settings.solver) > 0)
                                any.store(true, std::memory_order_relaxed);
                            });
          if (!any.load()) break;
        }
      }
    }
    // Coloured, the blocks are the scheduled copy's, in its order.
    const auto& block_points = coloured_ ? ordered_ : constraints;
    const auto& block_starts = coloured_ ? ordered_starts_ : manifold_starts_;
    block_inverses_.resize(manifolds);
    detail::for_each_range(*executor_, manifolds, manifold_grain, [&](std::size_t b, std::size_t e) {
      ContactSolver<T>::prepare_blocks(block_points, bodies, block_starts, block_inverses_, b, e);
    });
    // The sweeps' rows, from the constraints in the order the sweeps take them.
    rows_.resize(block_points, block_starts);
    detail::for_each_range(*executor_, manifolds, manifold_grain, [&](std::size_t b, std::size_t e) {
      rows_.gather(block_points, block_starts, b, e);
    });
    warm_starting_ = settings.warm_starting;
    shock_iterations_ = settings.solver.shock_iterations;
  }

  /// Last step's impulses (or none, with warm starting off).
  void warm_start(SolverBodies<T>& solver) {
    bodies_ = &solver.bodies();
    if (!warm_starting_) {
      rows_.clear_impulses();
    } else if (!coloured_) {
      ContactSolver<T>::warm_start(rows_, solver.bodies(), manifold_starts_);
    } else {
      for_each_manifold([&](std::size_t k) { return rows_pair(k); },
                        [&](std::uint32_t k, ImpulseBody<T>& A, ImpulseBody<T>& B) {
                          ContactSolver<T>::warm_start_manifold(&rows_.points()[ordered_starts_[k]], count_of(k),
                                                                rows_.manifolds()[k], A, B);
                        });
    }
  }

  /// One sweep of the contact solve.
  void solve_velocity(SolverBodies<T>& solver) {
    bodies_ = &solver.bodies();
    if (!coloured_) {
      ContactSolver<T>::solve_velocities(rows_, solver.bodies(), 1, manifold_starts_, block_inverses_);
      return;
    }
    for_each_manifold([&](std::size_t k) { return rows_pair(k); },
                      [&](std::uint32_t k, ImpulseBody<T>& A, ImpulseBody<T>& B) {
                        ContactSolver<T>::solve_manifold(&rows_.points()[ordered_starts_[k]], count_of(k),
                                                         rows_.manifolds()[k], A, B, block_inverses_[k]);
                      });
  }

  /// Shock propagation, if on, and the rows' impulses back to the constraints.
  void finish_velocity(const StepContext<T>&, SolverBodies<T>& solver) {
    std::vector<ContactConstraint<T>>& constraints = cache_.constraints();
    shock_ = shock_iterations_ > 0 && !constraints.empty();
    if (shock_) {
      if (!levels_known_) contact_levels(constraints, solver.bodies(), level_scratch_, level_);
      if (!coloured_)
        ContactSolver<T>::shock_propagation(rows_, solver.bodies(), level_, shock_iterations_, manifold_starts_,
                                            order_scratch_, level_count_, shock_blocks_);
      else
        shock_coloured(constraints, solver.bodies());
    }
    // The rows' impulses back to the constraints (coloured, the rows are in schedule order).
    rows_.scatter(constraints, manifold_starts_, coloured_ ? &schedule_.order() : nullptr);
  }

  /// The position projection; returns the deepest penetration left at the constraints (m).
  /// With shock propagation on, the positions get its level-by-level pass too (the levels and
  /// the sorted manifolds are those finish_velocity() left).
  T solve_position(const StepContext<T>& step, SolverBodies<T>& solver) {
    const std::vector<ContactConstraint<T>>& constraints = cache_.constraints();
    const SolverSettings<T>& s = step.settings.solver;
    if (!coloured_)
      return ContactSolver<T>::solve_positions(constraints, solver.bodies(), s, shock_ ? &level_ : nullptr,
                                               shock_ ? &order_scratch_ : nullptr, shock_ ? &manifold_starts_ : nullptr);
    // The projection moves only bodies that can move and reads the others: no copies needed.
    std::vector<SolverBody<T>>& bodies = solver.bodies();
    for (int it = 0; it < s.position_iterations; ++it) {
      std::atomic<bool> corrected{false};  // an OR: the same whichever task sets it
      schedule_.for_each(*executor_, manifold_grain, [&](std::size_t k) {
        const std::uint32_t f = ordered_starts_[k];
        if (ContactSolver<T>::project_points(&ordered_[f], int(ordered_starts_[k + 1] - f), bodies, s))
          corrected.store(true, std::memory_order_relaxed);
      });
      if (!corrected.load()) break;
    }
    if (shock_) ContactSolver<T>::shock_positions(constraints, bodies, s, level_, order_scratch_, manifold_starts_);
    T worst = T(0);
    for (const auto& c : constraints) worst = std::max(worst, ContactSolver<T>::penetration_of(&c, 1, bodies));
    return worst;
  }

  /// This step's constraints become the warm-start cache.
  void store(const StepContext<T>&, SolverBodies<T>&) { cache_.commit(); }

 private:
  // Items a task of the executor takes at least: contact points (prepare) and manifolds.
  static constexpr std::size_t point_grain = 128, manifold_grain = 32;

  // f(k, A, B) for the k-th manifold of the schedule (its points from ordered_starts_[k], in
  // the scheduled copy and in the rows; pair_of(k) its bodies), with its bodies' velocities, a
  // colour's manifolds as tasks: a body that cannot move is passed as a copy, so that tasks
  // sharing it (the ground under a pile) never write one memory.
  template <typename Pair, typename F>
  void for_each_manifold(Pair&& pair_of, F&& f) {
    std::vector<SolverBody<T>>& bodies = *bodies_;
    schedule_.for_each(*executor_, manifold_grain, [&](std::size_t k) {
      const auto [ia, ib] = pair_of(k);
      ImpulseBody<T>& a = bodies[ia].dyn;
      ImpulseBody<T>& b = bodies[ib].dyn;
      ImpulseBody<T> frozen_a, frozen_b;
      f(std::uint32_t(k), a.inv_mass > T(0) ? a : (frozen_a = a), b.inv_mass > T(0) ? b : (frozen_b = b));
    });
  }
  // The pair of the k-th scheduled manifold, from the scheduled copy (before the rows exist)
  // or from the rows (the sweeps, which should not touch the copy).
  std::pair<BodyIndex, BodyIndex> copy_pair(std::size_t k) const {
    const ContactConstraint<T>& c = ordered_[ordered_starts_[k]];
    return {c.a, c.b};
  }
  std::pair<BodyIndex, BodyIndex> rows_pair(std::size_t k) const {
    const FrictionRows<T>& f = rows_.manifolds()[k];
    return {f.a, f.b};
  }
  // The number of points of the k-th scheduled manifold.
  int count_of(std::size_t k) const { return int(ordered_starts_[k + 1] - ordered_starts_[k]); }

  // The coloured passes read their manifolds in schedule order, in which consecutive
  // manifolds share no body and lie anywhere in the pair-ordered constraints: on a pile too
  // large for the caches each one was a miss, and one thread's velocity sweeps took 2.7 times
  // those of pair order (10 648 spheres; benchmarks/RESULTS.md). The collision pass, the block
  // inverses and the position projection run on a copy in schedule order instead, and the rows
  // of the velocity sweeps are gathered from it; the same operations on the same values as on
  // the constraints.
  void gather_in_schedule_order(const std::vector<ContactConstraint<T>>& cs) {
    const std::vector<std::uint32_t>& order = schedule_.order();
    RIGID_ASSERT(order.size() + 1 == manifold_starts_.size());
    ordered_.resize(cs.size());
    ordered_starts_.resize(order.size() + 1);
    std::uint32_t next = 0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::uint32_t first = manifold_starts_[order[k]], last = manifold_starts_[order[k] + 1];
      ordered_starts_[k] = next;
      std::copy(cs.begin() + first, cs.begin() + last, ordered_.begin() + next);
      next += last - first;
    }
    ordered_starts_[order.size()] = next;
  }

  // Shock propagation colour by colour within each level (the levels in order, as
  // ContactSolver::shock_propagation; a level writes only its own bodies, so the colours are
  // over those and the lower bodies it reads are shared freely).
  void shock_coloured(std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies) {
    by_level_.clear();
    for (std::uint32_t m = 0; m + 1 < manifold_starts_.size(); ++m) {
      const auto& c = cs[manifold_starts_[m]];
      if (level_[c.a] >= 0 && level_[c.b] >= 0 && key_of(cs, m) > 0) by_level_.push_back(m);
    }
    // By level, in manifold order within one (the order of ContactSolver::shock_propagation).
    sort_by_level(cs, by_level_, [](int key) { return key; });
    shock_schedule_.begin(bodies.size());
    level_groups_.assign(1, 0);
    // Level L moves only its own bodies (level >= L); the lower ones it reads are shared freely.
    colour_levels(cs, by_level_, shock_schedule_, [&](BodyIndex i, int L) { return level_[i] >= L; },
                  [&](int) { level_groups_.push_back(static_cast<std::uint32_t>(shock_schedule_.groups())); });
    order_scratch_ = shock_schedule_.order();  // the order solve_position's shock pass follows
    // The rows are in schedule order: pair-ordered manifold m is the rows' manifold row_of_[m].
    const std::vector<std::uint32_t>& scheduled = schedule_.order();
    row_of_.resize(scheduled.size());
    for (std::uint32_t k = 0; k < scheduled.size(); ++k) row_of_[scheduled[k]] = k;
    shock_blocks_.resize(order_scratch_.size());
    using Movable = typename ContactSolver<T>::Movable;
    const auto movable = [&](const FrictionRows<T>& f, int L) { return Movable{level_[f.a] >= L, level_[f.b] >= L}; };
    // One stage list for the whole pass (detail::run_stages): level by level, its colours'
    // block inverses, then shock_iterations sweeps over its colours.
    shock_stages_.clear();
    for (std::size_t level = 0; level + 1 < level_groups_.size(); ++level) {
      const auto g0 = level_groups_[level], g1 = level_groups_[level + 1];
      const int L = key_of(cs, order_scratch_[shock_schedule_.first(g0)]);
      for (auto g = g0; g < g1; ++g) shock_stages_.push_back({g, L, false});
      for (int it = 0; it < shock_iterations_; ++it)
        for (auto g = g0; g < g1; ++g) shock_stages_.push_back({g, L, true});
    }
    detail::run_stages(
        *executor_, shock_stages_.size(),
        [&](std::size_t s) { return shock_schedule_.blocks(shock_stages_[s].group, manifold_grain); },
        [&](std::size_t s, std::size_t b) {
          const ShockStage& stage = shock_stages_[s];
          shock_schedule_.run_block(stage.group, b, manifold_grain, [&](std::size_t k) {
            const std::uint32_t r = row_of_[order_scratch_[k]], f = ordered_starts_[r];
            const int count = int(ordered_starts_[r + 1] - f);
            NormalRow<T>* c = &rows_.points()[f];
            FrictionRows<T>& fr = rows_.manifolds()[r];
            if (stage.solve)
              ContactSolver<T>::shock_manifold(c, count, fr, bodies[fr.a].dyn, bodies[fr.b].dyn, shock_blocks_[k],
                                               movable(fr, stage.level));
            else if (count >= 2 && count <= ContactSolver<T>::max_block)
              shock_blocks_[k] = ContactSolver<T>::block_inverse(c, count, bodies[fr.a].dyn, bodies[fr.b].dyn,
                                                                 movable(fr, stage.level));
          });
        });
  }

  // The level of manifold m: its higher body's (contact_levels).
  int key_of(const std::vector<ContactConstraint<T>>& cs, std::uint32_t m) const {
    const auto& c = cs[manifold_starts_[m]];
    return std::max(level_[c.a], level_[c.b]);
  }

  // Appends the manifolds ms (sorted by level) to `schedule` a level at a time, each level's
  // coloured over the bodies moves(i, L) says its solve moves; level_done(L) after each.
  template <typename Moves, typename LevelDone>
  void colour_levels(const std::vector<ContactConstraint<T>>& cs, const std::vector<std::uint32_t>& ms,
                     SolveSchedule& schedule, Moves&& moves, LevelDone&& level_done) {
    for (std::size_t first = 0; first < ms.size();) {
      const int L = key_of(cs, ms[first]);
      std::size_t last = first;
      while (last < ms.size() && key_of(cs, ms[last]) == L) ++last;
      schedule.append_coloured(
          ms.data() + first, last - first, [&](std::uint32_t m) { return cs[manifold_starts_[m]].a; },
          [&](std::uint32_t m) { return cs[manifold_starts_[m]].b; }, [&](BodyIndex i) { return moves(i, L); });
      level_done(L);
      first = last;
    }
  }

  // Sorts the manifolds ms by rank(key_of(m)) (ranks >= 0), in their given order within a rank:
  // a counting sort, levels being small numbers (what a stable sort gives, with no buffer of
  // its own once the counts have grown).
  template <typename Rank>
  void sort_by_level(const std::vector<ContactConstraint<T>>& cs, std::vector<std::uint32_t>& ms, Rank&& rank) {
    // Ranks are levels (< the body count) or one past the deepest for the unleveled.
    int deepest = 0;
    for (const std::uint32_t m : ms) deepest = std::max(deepest, key_of(cs, m));
    const auto slot = [&](std::uint32_t m) {
      const int r = rank(key_of(cs, m));
      return static_cast<std::size_t>(r > deepest ? deepest + 1 : r);
    };
    stable_counting_sort(
        ms.size(), [&](std::size_t k) { return ms[k]; }, [&](std::uint32_t m) { return static_cast<int>(slot(m)); },
        level_count_, sorted_);
    ms.swap(sorted_);
  }

  // A stage of shock_coloured: a colour of one level, its block inverses or one sweep.
  struct ShockStage {
    std::uint32_t group;
    int level;
    bool solve;
  };

  ContactCache<T> cache_;
  SolveSchedule schedule_, shock_schedule_;
  std::vector<std::uint32_t> all_, by_level_, sorted_, level_groups_, level_count_;
  std::vector<char> keep_;  // by constraint: solved this step (prepare)
  std::vector<ShockStage> shock_stages_;
  const ExecutorRef* executor_ = nullptr;
  std::vector<SolverBody<T>>* bodies_ = nullptr;
  bool coloured_ = false, levels_known_ = false;
  std::vector<std::uint32_t> manifold_starts_, order_scratch_, row_of_;
  // Coloured: the constraints in schedule order, and where its k-th manifold starts.
  std::vector<ContactConstraint<T>> ordered_;
  std::vector<std::uint32_t> ordered_starts_;
  ContactRows<T> rows_;  // what the warm start and the velocity sweeps read, in their order
  std::vector<typename ContactSolver<T>::Mat4> block_inverses_, shock_blocks_;
  std::vector<int> level_;
  ContactLevelScratch level_scratch_;
  bool shock_ = false, warm_starting_ = true;
  int shock_iterations_ = 0;
};

static_assert(ConstraintBatch<ContactSolve<double>, double>);

}  // namespace rigid::stages
