#pragma once
/// @file
/// The joint batch's projections onto its constraints (solve_joints.hpp): Newton's method on
/// impulses for C(x_{n+1}) = 0 with its exact derivative and the fallback along the rows at
/// x_{n+1}, the projection of the RATTLE islands' velocities onto the constraints' tangent, the
/// sparse factorisations both use (their symbolic analysis reused while the pattern stays), and
/// the rows at the poses a position update would reach. Members of JointSolve, defined here so
/// that the linear algebra reads apart from the batch's interface.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "rigid/math/so3.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/joint_store.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/constraint_batch.hpp"
#include "rigid/world/stages/solve_joints.hpp"
#include "rigid/world/stages/solver_bodies.hpp"

namespace rigid::stages {

// The projection onto C = 0 after a position update of h from the solver's poses
// (solve_joints.hpp's file comment), over the rows equality_ and limits_: a limit takes part as
// an equality while it is passed or pushes (an active set; its impulse is kept >= 0).
// True where Newton's iterations reached the tolerance without the fallback.
template <Scalar T>
inline bool JointSolve<T>::project(const StepContext<T>& step, SolverBodies<T>& solver, T h) {
  if (equality_.empty() && limits_.empty()) return true;
  const T tol = step.settings.joint_tolerance;
  T previous = std::numeric_limits<T>::infinity();
  along_end_ = false;
  for (int it = 0; it < 2 * step.settings.joint_projection_iterations; ++it) {
    predict(step.store, solver, h);
    rows_at(predicted_);
    newton_.assign(equality_.begin(), equality_.end());
    T worst = 0;
    for (const std::uint32_t i : equality_) worst = std::max(worst, std::abs(predicted_rows_[i].error));
    for (const std::uint32_t i : limits_) {
      const T e = predicted_rows_[i].error;
      if (e < T(0)) worst = std::max(worst, -e);
      if (e < T(0) || (rows_[i].impulse > T(0) && e > tol)) newton_.push_back(i);
    }
    if (worst <= tol && newton_.size() == equality_.size()) return !along_end_;
    // SHAKE's equation has no nearby root when a body turns too far in the step: where its
    // iterations stop converging, the rest of the projection moves along the rows at x_{n+1}
    // instead (the closest point on the constraints, as position based dynamics does),
    // which reaches them; first order there, not symplectic.
    if (!along_end_ && (!(worst < previous / 2) || it == step.settings.joint_projection_iterations)) along_end_ = true;
    previous = worst;
    if (!newton_factor(step.store, solver, h)) return false;
    for (std::size_t e = 0; e < newton_.size(); ++e) {
      // A pushing limit with a gap is driven to its surface (C = 0); the clamp below lets go.
      rhs_[Eigen::Index(e)] = -predicted_rows_[newton_[e]].error;
    }
    mu_ = lu_.solve(rhs_);
    for (std::size_t e = 0; e < newton_.size(); ++e) {
      Row& r = rows_[newton_[e]];
      T d = mu_[Eigen::Index(e)];
      if (!std::isfinite(d)) continue;
      if (r.j.kind == RowKind::limit) d = std::max(r.impulse + d, T(0)) - r.impulse;
      r.impulse += d;
      if (d != T(0)) apply(solver, along_end_ ? end_direction(solver, r, predicted_rows_[newton_[e]]) : r, d);
    }
  }
  return false;
}

// Row r with the Jacobian `at_end` (the same row at x_{n+1}) and its images by the inverse
// inertia now: the direction of the projection's fallback.
template <Scalar T>
inline const typename JointSolve<T>::Row& JointSolve<T>::end_direction(const SolverBodies<T>& solver, const Row& r,
                                                                   const JointRow<T>& at_end) {
  scratch_row_ = r;
  scratch_row_.j = at_end;
  scratch_row_.inv_ang_a.noalias() = body(solver, r.a).dyn.inv_inertia * at_end.ang_a;
  scratch_row_.inv_ang_b.noalias() = body(solver, r.b).dyn.inv_inertia * at_end.ang_b;
  return scratch_row_;
}

// The rows `list` on each body that moves, sorted by body: (body, position in the list).
template <Scalar T>
inline void JointSolve<T>::rows_by_body(const std::vector<std::uint32_t>& list) {
  by_body_.clear();
  for (std::uint32_t e = 0; e < list.size(); ++e) {
    const Row& r = rows_[list[e]];
    if (r.inv_mass_a > T(0)) by_body_.emplace_back(r.a, e);
    if (r.inv_mass_b > T(0)) by_body_.emplace_back(r.b, e);
  }
  std::sort(by_body_.begin(), by_body_.end());
}

// The Newton matrix of the projection, N = dC(x_{n+1}) / dmu for impulses mu along the rows
// newton_ (their Jacobian G at the start), LU-factored; false if that failed. An impulse
// changes v by M^-1 G^T mu, so x_{n+1} by h of that, and R_{n+1} = cay(h w) R by the rotation
// h dcay(h w) I^-1 G^T mu (left-trivialised; dcay(a)^-1 = E - [a]x / 2 + a a^T / 4 for
// Cayley's map: Iserles, Munthe-Kaas, Norsett and Zanna 2000, "Lie-group methods"), read by
// the rows at x_{n+1}: N_ij = h sum over the bodies both rows move of
// lin_i(n+1) . lin_j(n) / m + ang_i(n+1) . dcay(h w) I^-1 ang_j(n). Exact, so the iterations
// converge quadratically where SHAKE has a nearby root.
template <Scalar T>
inline bool JointSolve<T>::newton_factor(const BodyStore<T>& store, const SolverBodies<T>& solver, T h) {
  const auto m = static_cast<Eigen::Index>(newton_.size());
  rhs_.resize(m);
  if (m == 0) return false;
  rows_by_body(newton_);
  triplets_.clear();
  for (std::size_t s = 0; s < by_body_.size();) {
    std::size_t t = s;
    while (t < by_body_.size() && by_body_[t].first == by_body_[s].first) ++t;
    const BodyIndex x = by_body_[s].first;
    const Vec3<T> a = h * solver.bodies()[x].dyn.w;
    Mat3<T> dcay_inv = Mat3<T>::Identity() + a * a.transpose() / T(4);
    dcay_inv(0, 1) += a.z() / T(2), dcay_inv(0, 2) -= a.y() / T(2), dcay_inv(1, 2) += a.x() / T(2);
    dcay_inv(1, 0) -= a.z() / T(2), dcay_inv(2, 0) += a.y() / T(2), dcay_inv(2, 1) -= a.x() / T(2);
    const Mat3<T> dcay = store.records[x].type == BodyType::dynamic ? Mat3<T>(dcay_inv.inverse()) : Mat3<T>::Identity();
    for (std::size_t p = s; p < t; ++p) {
      const std::uint32_t ip = newton_[by_body_[p].second];
      const JointRow<T>& at_end = predicted_rows_[ip];
      const bool pa = rows_[ip].a == x;
      const Vec3<T> lin_p = pa ? at_end.lin_a : at_end.lin_b;
      const Vec3<T> ang_p = dcay.transpose() * (pa ? at_end.ang_a : at_end.ang_b);
      for (std::size_t q = s; q < t; ++q) {
        const std::uint32_t iq = newton_[by_body_[q].second];
        const Row& rq = along_end_ ? end_direction(solver, rows_[iq], predicted_rows_[iq]) : rows_[iq];
        const bool qa = rq.a == x;
        const T inv_mass = qa ? rq.inv_mass_a : rq.inv_mass_b;
        const T v = h * (inv_mass * lin_p.dot(qa ? rq.j.lin_a : rq.j.lin_b) + ang_p.dot(qa ? rq.inv_ang_a : rq.inv_ang_b));
        triplets_.emplace_back(Eigen::Index(by_body_[p].second), Eigen::Index(by_body_[q].second), v);
      }
    }
    s = t;
  }
  N_.resize(m, m);
  N_.setFromTriplets(triplets_.begin(), triplets_.end());
  factor_reusing_pattern(lu_, N_, lu_pattern_);
  return lu_.info() == Eigen::Success;
}

// K = G M^-1 G^T over the rows equality_, sparse lower triangle, LDL^T-factored; false if
// that failed.
template <Scalar T>
inline bool JointSolve<T>::factor() {
  const auto m = static_cast<Eigen::Index>(equality_.size());
  rhs_.resize(m);
  if (m == 0) return false;
  rows_by_body(equality_);
  triplets_.clear();
  for (std::size_t s = 0; s < by_body_.size();) {
    std::size_t t = s;
    while (t < by_body_.size() && by_body_[t].first == by_body_[s].first) ++t;
    const BodyIndex x = by_body_[s].first;
    for (std::size_t p = s; p < t; ++p) {
      const Row& rp = rows_[equality_[by_body_[p].second]];
      const bool pa = rp.a == x;
      const T inv_mass = pa ? rp.inv_mass_a : rp.inv_mass_b;
      for (std::size_t q = s; q <= p; ++q) {
        const Row& rq = rows_[equality_[by_body_[q].second]];
        const bool qa = rq.a == x;
        const T v = inv_mass * (pa ? rp.j.lin_a : rp.j.lin_b).dot(qa ? rq.j.lin_a : rq.j.lin_b) +
                    (pa ? rp.j.ang_a : rp.j.ang_b).dot(qa ? rq.inv_ang_a : rq.inv_ang_b);
        const auto i = Eigen::Index(by_body_[p].second), j = Eigen::Index(by_body_[q].second);
        triplets_.emplace_back(std::max(i, j), std::min(i, j), v);
      }
    }
    s = t;
  }
  // Redundant rows (a loop of joints, two joints doing one's work) make K singular; a
  // relative sqrt(eps) on the diagonal keeps the factor finite.
  const T reg = std::sqrt(std::numeric_limits<T>::epsilon());
  for (Eigen::Index e = 0; e < m; ++e) triplets_.emplace_back(e, e, reg * rows_[equality_[std::size_t(e)]].k);
  K_.resize(m, m);
  K_.setFromTriplets(triplets_.begin(), triplets_.end());
  factor_reusing_pattern(ldlt_, K_, ldlt_pattern_);
  return ldlt_.info() == Eigen::Success;
}

// Factors `matrix` (built from triplets_) with `solver`, redoing the symbolic analysis (the
// fill-reducing ordering and the elimination structure) only where the triplets' positions
// differ from those of the solver's last analysis: the projection's iterations, and the steps
// of an island whose active rows stay the same, share one pattern. The ordering depends on
// the pattern alone, so the factors are the ones compute() would give, bit for bit.
template <Scalar T>
template <typename Factorisation>
inline void JointSolve<T>::factor_reusing_pattern(Factorisation& solver, const Eigen::SparseMatrix<T>& matrix,
                                                  Pattern& analysed) const {
  bool same = analysed.size == matrix.rows() && analysed.entries.size() == triplets_.size();
  for (std::size_t e = 0; same && e < triplets_.size(); ++e)
    same = analysed.entries[e].first == triplets_[e].row() && analysed.entries[e].second == triplets_[e].col();
  if (!same) {
    analysed.size = matrix.rows();
    analysed.entries.clear();
    for (const auto& t : triplets_) analysed.entries.emplace_back(t.row(), t.col());
    solver.analyzePattern(matrix);
  }
  solver.factorize(matrix);
}

// The poses a position update of h gives the joints' bodies from the solver's poses and
// velocities now (stages/integrate.hpp: the same expressions, so the projection sees the
// step's result).
template <Scalar T>
inline void JointSolve<T>::predict(const BodyStore<T>& store, const SolverBodies<T>& solver, T h) {
  if (predicted_.size() < store.size()) predicted_.resize(store.size());
  for (const Active& act : active_) {
    const JointRecord<T>& rec = joints_[act.joint];
    for (const BodyIndex i : {rec.a, rec.b}) {
      if (i == static_world) continue;
      const SolverBody<T>& b = solver.bodies()[i];
      const BodyRecord<T>& br = store.records[i];
      Pose<T>& p = predicted_[i];
      if (br.type == BodyType::dynamic && !br.sleeping) {
        p.position = b.x + h * b.dyn.v;
        p.rotation = so3_cayley<T>(Vec3<T>(h * b.dyn.w)) * b.R;
      } else if (br.type == BodyType::kinematic) {
        p.position = b.x + h * b.dyn.v;
        p.rotation = b.dyn.w != Vec3<T>::Zero() ? Mat3<T>(so3_exp<T>(Vec3<T>(h * b.dyn.w)) * b.R) : b.R;
      } else {
        p = {b.x, b.R};
      }
    }
  }
}

// predicted_rows_[row]: every row at the poses `at` (by slot; the origin for static_world).
template <Scalar T>
inline void JointSolve<T>::rows_at(const std::vector<Pose<T>>& at) {
  predicted_rows_.resize(rows_.size());
  for (const Active& act : active_) {
    const JointRecord<T>& rec = joints_[act.joint];
    const Pose<T> A = at[rec.a], B = rec.b == static_world ? Pose<T>{} : at[rec.b];
    std::visit([&](const auto& m) { return m.rows(A, B, &predicted_rows_[act.first]); }, rec.model);
  }
}

// max_error_ and max_angle_error_ at the solver bodies' poses: equality rows and limits passed.
template <Scalar T>
inline void JointSolve<T>::measure(const SolverBodies<T>& solver) {
  max_error_ = max_angle_error_ = T(0);
  for (const Active& act : active_) {
    const JointRecord<T>& rec = joints_[act.joint];
    JointRow<T> made[max_joint_rows];
    std::visit([&](const auto& m) { return m.rows(pose(solver, rec.a), pose(solver, rec.b), made); }, rec.model);
    for (std::uint32_t k = 0; k < act.rows; ++k) {
      const JointRow<T>& r = made[k];
      T e = 0;
      if (r.kind == RowKind::equality) e = std::abs(r.error);
      else if (r.kind == RowKind::limit) e = std::max(-r.error, T(0));
      T& worst = r.angular ? max_angle_error_ : max_error_;
      worst = std::max(worst, e);
    }
  }
}

}  // namespace rigid::stages
