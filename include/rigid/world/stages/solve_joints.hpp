#pragma once
/// @file
/// The joint batch of the step (stages/constraint_batch.hpp): every joint's rows
/// (joints/joint_row.hpp), solved so that the positions the step ends at satisfy the joints
/// to round-off. Two integrators, chosen per island of jointed bodies (docs/joints.md):
///
/// RATTLE, for an island no contact touches whose joints are all equalities (no limit, motor
/// or spring) and hold no kinematic body: Stormer-Verlet with constraints (Andersen 1983;
/// Hairer, Lubich and Wanner, "Geometric Numerical Integration", VII.1), second order,
/// symmetric and symplectic, so a pendulum keeps its period and its energy to O(h^2). The batch
/// integrates these bodies itself, in substeps of h / k with k such that no body turns more
/// than 0.05 rad in one (a whipping chain's tip turns radians in a step of 1/60 s, where
/// Verlet is unstable); each substep: half the velocity update, the projection of the
/// velocities onto C(x_{s+1}) = 0 along the rows at x_s (SHAKE), the position update, the
/// other half, and the projection of the velocities onto the constraints' tangent at x_{s+1}.
///
/// Symplectic Euler with projection, for every other island (beside the contacts, as the
/// contacts' own step): sequential impulses over the rows with the contacts' (equality rows
/// to J u = 0; limits with impulse >= 0, the limit's distance C / h free to close within the
/// step; motors to J u = speed within +-max_force h; springs the implicit force -k C - c J u,
/// as ODE's ERP/CFM and Box2D's soft step), then the same projection onto C(x_{n+1}) = 0 for
/// the equality rows and limits, with the world's position update x_{n+1} = x_n + h v,
/// R_{n+1} = cay(h w) R_n (stages/integrate.hpp).
///
/// The projection is Newton's method on impulses mu along the rows of the start of the (sub)step,
/// N mu = -C(x_{n+1}) with the exact derivative N (newton_factor), sparse LU over every row:
/// a chain, a tree or a loop of joints is solved together whatever its mass ratios. Where its
/// iterations stop converging the rest of the projection moves along the rows at x_{n+1}.
///
///   prepare()          the rows at x_n of every joint with an awake dynamic body; its bodies
///                      join the solve (in_contact); the islands' integrators chosen
///   solve_velocity()   the sequential impulses (symplectic Euler islands); no warm start
///   finish_velocity()  the projection (symplectic Euler islands); the RATTLE islands' step
///   solve_position()   the RATTLE islands' end poses and momenta into place; the largest
///                      violation left; position-only Gauss-Seidel on joints that contacts'
///                      position passes moved
///   store()            the reactions
///
/// In:  the joints (world/joint_store.hpp), the solver bodies. Out: velocities and poses of the
///      jointed bodies, impulses, reactions, max_error() / max_angle_error().
///
/// The batch is declared here with its interface, its rows and the sequential impulses; the
/// rest of its members are defined in headers of their own, included at the end of this one:
/// solve_joints_rattle.hpp (which islands take the RATTLE step, and the step in substeps) and
/// solve_joints_projection.hpp (the projections onto the constraints and their sparse
/// factorisations). They are defined `inline`, as they were in the class, so that the compiler
/// weighs them for inlining as it did.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "rigid/body/derived.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/joint_store.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/constraint_batch.hpp"
#include "rigid/world/stages/local_numbers.hpp"
#include "rigid/world/stages/solver_bodies.hpp"

namespace rigid::stages {

/// The joint batch (the file comment), with the joints it owns.
template <Scalar T>
class JointSolve {
 public:
  /// The joints.
  [[nodiscard]] JointStore<T>& joints() { return joints_; }
  /// The same, read-only.
  [[nodiscard]] const JointStore<T>& joints() const { return joints_; }

  /// The rows of every joint with an awake dynamic body; the integrators (the file comment).
  void prepare(const StepContext<T>& step, SolverBodies<T>& solver) {
    BodyStore<T>& store = step.store;
    rows_.clear();
    active_.clear();
    links_.clear();
    rattle_bodies_.clear();
    if (joints_.count() == 0) return;
    h_ = step.h;
    // Which joints are solved, and which of them a contact moves (the contact batch prepared
    // first: in_contact marks its bodies), before the joints mark theirs.
    for (std::uint32_t j = 0; j < joints_.size(); ++j) {
      if (!joints_.alive(j)) continue;
      const JointRecord<T>& r = joints_[j];
      const bool awake_a = moves(store, r.a), awake_b = r.b != static_world && moves(store, r.b);
      if (!awake_a && !awake_b) continue;
      Active& act = active_.emplace_back();
      act.joint = j;
      act.contact = (awake_a && store.records[r.a].in_contact) || (awake_b && store.records[r.b].in_contact);
      act.kinematic = store.records[r.a].type == BodyType::kinematic ||
                      (r.b != static_world && store.records[r.b].type == BodyType::kinematic);
    }
    for (Active& act : active_) {
      JointRecord<T>& r = joints_[act.joint];
      solver.reach(store, r.a);
      if (r.b != static_world) solver.reach(store, r.b), links_.emplace_back(r.a, r.b);
      for (const BodyIndex i : {r.a, r.b})
        if (i != static_world && moves(store, i)) store.records[i].in_contact = true;
      act.first = static_cast<std::uint32_t>(rows_.size());
      const Pose<T> A = pose(solver, r.a), B = pose(solver, r.b);
      JointRow<T> made[max_joint_rows];
      act.rows = static_cast<std::uint32_t>(std::visit([&](const auto& m) { return m.rows(A, B, made); }, r.model));
      for (std::uint32_t k = 0; k < act.rows; ++k) {
        Row& row = rows_.emplace_back();
        row.a = r.a;
        row.b = r.b;
        refresh(solver, row, made[k]);
        bounds(row, step.h);
        // No warm start: the projection ends every step on the constraints whatever the sweeps
        // left, and last step's impulses mislead them where a limit let go (a stop's impulse
        // applied again, then clamped away, leaves the other rows' share as a spin).
        row.impulse = T(0);
      }
      r.reaction.force = r.reaction.torque = Vec3<T>::Zero();
      act.lever = A.rotation * std::visit([](const auto& m) { return m.anchor_a(); }, r.model);
    }
    choose_rattle(store, solver);
  }

  /// Nothing: the joints start each step's sweeps from zero impulses (prepare()).
  void warm_start(SolverBodies<T>&) {}

  /// One sweep of sequential impulses over the rows (the file comment).
  void solve_velocity(SolverBodies<T>& solver) {
    for (Row& r : rows_) {
      if (r.rattle) continue;
      const T jv = rate(solver, r);
      T d = 0;
      switch (r.j.kind) {
        case RowKind::equality: d = -r.mass * jv; break;
        case RowKind::limit: d = -r.mass * (jv + std::max(r.j.error, T(0)) / h_); break;
        case RowKind::motor: d = r.mass * (r.j.target - jv); break;
        case RowKind::spring: d = -(jv + r.beta * r.j.error / h_ + r.gamma * r.impulse) / (r.k + r.gamma); break;
      }
      const T next = std::clamp(r.impulse + d, r.lo, r.hi);
      d = next - r.impulse;
      r.impulse = next;
      if (d != T(0)) apply(solver, r, d);
    }
  }

  /// The projection of the symplectic Euler islands; the RATTLE islands' step (the file comment).
  void finish_velocity(const StepContext<T>& step, SolverBodies<T>& solver) {
    if (rows_.empty()) return;
    equality_.clear();
    limits_.clear();
    for (std::uint32_t i = 0; i < rows_.size(); ++i) {
      if (rows_[i].rattle || !(rows_[i].k > T(0))) continue;
      if (rows_[i].j.kind == RowKind::equality) equality_.push_back(i);
      if (rows_[i].j.kind == RowKind::limit) limits_.push_back(i);
    }
    project(step, solver, step.h);
    if (!rattle_bodies_.empty()) integrate_rattle(step, solver);
  }

  /// The RATTLE islands' results into place; the largest violation left at the end poses (m;
  /// see max_angle_error() for the angles). Restores joints that contacts' position passes moved
  /// by position-only Gauss-Seidel.
  T solve_position(const StepContext<T>& step, SolverBodies<T>& solver) {
    max_error_ = max_angle_error_ = T(0);
    if (rows_.empty()) return T(0);
    for (std::size_t k = 0; k < rattle_bodies_.size(); ++k) {
      const BodyIndex i = rattle_bodies_[k];
      SolverBody<T>& sb = solver.bodies()[i];
      sb.x = rattle_end_[k].position;
      sb.R = rattle_end_[k].rotation;
      const BodyRecord<T>& b = step.store.records[i];
      auto& s = step.store.states[i];
      s.p_world = b.mass.mass() * sb.dyn.v;
      s.L_world = b.mass.isotropic() ? Vec3<T>(b.mass.I_body()(0, 0) * sb.dyn.w)
                                     : Vec3<T>(sb.R * (b.mass.I_body() * (sb.R.transpose() * sb.dyn.w)));
    }
    measure(solver);
    const T tol = step.settings.joint_tolerance;
    if (max_error_ <= tol && max_angle_error_ <= tol) return max_error_;
    for (int it = 0; it < step.settings.solver.position_iterations; ++it) {
      for (const Active& act : active_) {
        if (act.rattle) continue;
        const JointRecord<T>& rec = joints_[act.joint];
        JointRow<T> made[max_joint_rows];
        std::visit([&](const auto& m) { return m.rows(pose(solver, rec.a), pose(solver, rec.b), made); }, rec.model);
        for (std::uint32_t k = 0; k < act.rows; ++k) {
          const Row& r = rows_[act.first + k];
          const bool violated = r.j.kind == RowKind::equality || (r.j.kind == RowKind::limit && made[k].error < T(0));
          if (!violated || !(r.k > T(0)) || std::abs(made[k].error) <= tol) continue;
          move(solver, r, -made[k].error * r.mass);
        }
      }
      measure(solver);
      if (max_error_ <= tol && max_angle_error_ <= tol) break;
    }
    return max_error_;
  }

  /// The reactions over this step (and each row's impulse, kept in the joint's record).
  void store(const StepContext<T>& step, SolverBodies<T>&) {
    for (const Active& act : active_) {
      JointRecord<T>& rec = joints_[act.joint];
      Vec3<T> linear = act.linear, angular = act.angular;  // impulses on a
      rec.impulse.fill(T(0));
      for (std::uint32_t k = 0; k < act.rows && !act.rattle; ++k) {
        const Row& r = rows_[act.first + k];
        rec.impulse[k] = r.impulse;
        linear += r.impulse * r.j.lin_a;
        angular += r.impulse * r.j.ang_a;
      }
      rec.reaction.force = linear / step.h;
      rec.reaction.torque = (angular - act.lever.cross(linear)) / step.h;
    }
  }

  /// The bodies joined by this step's joints (both dynamic or kinematic; none to the world).
  [[nodiscard]] const std::vector<std::pair<BodyIndex, BodyIndex>>& links() const { return links_; }
  /// The largest violation of a joint's position rows after the last step (m).
  [[nodiscard]] T max_error() const { return max_error_; }
  /// The largest violation of a joint's angle rows after the last step (rad).
  [[nodiscard]] T max_angle_error() const { return max_angle_error_; }
  /// The joints solved in the last step.
  [[nodiscard]] std::size_t active_count() const { return active_.size(); }
  /// The substeps the RATTLE islands took in the last step (0: none).
  [[nodiscard]] int substeps() const { return substeps_; }

 private:
  struct Row {
    JointRow<T> j;                                   // Jacobian G, C, kind (at the (sub)step's start)
    Vec3<T> inv_ang_a = Vec3<T>::Zero(), inv_ang_b = Vec3<T>::Zero();  // I^-1 ang (world)
    T inv_mass_a{}, inv_mass_b{};
    T k{}, mass{};                                   // J M^-1 J^T and its inverse
    T lo = -std::numeric_limits<T>::infinity(), hi = std::numeric_limits<T>::infinity();  // impulse bounds
    T gamma{}, beta{};                               // a spring's softness and position feedback
    T impulse{};                                     // accumulated (N s, N m s)
    BodyIndex a{}, b{};
    bool rattle = false;                             // its island takes the RATTLE step
  };
  struct Active {
    std::uint32_t joint = 0, first = 0, rows = 0;
    Vec3<T> lever = Vec3<T>::Zero();  // body a's anchor minus its centre of mass at x_n (world)
    bool contact = false;             // a contact moves one of its bodies this step
    bool kinematic = false;           // it holds a kinematic body
    bool rattle = false;              // its island takes the RATTLE step
    Vec3<T> linear = Vec3<T>::Zero(), angular = Vec3<T>::Zero();  // RATTLE: the step's impulses on a
  };

  // A body this batch lets move: dynamic and awake.
  static bool moves(const BodyStore<T>& store, BodyIndex i) {
    return store.records[i].type == BodyType::dynamic && !store.records[i].sleeping;
  }

  SolverBody<T>& body(SolverBodies<T>& solver, BodyIndex i) { return i == static_world ? ground_ : solver.bodies()[i]; }
  const SolverBody<T>& body(const SolverBodies<T>& solver, BodyIndex i) const {
    return i == static_world ? ground_ : solver.bodies()[i];
  }
  Pose<T> pose(const SolverBodies<T>& solver, BodyIndex i) const {
    const SolverBody<T>& b = body(solver, i);
    return {b.x, b.R};
  }

  // Row r with the Jacobian j and its images by the bodies' inverse masses and inertias now.
  void refresh(const SolverBodies<T>& solver, Row& r, const JointRow<T>& j) const {
    const SolverBody<T>& ba = body(solver, r.a);
    const SolverBody<T>& bb = body(solver, r.b);
    r.j = j;
    r.inv_mass_a = ba.dyn.inv_mass;
    r.inv_mass_b = bb.dyn.inv_mass;
    r.inv_ang_a.noalias() = ba.dyn.inv_inertia * j.ang_a;
    r.inv_ang_b.noalias() = bb.dyn.inv_inertia * j.ang_b;
    r.k = r.inv_mass_a * j.lin_a.squaredNorm() + j.ang_a.dot(r.inv_ang_a) + r.inv_mass_b * j.lin_b.squaredNorm() +
          j.ang_b.dot(r.inv_ang_b);
    r.mass = r.k > T(0) ? T(1) / r.k : T(0);
  }

  // The impulse bounds and a spring's softness of a row (the file comment). A spring of
  // stiffness k and damping c, implicit over the step (C_{n+1} ~ C + h J u_{n+1}), asks for
  // lambda = -h k C - h (h k + c) J u_{n+1}: with J u_{n+1} = J u + K lambda that is
  // (K + gamma) lambda = -(J u + beta C / h), gamma = 1 / (h (h k + c)), beta = h k / (h k + c).
  static void bounds(Row& r, T h) {
    switch (r.j.kind) {
      case RowKind::equality: break;
      case RowKind::limit: r.lo = T(0); break;
      case RowKind::motor: r.hi = r.j.max_force * h, r.lo = -r.hi; break;
      case RowKind::spring: {
        T k = r.j.stiffness, c = r.j.damping;
        if (r.j.frequency) {  // of the row's effective mass: k = m w^2, c = 2 m zeta w
          const T omega = T(2) * std::numbers::pi_v<T> * r.j.stiffness;
          k = r.mass * omega * omega;
          c = T(2) * r.mass * r.j.damping * omega;
        }
        const T soft = h * (h * k + c);
        r.gamma = soft > T(0) ? T(1) / soft : T(0);
        r.beta = h * k + c > T(0) ? h * k / (h * k + c) : T(0);
        break;
      }
    }
  }

  T rate(const SolverBodies<T>& solver, const Row& r) const {
    const ImpulseBody<T>& A = body(solver, r.a).dyn;
    const ImpulseBody<T>& B = body(solver, r.b).dyn;
    return r.j.lin_a.dot(A.v) + r.j.ang_a.dot(A.w) + r.j.lin_b.dot(B.v) + r.j.ang_b.dot(B.w);
  }
  void apply(SolverBodies<T>& solver, const Row& r, T lambda) {
    ImpulseBody<T>& A = body(solver, r.a).dyn;
    ImpulseBody<T>& B = body(solver, r.b).dyn;
    A.v += (lambda * r.inv_mass_a) * r.j.lin_a;
    A.w += lambda * r.inv_ang_a;
    B.v += (lambda * r.inv_mass_b) * r.j.lin_b;
    B.w += lambda * r.inv_ang_b;
  }
  // A position-only correction mu along the row (the position pass's pseudo-impulse).
  void move(SolverBodies<T>& solver, const Row& r, T mu) {
    for (int side = 0; side < 2; ++side) {
      const T inv_mass = side ? r.inv_mass_b : r.inv_mass_a;
      if (!(inv_mass > T(0))) continue;
      SolverBody<T>& b = body(solver, side ? r.b : r.a);
      b.x += (mu * inv_mass) * (side ? r.j.lin_b : r.j.lin_a);
      b.R = so3_cayley<T>(Vec3<T>(mu * (side ? r.inv_ang_b : r.inv_ang_a))) * b.R;
    }
  }

  // Which islands take the RATTLE step, and their step (solve_joints_rattle.hpp).
  void choose_rattle(const BodyStore<T>& store, SolverBodies<T>& solver);
  void integrate_rattle(const StepContext<T>& step, SolverBodies<T>& solver);
  template <typename Kick, typename Rebuild, typename AddImpulses>
  bool rattle_substep(const StepContext<T>& step, SolverBodies<T>& solver, T hs, const Kick& kick, const Rebuild& rebuild,
                      const AddImpulses& add_impulses);

  // The projections onto the constraints, their factorisations, and the rows at the poses a
  // step would reach (solve_joints_projection.hpp).
  bool project(const StepContext<T>& step, SolverBodies<T>& solver, T h);
  const Row& end_direction(const SolverBodies<T>& solver, const Row& r, const JointRow<T>& at_end);
  void rows_by_body(const std::vector<std::uint32_t>& list);
  bool newton_factor(const BodyStore<T>& store, const SolverBodies<T>& solver, T h);
  bool factor();

  // The positions of a factorisation's last symbolic analysis (factor_reusing_pattern).
  struct Pattern {
    Eigen::Index size = -1;
    std::vector<std::pair<Eigen::Index, Eigen::Index>> entries;
  };

  template <typename Factorisation>
  void factor_reusing_pattern(Factorisation& solver, const Eigen::SparseMatrix<T>& matrix, Pattern& analysed) const;
  void predict(const BodyStore<T>& store, const SolverBodies<T>& solver, T h);
  void rows_at(const std::vector<Pose<T>>& at);
  void measure(const SolverBodies<T>& solver);

  JointStore<T> joints_;
  std::vector<Row> rows_;
  std::vector<Active> active_;
  std::vector<std::pair<BodyIndex, BodyIndex>> links_;
  std::vector<std::uint32_t> equality_, limits_, newton_;  // newton_: the projection's rows now
  std::vector<std::pair<BodyIndex, std::uint32_t>> by_body_;
  std::vector<Eigen::Triplet<T>> triplets_;
  Pattern lu_pattern_, ldlt_pattern_;  // of lu_ and ldlt_
  Eigen::SparseMatrix<T> K_, N_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<T>, Eigen::Lower> ldlt_;
  Eigen::SparseLU<Eigen::SparseMatrix<T>> lu_;
  Eigen::Matrix<T, Eigen::Dynamic, 1> rhs_, mu_;
  std::vector<Pose<T>> predicted_, rattle_end_;
  std::vector<JointRow<T>> predicted_rows_;
  std::vector<BodyIndex> rattle_bodies_;
  std::vector<SolverBody<T>> started_;                     // the RATTLE bodies at the step's start
  std::vector<std::pair<Vec3<T>, Vec3<T>>> started_sums_;  // the joints' impulse sums there
  LocalNumbers local_;
  std::vector<std::uint32_t> parent_;
  std::vector<unsigned char> eligible_;  // by local number (read at the roots): the island takes the RATTLE step
  Row scratch_row_{};
  SolverBody<T> ground_{};  // the static world: immovable, at the origin
  T h_{}, max_error_{}, max_angle_error_{};
  static constexpr int max_substeps = 256;  // of a RATTLE step
  int substeps_ = 0;
  bool along_end_ = false;  // the projection's fallback is on
};

static_assert(ConstraintBatch<JointSolve<double>, double>);

}  // namespace rigid::stages

#include "rigid/world/stages/solve_joints_projection.hpp"
#include "rigid/world/stages/solve_joints_rattle.hpp"
