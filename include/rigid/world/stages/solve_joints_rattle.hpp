#pragma once
/// @file
/// The RATTLE islands of the joint batch (solve_joints.hpp): which islands of jointed bodies
/// take the RATTLE step, and that step in substeps short enough for Verlet, taken again in
/// twice the substeps where a projection does not converge. Members of JointSolve, defined
/// here so that the symplectic integrator reads apart from the batch's interface and its
/// sequential impulses; the method is in solve_joints.hpp's file comment.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "rigid/math/so3.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/joint_store.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/constraint_batch.hpp"
#include "rigid/world/stages/local_numbers.hpp"
#include "rigid/world/stages/solve_joints.hpp"
#include "rigid/world/stages/solver_bodies.hpp"

namespace rigid::stages {

// The islands that take the RATTLE step (solve_joints.hpp's file comment): union-find over
// the jointed bodies that move; an island qualifies unless one of its joints is touched by a
// contact, holds a kinematic body, or has a row that is not an equality. Its bodies get no
// velocity update from the world (the batch integrates them) and its rows no sequential
// impulses.
template <Scalar T>
inline void JointSolve<T>::choose_rattle(const BodyStore<T>& store, SolverBodies<T>& solver) {
  local_.begin(store.size());
  parent_.clear();
  eligible_.clear();
  const auto number = [&](BodyIndex i) {
    const std::uint32_t k = local_.number(i);
    if (k == parent_.size()) parent_.push_back(k), eligible_.push_back(1);
    return k;
  };
  const auto find = [&](std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  };
  for (const Active& act : active_) {
    const JointRecord<T>& rec = joints_[act.joint];
    std::uint32_t root = LocalNumbers::none;
    for (const BodyIndex i : {rec.a, rec.b}) {
      if (i == static_world || !moves(store, i)) continue;
      const std::uint32_t k = find(number(i));
      if (root == LocalNumbers::none) {
        root = k;
      } else if (k != root) {
        const std::uint32_t lo = std::min(k, root), hi = std::max(k, root);
        parent_[hi] = lo;
        eligible_[lo] = eligible_[lo] & eligible_[hi];
        root = lo;
      }
    }
    bool qualifies = !act.contact && !act.kinematic;
    for (std::uint32_t k = 0; k < act.rows; ++k) qualifies = qualifies && rows_[act.first + k].j.kind == RowKind::equality;
    if (!qualifies) eligible_[root] = 0;
  }
  for (Active& act : active_) {
    const JointRecord<T>& rec = joints_[act.joint];
    const BodyIndex mover = moves(store, rec.a) ? rec.a : rec.b;
    act.rattle = eligible_[find(local_[mover])] != 0;
    act.linear = act.angular = Vec3<T>::Zero();
    for (std::uint32_t k = 0; k < act.rows; ++k) rows_[act.first + k].rattle = act.rattle;
  }
  for (std::uint32_t k = 0; k < local_.size(); ++k)
    if (eligible_[find(k)]) rattle_bodies_.push_back(local_.bodies()[k]), solver.set_kick(local_.bodies()[k], T(0));
  local_.clear();
}

// The RATTLE islands' step (solve_joints.hpp's file comment), in k substeps; their end poses
// are kept in rattle_end_ (the position update then writes the solver's poses, solve_position
// restores).
template <Scalar T>
inline void JointSolve<T>::integrate_rattle(const StepContext<T>& step, SolverBodies<T>& solver) {
  const BodyStore<T>& store = step.store;
  T turn = 0;
  for (const BodyIndex i : rattle_bodies_) turn = std::max(turn, step.h * solver.bodies()[i].dyn.w.norm());
  substeps_ = std::clamp(static_cast<int>(std::ceil(turn / T(0.05))), 1, max_substeps);
  T hs = step.h / T(substeps_), half = hs / T(2);
  const auto kick = [&] {
    for (const BodyIndex i : rattle_bodies_) {
      const BodyRecord<T>& b = store.records[i];
      SolverBody<T>& sb = solver.bodies()[i];
      sb.dyn.v += half * (step.settings.gravity + b.mass.inverse_mass() * b.force);
      if (b.torque != Vec3<T>::Zero()) sb.dyn.w += half * (sb.dyn.inv_inertia * b.torque);
    }
  };
  // The rows of the RATTLE joints at the solver's poses now, impulses cleared.
  const auto rebuild = [&] {
    for (const Active& act : active_) {
      if (!act.rattle) continue;
      const JointRecord<T>& rec = joints_[act.joint];
      JointRow<T> made[max_joint_rows];
      std::visit([&](const auto& m) { return m.rows(pose(solver, rec.a), pose(solver, rec.b), made); }, rec.model);
      for (std::uint32_t k = 0; k < act.rows; ++k) {
        Row& r = rows_[act.first + k];
        refresh(solver, r, made[k]);
        r.impulse = T(0);
      }
    }
    equality_.clear();
    limits_.clear();
    for (std::uint32_t i = 0; i < rows_.size(); ++i)
      if (rows_[i].rattle && rows_[i].k > T(0)) equality_.push_back(i);
  };
  const auto add_impulses = [&] {
    for (Active& act : active_) {
      if (!act.rattle) continue;
      for (std::uint32_t k = 0; k < act.rows; ++k) {
        const Row& r = rows_[act.first + k];
        act.linear += r.impulse * r.j.lin_a;
        act.angular += r.impulse * r.j.ang_a;
      }
    }
  };
  // The substeps are chosen from the turn rates at the start; a chain whose tip whips faster
  // within the step can turn one body too far for SHAKE's equation to keep a nearby root. Where
  // a substep's projection does not converge by Newton's iterations, the step is taken again
  // from its start in twice the substeps, so that every substep stays the symmetric RATTLE map.
  started_.clear();
  for (const BodyIndex i : rattle_bodies_) started_.push_back(solver.bodies()[i]);
  started_sums_.clear();
  for (const Active& act : active_) started_sums_.emplace_back(act.linear, act.angular);
  for (;;) {
    bool converged = true;
    for (int s = 0; s < substeps_; ++s) {
      converged = rattle_substep(step, solver, hs, kick, rebuild, add_impulses) && converged;
      if (!converged && substeps_ < max_substeps) break;
    }
    if (converged || substeps_ >= max_substeps) break;
    for (std::size_t k = 0; k < rattle_bodies_.size(); ++k) solver.bodies()[rattle_bodies_[k]] = started_[k];
    for (std::size_t k = 0; k < active_.size(); ++k) std::tie(active_[k].linear, active_[k].angular) = started_sums_[k];
    substeps_ = std::min(2 * substeps_, max_substeps);
    hs = step.h / T(substeps_), half = hs / T(2);
  }
  rattle_end_.clear();
  for (const BodyIndex i : rattle_bodies_) rattle_end_.push_back({solver.bodies()[i].x, solver.bodies()[i].R});
}

// One RATTLE substep of hs (solve_joints.hpp's file comment); false where its position
// projection did not converge by Newton's iterations (then it has moved along the rows at the
// substep's end).
template <Scalar T>
template <typename Kick, typename Rebuild, typename AddImpulses>
inline bool JointSolve<T>::rattle_substep(const StepContext<T>& step, SolverBodies<T>& solver, T hs, const Kick& kick,
                                          const Rebuild& rebuild, const AddImpulses& add_impulses) {
  const BodyStore<T>& store = step.store;
  kick();
  rebuild();
  const bool converged = project(step, solver, hs);
  add_impulses();
  for (const BodyIndex i : rattle_bodies_) {
    SolverBody<T>& sb = solver.bodies()[i];
    sb.x += hs * sb.dyn.v;
    sb.R = so3_cayley<T>(Vec3<T>(hs * sb.dyn.w)) * sb.R;
    // Momentum kept over the turn (L = I w in the world), the inverse inertia at the new pose.
    const MassProperties<T>& mp = store.records[i].mass;
    if (!mp.isotropic()) {
      const Vec3<T> L = sb.dyn.inv_inertia.inverse() * sb.dyn.w;
      sb.dyn.inv_inertia = sb.R * mp.I_body_inverse() * sb.R.transpose();
      sb.dyn.w = sb.dyn.inv_inertia * L;
    }
  }
  kick();
  rebuild();
  if (factor()) {
    for (std::size_t e = 0; e < equality_.size(); ++e) rhs_[Eigen::Index(e)] = -rate(solver, rows_[equality_[e]]);
    mu_ = ldlt_.solve(rhs_);
    for (std::size_t e = 0; e < equality_.size(); ++e) {
      Row& r = rows_[equality_[e]];
      const T d = mu_[Eigen::Index(e)];
      if (!std::isfinite(d)) continue;
      r.impulse = d;
      apply(solver, r, d);
    }
  }
  add_impulses();
  return converged;
}

}  // namespace rigid::stages
