#pragma once
/// @file
/// Sequential impulses with accumulated-impulse clamping and warm starting (Catto, "Iterative
/// Dynamics with Temporal Coherence", GDC 2005; "Fast and Simple Physics using Sequential
/// Impulses", GDC 2006; "Modeling and Solving Constraints", GDC 2009), plus a nonlinear
/// Gauss-Seidel position projection (Catto, "Solver2D", 2024 blog / Box2D v2
/// b2ContactSolver::SolvePositionConstraints) that removes penetration by moving positions
/// only, so it cannot add kinetic energy (unlike a Baumgarte velocity bias, which turns the
/// penetration into a spring that pumps energy into resting stacks).
///
/// Two passes, after Guendelman, Bridson and Fedkiw 2003 ("Nonconvex rigid bodies with
/// stacking", SIGGRAPH; collision and contact are separate steps):
///   collisions    with the velocities BEFORE this step's forces, every contact that
///                 approaches faster than the restitution threshold gets the impulse of
///                 docs/conventions.md ("The collision impulse") with its e (plus Coulomb friction within mu j), sweeping the
///                 contacts in order until none approaches that fast (or the sweep limit): a
///                 row of touching balls passes an impact down the row (Newton's cradle), which
///                 a single restitution bias per contact inside the contact solve cannot do.
///   contacts      then (after the velocity update) the resting-contact solve below, e = 0:
///                 the gravity kick of one step can never become a bounce.
/// Per contact (normal n from B towards A, docs/conventions.md "The contact convention") in the contact solve:
///   normal row    target v_rel+ = 0: dlambda = -m_n v_rel; lambda_acc = max(lambda_acc + dlambda, 0).
///   friction      two tangents t1, t2; the accumulated tangential impulse (2-vector) is
///                 clamped to the disc |lambda_t| <= mu lambda_n (Coulomb cone). The target
///                 tangential velocity is 0, or, for a pair the world has anchored (static
///                 friction anchors), the velocity that closes a fraction of the anchors'
///                 offset: the one velocity bias here, micrometres per second where it acts.
///   warm start    the accumulated impulses of the matching contact of the last step are
///                 applied first, so a resting stack starts each step already converged.
///   positions     after the position update: separation s = n.(pA - pB) at the contact's
///                 body-fixed anchors; C = clamp(beta (s + slop), -max_correction, 0);
///                 lambda = -C / K moves the two bodies apart along n (positions, orientations).
///
/// Every loop runs in the constraints' order, which the world builds deterministically. The warm
/// start, the velocity sweeps and shock propagation read the constraints' rows (contact_rows.hpp),
/// gathered once the rows and their targets are final; everything else reads the constraints.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/inlining.hpp"
#include "rigid/math/counting_sort.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/response/contact_constraint.hpp"
#include "rigid/response/contact_rows.hpp"
#include "rigid/response/impulse.hpp"
#include "rigid/response/solver_body.hpp"
#include "rigid/response/solver_settings.hpp"
#include "rigid/response/velocity_row.hpp"

namespace rigid {

/// Sequential impulses over a list of ContactConstraint (the file comment has the passes and the
/// order the world calls them in). Stateless: every member is static, the state is in the
/// constraints and the bodies.
template <Scalar T>
class ContactSolver {
 public:
  /// Fills in the geometry-dependent parts (ra, rb, tangents, the normal row; bias reset to 0;
  /// the tangential rows are prepare_friction's) of constraints whose a, b, n, local anchors,
  /// friction, restitution, separation and warm impulses are set. Velocities must be those
  /// before this step's forces.
  static void prepare(std::vector<ContactConstraint<T>>& cs, const std::vector<SolverBody<T>>& bodies,
                      const SolverSettings<T>& s) {
    for (auto& c : cs) prepare_point(c, bodies);
    (void)s;
  }

  /// prepare for one constraint.
  RIGID_KERNEL static void prepare_point(ContactConstraint<T>& c, const std::vector<SolverBody<T>>& bodies) {
    const SolverBody<T>& A = bodies[c.a];
    const SolverBody<T>& B = bodies[c.b];
    const Vec3<T> pa = c.surface_a(A.x, A.R), pb = c.surface_b(B.x, B.R);
    const Vec3<T> p = T(0.5) * (pa + pb);  // the contact point, midway
    c.ra = p - A.x;
    c.rb = p - B.x;
    tangent_basis(c.n, c.t1, c.t2);
    c.row_n = make_row(A.dyn, c.ra, B.dyn, c.rb, c.n);
    // The tangential rows wait for prepare_friction: a lone point's are at the point, a
    // manifold's only at its centroid, on its first point (the others' would never be read).
    c.bias = T(0);
  }

  /// The collision pass (see the header comment); returns the number of impulses applied.
  static std::size_t resolve_collisions(const std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                                        const SolverSettings<T>& s) {
    std::size_t applied = 0;
    for (int sweep = 0; sweep < s.collision_sweeps; ++sweep) {
      std::size_t now = 0;
      for (const auto& c : cs) now += collide_points(&c, 1, bodies[c.a].dyn, bodies[c.b].dyn, s);
      applied += now;
      if (now == 0) break;
    }
    return applied;
  }

  /// One sweep of the collision pass over the points c[0..count) of one pair; returns the
  /// number of impulses applied.
  RIGID_KERNEL static std::size_t collide_points(const ContactConstraint<T>* c, int count, ImpulseBody<T>& A, ImpulseBody<T>& B,
                                    const SolverSettings<T>& s) {
    std::size_t applied = 0;
    for (int i = 0; i < count; ++i) {
      // A speculative contact (bias < 0: its surfaces are still apart) is left to the contact
      // solve, which lets it close the gap exactly; the world makes them for plastic pairs only.
      if (c[i].bias < T(0)) continue;
      if (!(row_velocity(c[i].row_n, A, B) < -s.restitution_threshold)) continue;
      // A pair neither body of which can respond gets no impulse (j = 0): not counted, and
      // it must not keep the sweeps going.
      if (resolve_impact(A, c[i].ra, B, c[i].rb, c[i].n, c[i].restitution, c[i].friction) == T(0)) continue;
      ++applied;
    }
    return applied;
  }

  /// Applies the accumulated impulses of the last step (the warm start), manifold by manifold
  /// of `starts`, to the rows' bodies.
  static void warm_start(const ContactRows<T>& rows, std::vector<SolverBody<T>>& bodies,
                         const std::vector<std::uint32_t>& starts) {
    for (std::size_t m = 0; m + 1 < starts.size(); ++m) {
      const FrictionRows<T>& f = rows.manifolds()[m];
      warm_start_manifold(&rows.points()[starts[m]], int(starts[m + 1] - starts[m]), f, bodies[f.a].dyn,
                          bodies[f.b].dyn);
    }
  }

  /// warm_start for one manifold: the normal rows of its points c[0..count) and its friction
  /// part f, applied after its first point's normal row.
  RIGID_KERNEL static void warm_start_manifold(const NormalRow<T>* c, int count, const FrictionRows<T>& f,
                                               ImpulseBody<T>& A, ImpulseBody<T>& B) {
    for (int i = 0; i < count; ++i) {
      if (c[i].impulse_n != T(0)) apply_row(c[i].row_n, A, B, c[i].impulse_n);
      if (i != 0) continue;
      if (f.central || f.point_friction) {
        if (f.impulse_t1 != T(0)) apply_row(f.row_t1, A, B, f.impulse_t1);
        if (f.impulse_t2 != T(0)) apply_row(f.row_t2, A, B, f.impulse_t2);
      }
      if (f.central && f.impulse_twist != T(0)) apply_row(f.row_twist, A, B, f.impulse_twist);
    }
  }

  /// Marks manifolds (runs of one pair) and sets up their central friction rows; impulses of
  /// rows that no longer carry friction are dropped. Call after prepare() and after the biases
  /// are set (speculative points do not count in the friction point), before warm_start().
  static void prepare_friction(std::vector<ContactConstraint<T>>& cs, const std::vector<SolverBody<T>>& bodies,
                               const std::vector<std::uint32_t>& starts) {
    if (!starts.empty()) prepare_friction(cs, bodies, starts, 0, starts.size() - 1);
  }
  /// prepare_friction for the manifolds [m0, m1) of starts (each touches only its own rows).
  RIGID_KERNEL static void prepare_friction(std::vector<ContactConstraint<T>>& cs, const std::vector<SolverBody<T>>& bodies,
                               const std::vector<std::uint32_t>& starts, std::size_t m0, std::size_t m1) {
    for (std::size_t m = m0; m < m1; ++m) {
      const std::uint32_t f = starts[m], l = starts[m + 1];
      const auto count = l - f;
      ContactConstraint<T>& c = cs[f];
      const ImpulseBody<T>& A = bodies[c.a].dyn;
      const ImpulseBody<T>& B = bodies[c.b].dyn;
      if (count < 2) {
        c.central = false;
        c.point_friction = true;
        c.impulse_twist = T(0);  // a single point has no twist row
        c.row_t1 = make_row(A, c.ra, B, c.rb, c.t1);
        c.row_t2 = make_row(A, c.ra, B, c.rb, c.t2);
        continue;
      }
      // The friction point: the centroid of the points that touch (bias 0), or of all if none
      // does. A speculative point (bias < 0) carries no load, and a tilted face resting on its
      // near edge must not get its friction at the centre of the face.
      std::uint32_t touching = 0;
      for (std::uint32_t k = f; k < l; ++k) touching += !(cs[k].bias < T(0));
      const auto counts = [&](std::uint32_t k) { return touching == 0 || !(cs[k].bias < T(0)); };
      Vec3<T> centroid = Vec3<T>::Zero();
      for (std::uint32_t k = f; k < l; ++k)
        if (counts(k)) centroid += cs[k].ra;
      const T used = T(touching == 0 ? count : touching);
      centroid /= used;  // relative to A's centre
      const Vec3<T> xa_to_xb = c.ra - c.rb;  // xB - xA
      c.rca = centroid;
      c.rcb = centroid - xa_to_xb;
      T radius = 0;
      for (std::uint32_t k = f; k < l; ++k) {
        const Vec3<T> d = cs[k].ra - centroid;
        if (counts(k)) radius += (d - c.n.dot(d) * c.n).norm();
        if (k > f) {
          cs[k].central = false;
          cs[k].point_friction = false;
          cs[k].impulse_t1 = cs[k].impulse_t2 = cs[k].impulse_twist = T(0);
        }
      }
      c.twist_radius = radius / used;
      c.central = true;
      c.point_friction = false;
      c.row_t1 = make_row(A, c.rca, B, c.rcb, c.t1);
      c.row_t2 = make_row(A, c.rca, B, c.rcb, c.t2);
      c.row_twist = make_twist_row(A, B, c.n);
    }
  }

  /// Which bodies an update may move: the shock pass freezes the lower side of a contact.
  struct Movable {
    ///@{
    bool a = true, b = true;  ///< body a, body b may move
    ///@}
  };

  /// 1 / (the row's J M^-1 J^T over the bodies that move), 0 if neither can (kg).
  static T row_mass(const VelocityRow<T>& r, Movable mv) {
    if (mv.a && mv.b) return r.mass;
    return inverse_mass_of((mv.a ? r.k_a : T(0)) + (mv.b ? r.k_b : T(0)));
  }

  /// apply_row on the bodies that move only.
  static void push_row(const VelocityRow<T>& r, ImpulseBody<T>& A, ImpulseBody<T>& B, T lambda, Movable mv) {
    if (mv.a) {
      A.v += (A.inv_mass * lambda) * r.lin;
      A.w += lambda * r.inv_ang_a;
    }
    if (mv.b) {
      B.v -= (B.inv_mass * lambda) * r.lin;
      B.w -= lambda * r.inv_ang_b;
    }
  }

  /// The friction rows of one manifold (central) or one point, bounded by mu * normal_sum: both
  /// tangents from the same relative velocity, then the 2-vector clamped to the Coulomb disc.
  static void solve_manifold_friction(FrictionRows<T>& c, ImpulseBody<T>& A, ImpulseBody<T>& B, T normal_sum,
                                      Movable mv) {
    if (!(c.friction > T(0))) return;
    if (!c.central && !c.point_friction) return;
    const T old1 = c.impulse_t1, old2 = c.impulse_t2;
    T new1 = old1 - row_mass(c.row_t1, mv) * (row_velocity(c.row_t1, A, B) - c.bias_t1);
    T new2 = old2 - row_mass(c.row_t2, mv) * (row_velocity(c.row_t2, A, B) - c.bias_t2);
    const T max_t = c.friction * normal_sum;
    const T len2 = new1 * new1 + new2 * new2;
    if (len2 > max_t * max_t) {
      const T scale = max_t / std::sqrt(len2);
      new1 *= scale;
      new2 *= scale;
    }
    c.impulse_t1 = new1;
    c.impulse_t2 = new2;
    push_row(c.row_t1, A, B, new1 - old1, mv);
    push_row(c.row_t2, A, B, new2 - old2, mv);
    if (c.central) {
      const T max_twist = max_t * c.twist_radius;
      const T old = c.impulse_twist;
      c.impulse_twist =
          std::clamp(old - row_mass(c.row_twist, mv) * row_velocity(c.row_twist, A, B), -max_twist, max_twist);
      push_row(c.row_twist, A, B, c.impulse_twist - old, mv);
    }
  }

  using Mat4 = Eigen::Matrix<T, 4, 4>;  ///< a manifold's normal-row block (up to max_block points)
  using Vec4 = Eigen::Matrix<T, 4, 1>;  ///< one value per point of a block
  static constexpr int max_block = 4;   ///< manifolds of 2 to this many points are solved as one block

  /// The normal rows' coupling K_ij = J_i M^-1 J_j^T of one manifold (2 to 4 points of one pair)
  /// over the bodies that move, inverted in regularised form (K + eps_K E)^-1 and padded with
  /// zeros. Four coplanar points on a rigid pair constrain only 3 motions, so K is singular. The
  /// residual v_n = J u the block acts on lies in the range of K (the rows of J span it), where
  /// the regularised inverse is the pseudo-inverse to a relative O(eps_K / lambda_min): the
  /// least-norm impulses, symmetric for a symmetric manifold (a box lying flat gets four equal
  /// corner impulses). eps_K = sqrt(machine eps) times the mean diagonal balances that error
  /// against the round-off the inverse amplifies along the null direction (both ~1e-8 in double),
  /// and the solver's iterations remove what is left. This is Box2D's two-point block solver
  /// (b2ContactSolver, by enumeration) carried to four points, the all-points-active case only;
  /// K + eps_K E is positive definite, so a Cholesky factor does (no eigen-decomposition).
  template <typename Point>
  static Mat4 block_inverse(const Point* c, int count, const ImpulseBody<T>& A, const ImpulseBody<T>& B, Movable mv) {
    const T inv_mass = (mv.a ? A.inv_mass : T(0)) + (mv.b ? B.inv_mass : T(0));
    Mat4 K = Mat4::Zero();
    T trace = T(0);
    for (int i = 0; i < count; ++i) {
      const VelocityRow<T>& ri = c[i].row_n;
      for (int j = 0; j <= i; ++j) {
        const VelocityRow<T>& rj = c[j].row_n;
        K(i, j) = inv_mass * ri.lin.dot(rj.lin) + (mv.a ? ri.ang_a.dot(rj.inv_ang_a) : T(0)) +
                  (mv.b ? ri.ang_b.dot(rj.inv_ang_b) : T(0));
      }
      trace += K(i, i);
    }
    const T reg = std::sqrt(std::numeric_limits<T>::epsilon()) * trace / T(count);
    if (!(reg > T(0))) return Mat4::Zero();  // neither body can move
    Mat4 L = Mat4::Zero();  // K + reg E = L L^T, lower triangle of K read
    for (int j = 0; j < count; ++j) {
      T d = K(j, j) + reg;
      for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
      L(j, j) = std::sqrt(d);
      for (int i = j + 1; i < count; ++i) {
        T v = K(i, j);
        for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
        L(i, j) = v / L(j, j);
      }
    }
    Mat4 Li = Mat4::Zero();  // L^-1, lower triangular
    for (int j = 0; j < count; ++j) {
      Li(j, j) = T(1) / L(j, j);
      for (int i = j + 1; i < count; ++i) {
        T v = T(0);
        for (int k = j; k < i; ++k) v -= L(i, k) * Li(k, j);
        Li(i, j) = v / L(i, i);
      }
    }
    Mat4 inv = Mat4::Zero();  // (L L^T)^-1 = L^-T L^-1
    for (int i = 0; i < count; ++i)
      for (int j = 0; j <= i; ++j) {
        T v = T(0);
        for (int k = i; k < count; ++k) v += Li(k, i) * Li(k, j);
        inv(i, j) = inv(j, i) = v;
      }
    return inv;
  }

  /// One block update of the normal impulses acc(i) of a manifold; false (nothing changed) if
  /// the least-norm solution would make an impulse negative (the caller then goes point by point).
  template <typename Acc>
  static bool block_normal(NormalRow<T>* c, int count, ImpulseBody<T>& A, ImpulseBody<T>& B, const Mat4& inv,
                           Movable mv, Acc&& acc) {
    Vec4 vn = Vec4::Zero();
    for (int i = 0; i < count; ++i) vn[i] = row_velocity(c[i].row_n, A, B) - c[i].bias;
    const Vec4 d = -(inv * vn);
    for (int i = 0; i < count; ++i)
      if (acc(i) + d[i] < T(0)) return false;
    for (int i = 0; i < count; ++i) {
      acc(i) += d[i];
      push_row(c[i].row_n, A, B, d[i], mv);
    }
    return true;
  }

  /// Whether a manifold's normal targets are those of one rigid motion, as the block solve
  /// assumes: all touching (target 0) or all speculative (-gap / h, affine across a flat face).
  /// A face touching along one edge with its far edge speculative mixes the two; its targets
  /// then leave the range of K, whose regularised inverse would amplify that part by 1 / eps_K,
  /// so such a manifold is solved point by point.
  static bool one_target_kind(const NormalRow<T>* c, int count) {
    const bool speculative = c[0].bias < T(0);
    for (int i = 1; i < count; ++i)
      if ((c[i].bias < T(0)) != speculative) return false;
    return true;
  }

  /// Manifolds: runs of constraints of the same pair (the world keeps them contiguous).
  static void find_manifolds(const std::vector<ContactConstraint<T>>& cs, std::vector<std::uint32_t>& starts) {
    starts.clear();
    for (std::uint32_t i = 0; i < cs.size(); ++i)
      if (i == 0 || cs[i].a != cs[i - 1].a || cs[i].b != cs[i - 1].b) starts.push_back(i);
    starts.push_back(static_cast<std::uint32_t>(cs.size()));
  }

  /// Inverts the normal block (block_inverse) of every manifold of 2 to max_block points into
  /// blocks, one per manifold of starts.
  static void prepare_blocks(const std::vector<ContactConstraint<T>>& cs, const std::vector<SolverBody<T>>& bodies,
                             const std::vector<std::uint32_t>& starts, std::vector<Mat4>& blocks) {
    blocks.resize(starts.empty() ? 0 : starts.size() - 1);
    prepare_blocks(cs, bodies, starts, blocks, 0, blocks.size());
  }
  /// prepare_blocks for the manifolds [m0, m1) of starts, into blocks already sized.
  RIGID_KERNEL static void prepare_blocks(const std::vector<ContactConstraint<T>>& cs, const std::vector<SolverBody<T>>& bodies,
                             const std::vector<std::uint32_t>& starts, std::vector<Mat4>& blocks, std::size_t m0,
                             std::size_t m1) {
    for (std::size_t m = m0; m < m1; ++m) {
      const int count = int(starts[m + 1] - starts[m]);
      const auto& c = cs[starts[m]];
      if (count >= 2 && count <= max_block)
        blocks[m] = block_inverse(&c, count, bodies[c.a].dyn, bodies[c.b].dyn, Movable{});
    }
  }

  /// The contact solve: `iterations` sweeps over the manifolds of starts, each its friction
  /// then its normal rows (as one block where blocks has one and its targets allow).
  static void solve_velocities(ContactRows<T>& rows, std::vector<SolverBody<T>>& bodies, int iterations,
                               const std::vector<std::uint32_t>& starts, const std::vector<Mat4>& blocks) {
    for (int it = 0; it < iterations; ++it) {
      for (std::size_t m = 0; m + 1 < starts.size(); ++m) {
        FrictionRows<T>& f = rows.manifolds()[m];
        const std::uint32_t first = starts[m];
        solve_manifold(&rows.points()[first], int(starts[m + 1] - first), f, bodies[f.a].dyn, bodies[f.b].dyn,
                       blocks[m]);
      }
    }
  }

  /// One sweep of the contact solve over one manifold, the normal rows of its points
  /// c[0..count) and its friction part f: the friction, then the normal rows (as one block,
  /// the block inverse of prepare_blocks, where the manifold has one and its targets allow).
  RIGID_KERNEL static void solve_manifold(NormalRow<T>* c, int count, FrictionRows<T>& f, ImpulseBody<T>& A,
                                          ImpulseBody<T>& B, const Mat4& block) {
    T normal_sum = 0;
    for (int i = 0; i < count; ++i) normal_sum += c[i].impulse_n;
    solve_manifold_friction(f, A, B, normal_sum, Movable{});
    if (count >= 2 && count <= max_block && one_target_kind(c, count) &&
        block_normal(c, count, A, B, block, Movable{}, [&](int i) -> T& { return c[i].impulse_n; }))
      return;
    for (int i = 0; i < count; ++i) {
      const T old = c[i].impulse_n;
      c[i].impulse_n = std::max(old + c[i].row_n.mass * (c[i].bias - row_velocity(c[i].row_n, A, B)), T(0));  // bias = 0: resting
      apply_row(c[i].row_n, A, B, c[i].impulse_n - old);
    }
  }

  /// Shock propagation (Guendelman, Bridson, Fedkiw 2003, §7), a last contact pass: bodies are
  /// ranked by their contact distance from immovable ones (level 0: static, kinematic, asleep;
  /// `level` of a body not connected to any is -1 and it is left out), and level by level,
  /// lowest first, each level's contacts are solved with the bodies of lower levels frozen
  /// (infinite mass). A body then cannot sink into the one under it whatever the iteration
  /// count left over in the stack below, which is what lets a tall stack stand still: plain
  /// Gauss-Seidel needs O(levels^2) iterations from a cold start. The pass continues the
  /// accumulated impulses (total normal impulse >= 0, friction within mu times it), so the
  /// next step warm-starts from what the stack needed. It runs on the rows of the velocity
  /// sweeps (their manifolds cut at `starts`); `order`, `level_counts` and `blocks` are
  /// scratch, and `order` is left holding the level-sorted manifolds solve_positions' last
  /// pass takes.
  static void shock_propagation(ContactRows<T>& rows, std::vector<SolverBody<T>>& bodies, const std::vector<int>& level,
                                int iterations, const std::vector<std::uint32_t>& starts,
                                std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& level_counts,
                                std::vector<Mat4>& blocks) {
    const std::vector<FrictionRows<T>>& ms = rows.manifolds();
    auto key = [&](std::uint32_t m) { return std::max(level[ms[m].a], level[ms[m].b]); };
    // The manifolds by level, in manifold order within one: a counting sort, levels being below
    // the body count (a comparison sort of this list was 2 % of a 10 648-sphere pile's step).
    // Level 0 (nothing to propagate) and unlevelled pairs are left out.
    const std::size_t manifolds = starts.empty() ? 0 : starts.size() - 1;
    stable_counting_sort(
        manifolds, [](std::size_t m) { return static_cast<std::uint32_t>(m); },
        [&](std::uint32_t m) { return level[ms[m].a] >= 0 && level[ms[m].b] >= 0 && key(m) > 0 ? key(m) : -1; },
        level_counts, order);
    blocks.resize(order.size());
    std::size_t first = 0;
    while (first < order.size()) {
      const int L = key(order[first]);
      std::size_t last = first;
      while (last < order.size() && key(order[last]) == L) ++last;
      auto movable = [&](const FrictionRows<T>& f) { return Movable{level[f.a] >= L, level[f.b] >= L}; };
      for (std::size_t k = first; k < last; ++k) {
        const std::uint32_t m = order[k], f = starts[m];
        const int count = int(starts[m + 1] - f);
        if (count >= 2 && count <= max_block)
          blocks[k] = block_inverse(&rows.points()[f], count, bodies[ms[m].a].dyn, bodies[ms[m].b].dyn, movable(ms[m]));
      }
      for (int it = 0; it < iterations; ++it) {
        for (std::size_t k = first; k < last; ++k) {
          const std::uint32_t m = order[k], f = starts[m];
          FrictionRows<T>& fr = rows.manifolds()[m];
          shock_manifold(&rows.points()[f], int(starts[m + 1] - f), fr, bodies[fr.a].dyn, bodies[fr.b].dyn, blocks[k],
                         movable(fr));
        }
      }
      first = last;
    }
  }

  /// One sweep of shock propagation over one manifold (the normal rows of its points
  /// c[0..count), its friction part f), the bodies mv leaves out frozen, with the manifold's
  /// block inverse over the bodies that move.
  RIGID_KERNEL static void shock_manifold(NormalRow<T>* c, int count, FrictionRows<T>& f, ImpulseBody<T>& A,
                                          ImpulseBody<T>& B, const Mat4& block, Movable mv) {
    T normal_sum = 0;
    for (int i = 0; i < count; ++i) normal_sum += c[i].impulse_n;
    solve_manifold_friction(f, A, B, normal_sum, mv);
    if (count >= 2 && count <= max_block && one_target_kind(c, count) &&
        block_normal(c, count, A, B, block, mv, [&](int i) -> T& { return c[i].impulse_n; }))
      return;
    for (int i = 0; i < count; ++i) {
      const T mass = row_mass(c[i].row_n, mv);
      if (!(mass > T(0))) continue;
      T& acc = c[i].impulse_n;
      const T old = acc;
      acc = std::max(old + mass * (c[i].bias - row_velocity(c[i].row_n, A, B)), T(0));
      push_row(c[i].row_n, A, B, acc - old, mv);
    }
  }

  /// Nonlinear Gauss-Seidel on positions; returns the largest penetration left (>= 0).
  ///
  /// With `level` (compute_levels' ranks), `order` (the level-sorted manifolds shock_propagation
  /// left in its scratch) and `starts`, a last pass does for positions what that pass does for
  /// velocities, where Gauss-Seidel is slow: a contact whose upper body is more than
  /// `shock_mass_ratio` times heavier than its lower one is corrected with the lower body
  /// frozen, level by level, lowest first.
  /// Gauss-Seidel moves the two bodies in inverse proportion to their masses, so a heavy box
  /// pressed into a light one mostly pushes the light one into the ground, which pushes it
  /// back: at 1000:1 the penetration takes ~1000 sweeps to leave; frozen from below, one.
  /// Between comparable masses Gauss-Seidel converges, and freezing the lower body only
  /// biases it (measured: a 10-layer pyramid of equal cubes creeps 0.65 m in 30 s with the
  /// pass on every contact, 2.3 cm without).
  static T solve_positions(const std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                           const SolverSettings<T>& s, const std::vector<int>* level = nullptr,
                           const std::vector<std::uint32_t>* order = nullptr,
                           const std::vector<std::uint32_t>* starts = nullptr);

  /// The level-by-level pass of solve_positions over the manifolds of `order` (the file
  /// comment of solve_positions), after its sweeps.
  static void shock_positions(const std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                              const SolverSettings<T>& s, const std::vector<int>& level,
                              const std::vector<std::uint32_t>& order, const std::vector<std::uint32_t>& starts);

  /// One sweep of the position projection over the points c[0..count) of one pair; true if
  /// any point was corrected. Moves only the bodies that can move (reads the others' poses).
  static bool project_points(const ContactConstraint<T>* c, int count, std::vector<SolverBody<T>>& bodies,
                             const SolverSettings<T>& s);

  /// The penetration left at the points c[0..count) (m; the largest, >= 0).
  RIGID_KERNEL static T penetration_of(const ContactConstraint<T>* c, int count, const std::vector<SolverBody<T>>& bodies);

 private:
  static T inverse_mass_of(T k) { return k > T(0) ? T(1) / k : T(0); }

  // One position correction of one contact (a fraction baumgarte of its penetration beyond
  // the slop, at most max_correction) by a pseudo-impulse along n on the bodies that may
  // move; false if there was nothing to correct.
  RIGID_KERNEL static bool project_out(const ContactConstraint<T>& c, SolverBody<T>& A, SolverBody<T>& B, const SolverSettings<T>& s,
                          Movable mv);
};

}  // namespace rigid

#include "rigid/response/contact_positions.hpp"  // the position pass's members, defined out of the class
