#pragma once
// Sequential impulses with accumulated-impulse clamping and warm starting (Catto, "Iterative
// Dynamics with Temporal Coherence", GDC 2005; "Fast and Simple Physics using Sequential
// Impulses", GDC 2006; "Modeling and Solving Constraints", GDC 2009), plus a nonlinear
// Gauss-Seidel position projection (Catto, "Solver2D", 2024 blog / Box2D v2
// b2ContactSolver::SolvePositionConstraints) that removes penetration by moving positions
// only, so it cannot add kinetic energy (unlike a Baumgarte velocity bias, which turns the
// penetration into a spring that pumps energy into resting stacks).
//
// Two passes, after Guendelman, Bridson and Fedkiw 2003 ("Nonconvex rigid bodies with
// stacking", SIGGRAPH; collision and contact are separate steps):
//   collisions    with the velocities BEFORE this step's forces, every contact that
//                 approaches faster than the restitution threshold gets the impulse of
//                 DESIGN.md §2 with its e (plus Coulomb friction within mu j), sweeping the
//                 contacts in order until none approaches that fast (or the sweep limit): a
//                 row of touching balls passes an impact down the row (Newton's cradle), which
//                 a single restitution bias per contact inside the contact solve cannot do.
//   contacts      then (after the velocity update) the resting-contact solve below, e = 0:
//                 the gravity kick of one step can never become a bounce.
// Per contact (normal n from B towards A, DESIGN.md §2) in the contact solve:
//   normal row    target v_rel+ = 0: dlambda = -m_n v_rel; lambda_acc = max(lambda_acc + dlambda, 0).
//   friction      two tangents t1, t2; the accumulated tangential impulse (2-vector) is
//                 clamped to the disc |lambda_t| <= mu lambda_n (Coulomb cone).
//   warm start    the accumulated impulses of the matching contact of the last step are
//                 applied first, so a resting stack starts each step already converged.
//   positions     after the position update: separation s = n.(pA - pB) at the contact's
//                 body-fixed anchors; C = clamp(beta (s + slop), -max_correction, 0);
//                 lambda = -C / K moves the two bodies apart along n (positions, orientations).
//
// Every loop runs in the constraints' order, which the world builds deterministically.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/math/symmetric_eigen.hpp"
#include "rigid/response/impulse.hpp"

namespace rigid {

template <Scalar T>
struct SolverBody {
  ImpulseBody<T> dyn;                      // inverse mass / inertia, velocities
  Vec3<T> x = Vec3<T>::Zero();             // centre of mass (moved by the position pass)
  Mat3<T> R = Mat3<T>::Identity();         // orientation (moved by the position pass)
};

template <Scalar T>
struct ContactConstraint {
  BodyId a{}, b{};                         // body indices, n from b towards a
  Vec3<T> n = Vec3<T>::UnitZ(), t1 = Vec3<T>::UnitX(), t2 = Vec3<T>::UnitY();  // world unit vectors
  Vec3<T> ra = Vec3<T>::Zero(), rb = Vec3<T>::Zero();  // contact point minus centres of mass (world)
  Vec3<T> local_a = Vec3<T>::Zero(), local_b = Vec3<T>::Zero();  // surface points in each body's frame
  T mass_n{}, mass_t1{}, mass_t2{};        // effective masses 1 / K
  T bias{};                                // target normal velocity
  T friction{}, restitution{};
  T depth{};                               // at detection
  T impulse_n{}, impulse_t1{}, impulse_t2{};  // accumulated
  T approach{};                            // v_rel- (before this step's forces)
  // Friction of a manifold (2+ points of one pair) acts once, at the centroid of its points,
  // on the first constraint of the run: two tangential rows and a twist row about n, bounded
  // by mu times the manifold's total normal impulse (and mu * that * twist_radius). Per-point
  // friction on a flat face fights itself in Gauss-Seidel (the corners' tangential impulses
  // twist against each other and use up the Coulomb disc: a box on a slope then slid 2.5 %
  // too fast); the central form is the one of Catto's and Gregorius' manifold solvers.
  bool central = false;                    // this row carries its manifold's friction
  bool point_friction = true;              // false for the other rows of a manifold
  Vec3<T> rca = Vec3<T>::Zero(), rcb = Vec3<T>::Zero();  // centroid minus centres of mass
  T mass_twist{}, twist_radius{}, impulse_twist{};
  std::uint32_t manifold_count = 1;
};

template <Scalar T>
struct SolverSettings {
  int velocity_iterations = 10;
  int position_iterations = 4;
  T restitution_threshold = T(0.1);  // m/s: slower impacts are plastic (resting contact)
  int collision_sweeps = 16;
  int shock_iterations = 4;          // per level of the shock-propagation pass (0: off)         // collision pass: sweeps over the contacts at most
  T baumgarte = T(0.2);              // fraction of the penetration removed per position iteration
  T linear_slop = std::max(T(2e-6), T(256) * std::numeric_limits<T>::epsilon());  // m
  T max_correction = T(0.2);         // m per position iteration
};

// An orthonormal pair spanning the plane orthogonal to the unit n, chosen from n alone
// (so the same normal always gets the same tangents: warm-started friction stays meaningful).
template <Scalar T>
void tangent_basis(const Vec3<T>& n, Vec3<T>& t1, Vec3<T>& t2) {
  if (std::abs(n.x()) < T(0.57735)) t1 = Vec3<T>(T(0), n.z(), -n.y());  // n x e_x
  else t1 = Vec3<T>(-n.z(), T(0), n.x());                               // e_y x n
  t1.normalize();
  t2 = n.cross(t1);
}

template <Scalar T>
class ContactSolver {
 public:
  // Fills in the geometry-dependent parts (ra, rb, effective masses, tangents, restitution
  // bias) of constraints whose a, b, n, local anchors, friction, restitution, depth and warm
  // impulses are set. Velocities must be those before this step's forces.
  static void prepare(std::vector<ContactConstraint<T>>& cs, const std::vector<SolverBody<T>>& bodies,
                      const SolverSettings<T>& s) {
    for (auto& c : cs) {
      const SolverBody<T>& A = bodies[c.a];
      const SolverBody<T>& B = bodies[c.b];
      const Vec3<T> pa = A.x + A.R * c.local_a, pb = B.x + B.R * c.local_b;
      const Vec3<T> p = T(0.5) * (pa + pb);  // the contact point, midway
      c.ra = p - A.x;
      c.rb = p - B.x;
      tangent_basis(c.n, c.t1, c.t2);
      c.mass_n = inverse_mass_of(inverse_effective_mass(A.dyn, c.ra, B.dyn, c.rb, c.n));
      c.mass_t1 = inverse_mass_of(inverse_effective_mass(A.dyn, c.ra, B.dyn, c.rb, c.t1));
      c.mass_t2 = inverse_mass_of(inverse_effective_mass(A.dyn, c.ra, B.dyn, c.rb, c.t2));
      c.approach = c.n.dot(relative_velocity(A.dyn, c.ra, B.dyn, c.rb));
      c.bias = T(0);
    }
    (void)s;
  }

  // The collision pass (see the header comment); returns the number of impulses applied.
  static std::size_t resolve_collisions(const std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                                        const SolverSettings<T>& s) {
    std::size_t applied = 0;
    for (int sweep = 0; sweep < s.collision_sweeps; ++sweep) {
      bool any = false;
      for (const auto& c : cs) {
        ImpulseBody<T>& A = bodies[c.a].dyn;
        ImpulseBody<T>& B = bodies[c.b].dyn;
        const T vn = c.n.dot(relative_velocity(A, c.ra, B, c.rb));
        if (!(vn < -s.restitution_threshold)) continue;
        resolve_impact(A, c.ra, B, c.rb, c.n, c.restitution, c.friction);
        any = true;
        ++applied;
      }
      if (!any) break;
    }
    return applied;
  }

  static void warm_start(const std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies) {
    for (const auto& c : cs) {
      ImpulseBody<T>& A = bodies[c.a].dyn;
      ImpulseBody<T>& B = bodies[c.b].dyn;
      if (c.impulse_n != T(0)) apply_impulse(A, c.ra, B, c.rb, Vec3<T>(c.impulse_n * c.n));
      const Vec3<T> F = c.impulse_t1 * c.t1 + c.impulse_t2 * c.t2;
      if (c.central) {
        apply_impulse(A, c.rca, B, c.rcb, F);
        apply_twist(A, B, c.n, c.impulse_twist);
      } else if (c.point_friction) {
        apply_impulse(A, c.ra, B, c.rb, F);
      }
    }
  }

  static void apply_twist(ImpulseBody<T>& A, ImpulseBody<T>& B, const Vec3<T>& n, T tau) {
    if (tau == T(0)) return;
    A.w += A.inv_inertia * (tau * n);
    B.w -= B.inv_inertia * (tau * n);
  }

  // Marks manifolds (runs of one pair) and sets up their central friction rows; impulses of
  // rows that no longer carry friction are dropped. Call after prepare(), before warm_start().
  static void prepare_friction(std::vector<ContactConstraint<T>>& cs, const std::vector<SolverBody<T>>& bodies,
                               const std::vector<std::uint32_t>& starts) {
    for (std::size_t m = 0; m + 1 < starts.size(); ++m) {
      const std::uint32_t f = starts[m], l = starts[m + 1];
      const auto count = l - f;
      ContactConstraint<T>& c = cs[f];
      c.manifold_count = count;
      if (count < 2) {
        c.central = false;
        c.point_friction = true;
        continue;
      }
      const ImpulseBody<T>& A = bodies[c.a].dyn;
      const ImpulseBody<T>& B = bodies[c.b].dyn;
      Vec3<T> centroid = Vec3<T>::Zero();
      for (std::uint32_t k = f; k < l; ++k) centroid += cs[k].ra;
      centroid /= T(count);  // relative to A's centre
      const Vec3<T> xa_to_xb = c.ra - c.rb;  // xB - xA
      c.rca = centroid;
      c.rcb = centroid - xa_to_xb;
      T radius = 0;
      for (std::uint32_t k = f; k < l; ++k) {
        const Vec3<T> d = cs[k].ra - centroid;
        radius += (d - c.n.dot(d) * c.n).norm();
        if (k > f) {
          cs[k].central = false;
          cs[k].point_friction = false;
          cs[k].impulse_t1 = cs[k].impulse_t2 = cs[k].impulse_twist = T(0);
        }
      }
      c.twist_radius = radius / T(count);
      c.central = true;
      c.point_friction = false;
      c.mass_t1 = inverse_mass_of(inverse_effective_mass(A, c.rca, B, c.rcb, c.t1));
      c.mass_t2 = inverse_mass_of(inverse_effective_mass(A, c.rca, B, c.rcb, c.t2));
      c.mass_twist = inverse_mass_of(c.n.dot(A.inv_inertia * c.n) + c.n.dot(B.inv_inertia * c.n));
    }
  }

  // The friction rows of one manifold (central) or one point, bounded by mu * normal_sum.
  // With `fresh_masses` the effective masses are recomputed for the bodies given (the shock
  // pass freezes one side).
  static void solve_manifold_friction(ContactConstraint<T>& c, ImpulseBody<T>& A, ImpulseBody<T>& B, T normal_sum,
                                      bool fresh_masses) {
    if (!(c.friction > T(0))) return;
    if (!c.central && !c.point_friction) return;
    const Vec3<T>& ra = c.central ? c.rca : c.ra;
    const Vec3<T>& rb = c.central ? c.rcb : c.rb;
    const T m1 = fresh_masses ? inverse_mass_of(inverse_effective_mass(A, ra, B, rb, c.t1)) : c.mass_t1;
    const T m2 = fresh_masses ? inverse_mass_of(inverse_effective_mass(A, ra, B, rb, c.t2)) : c.mass_t2;
    const Vec3<T> dv = relative_velocity(A, ra, B, rb);
    const T old1 = c.impulse_t1, old2 = c.impulse_t2;
    T new1 = old1 - m1 * dv.dot(c.t1);
    T new2 = old2 - m2 * dv.dot(c.t2);
    const T max_t = c.friction * normal_sum;
    const T len2 = new1 * new1 + new2 * new2;
    if (len2 > max_t * max_t) {
      const T scale = max_t / std::sqrt(len2);
      new1 *= scale;
      new2 *= scale;
    }
    c.impulse_t1 = new1;
    c.impulse_t2 = new2;
    apply_impulse(A, ra, B, rb, Vec3<T>((new1 - old1) * c.t1 + (new2 - old2) * c.t2));
    if (c.central) {
      const T mt = fresh_masses ? inverse_mass_of(c.n.dot(A.inv_inertia * c.n) + c.n.dot(B.inv_inertia * c.n)) : c.mass_twist;
      const T spin = c.n.dot(A.w - B.w);
      const T max_twist = max_t * c.twist_radius;
      const T old = c.impulse_twist;
      c.impulse_twist = std::clamp(old - mt * spin, -max_twist, max_twist);
      apply_twist(A, B, c.n, c.impulse_twist - old);
    }
  }

  using Mat4 = Eigen::Matrix<T, 4, 4>;
  using Vec4 = Eigen::Matrix<T, 4, 1>;
  static constexpr int max_block = 4;

  // The pseudo-inverse of the normal rows' coupling matrix K_ij = n.(dv at i per unit impulse
  // at j) of one manifold (2 to 4 points of one pair), padded with the identity. Four coplanar
  // points on a rigid pair constrain only 3 motions, so K is singular: the pseudo-inverse picks
  // the least-norm impulses, which are symmetric for a symmetric manifold (a box lying flat
  // gets four equal corner impulses). This is the block solver of Box2D (b2ContactSolver, two
  // points, by enumeration) carried to up to four points, the all-points-active case only.
  static Mat4 block_pinv(const ContactConstraint<T>* c, int count, const ImpulseBody<T>& A, const ImpulseBody<T>& B) {
    Mat4 K = Mat4::Identity();
    for (int i = 0; i < count; ++i) {
      const Vec3<T> cai = c[i].ra.cross(c[i].n), cbi = c[i].rb.cross(c[i].n);
      for (int j = 0; j < count; ++j) {
        const Vec3<T> caj = c[j].ra.cross(c[j].n), cbj = c[j].rb.cross(c[j].n);
        K(i, j) = (A.inv_mass + B.inv_mass) * c[i].n.dot(c[j].n) + cai.dot(A.inv_inertia * caj) + cbi.dot(B.inv_inertia * cbj);
      }
    }
    const auto eig = symmetric_eigen(K);
    const T cut = eig.values.cwiseAbs().maxCoeff() * T(1e3) * std::numeric_limits<T>::epsilon();
    Vec4 inv;
    for (int k = 0; k < 4; ++k) inv[k] = eig.values[k] > cut ? T(1) / eig.values[k] : T(0);
    return eig.vectors * inv.asDiagonal() * eig.vectors.transpose();
  }

  // One block update of the normal impulses acc(i) of a manifold; false (nothing changed) if
  // the least-norm solution would make an impulse negative (the caller then goes point by point).
  template <typename Acc>
  static bool block_normal(ContactConstraint<T>* c, int count, ImpulseBody<T>& A, ImpulseBody<T>& B, const Mat4& pinv,
                           Acc&& acc) {
    Vec4 vn = Vec4::Zero();
    for (int i = 0; i < count; ++i) vn[i] = c[i].n.dot(relative_velocity(A, c[i].ra, B, c[i].rb)) - c[i].bias;
    const Vec4 d = -(pinv * vn);
    for (int i = 0; i < count; ++i)
      if (acc(i) + d[i] < T(0)) return false;
    for (int i = 0; i < count; ++i) {
      acc(i) += d[i];
      apply_impulse(A, c[i].ra, B, c[i].rb, Vec3<T>(d[i] * c[i].n));
    }
    return true;
  }

  // Manifolds: runs of constraints of the same pair (the world keeps them contiguous).
  static void find_manifolds(const std::vector<ContactConstraint<T>>& cs, std::vector<std::uint32_t>& starts) {
    starts.clear();
    for (std::uint32_t i = 0; i < cs.size(); ++i)
      if (i == 0 || cs[i].a != cs[i - 1].a || cs[i].b != cs[i - 1].b) starts.push_back(i);
    starts.push_back(static_cast<std::uint32_t>(cs.size()));
  }

  static void prepare_blocks(const std::vector<ContactConstraint<T>>& cs, const std::vector<SolverBody<T>>& bodies,
                             const std::vector<std::uint32_t>& starts, std::vector<Mat4>& pinvs) {
    pinvs.resize(starts.empty() ? 0 : starts.size() - 1);
    for (std::size_t m = 0; m + 1 < starts.size(); ++m) {
      const int count = int(starts[m + 1] - starts[m]);
      if (count >= 2 && count <= max_block)
        pinvs[m] = block_pinv(&cs[starts[m]], count, bodies[cs[starts[m]].a].dyn, bodies[cs[starts[m]].b].dyn);
    }
  }

  static void solve_velocities(std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                               int iterations, const std::vector<std::uint32_t>& starts, const std::vector<Mat4>& pinvs) {
    for (int it = 0; it < iterations; ++it) {
      for (std::size_t m = 0; m + 1 < starts.size(); ++m) {
        const std::uint32_t first = starts[m], last = starts[m + 1];
        const int count = int(last - first);
        ImpulseBody<T>& A = bodies[cs[first].a].dyn;
        ImpulseBody<T>& B = bodies[cs[first].b].dyn;
        T normal_sum = 0;
        for (std::uint32_t k = first; k < last; ++k) normal_sum += cs[k].impulse_n;
        if (count >= 2) solve_manifold_friction(cs[first], A, B, normal_sum, false);
        else solve_manifold_friction(cs[first], A, B, cs[first].impulse_n, false);
        if (count >= 2 && count <= max_block &&
            block_normal(&cs[first], count, A, B, pinvs[m], [&](int i) -> T& { return cs[first + i].impulse_n; }))
          continue;
        for (std::uint32_t k = first; k < last; ++k) {
          ContactConstraint<T>& c = cs[k];
          const T vn = c.n.dot(relative_velocity(A, c.ra, B, c.rb));
          const T old = c.impulse_n;
          c.impulse_n = std::max(old + c.mass_n * (c.bias - vn), T(0));  // bias = 0: resting
          apply_impulse(A, c.ra, B, c.rb, Vec3<T>((c.impulse_n - old) * c.n));
        }
      }
    }
  }

  // Shock propagation (Guendelman, Bridson, Fedkiw 2003, §7), a last contact pass: bodies are
  // ranked by their contact distance from immovable ones (level 0: static, kinematic, asleep;
  // `level` of a body not connected to any is -1 and it is left out), and level by level,
  // lowest first, each level's contacts are solved with the bodies of lower levels frozen
  // (infinite mass). A body then cannot sink into the one under it whatever the iteration
  // count left over in the stack below, which is what lets a tall stack stand still: plain
  // Gauss-Seidel needs O(levels^2) iterations from a cold start. The pass continues the
  // accumulated impulses (total normal impulse >= 0, friction within mu times it), so the
  // next step warm-starts from what the stack needed. `order` and `extra` are scratch.
  static void shock_propagation(std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                                const std::vector<int>& level, int iterations, const std::vector<std::uint32_t>& starts,
                                std::vector<std::uint32_t>& order, std::vector<T>& extra) {
    order.clear();
    auto key = [&](std::uint32_t m) { return std::max(level[cs[starts[m]].a], level[cs[starts[m]].b]); };
    for (std::uint32_t m = 0; m + 1 < starts.size(); ++m) {
      const auto& c = cs[starts[m]];
      if (level[c.a] >= 0 && level[c.b] >= 0 && key(m) > 0) order.push_back(m);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return key(x) < key(y); });
    extra.assign(cs.size(), T(0));
    std::size_t first = 0;
    while (first < order.size()) {
      const int L = key(order[first]);
      std::size_t last = first;
      while (last < order.size() && key(order[last]) == L) ++last;
      for (int it = 0; it < iterations; ++it) {
        for (std::size_t k = first; k < last; ++k) {
          const std::uint32_t m = order[k], f = starts[m];
          const int count = int(starts[m + 1] - f);
          ContactConstraint<T>* c = &cs[f];
          ImpulseBody<T> frozen_a, frozen_b;
          auto freeze = [](ImpulseBody<T>& copy, const ImpulseBody<T>& body) -> ImpulseBody<T>& {
            copy = body;
            copy.inv_mass = T(0);
            copy.inv_inertia.setZero();
            return copy;
          };
          ImpulseBody<T>& A = level[c->a] < L ? freeze(frozen_a, bodies[c->a].dyn) : bodies[c->a].dyn;
          ImpulseBody<T>& B = level[c->b] < L ? freeze(frozen_b, bodies[c->b].dyn) : bodies[c->b].dyn;
          T normal_sum = 0;
          for (int i = 0; i < count; ++i) normal_sum += c[i].impulse_n;
          solve_manifold_friction(c[0], A, B, normal_sum, true);
          if (count >= 2 && count <= max_block &&
              block_normal(c, count, A, B, block_pinv(c, count, A, B), [&](int i) -> T& { return c[i].impulse_n; }))
            continue;
          for (int i = 0; i < count; ++i) {
            const T kn = inverse_effective_mass(A, c[i].ra, B, c[i].rb, c[i].n);
            if (!(kn > T(0))) continue;
            const T vn = c[i].n.dot(relative_velocity(A, c[i].ra, B, c[i].rb));
            T& acc = c[i].impulse_n;
            const T old = acc;
            acc = std::max(old - vn / kn, T(0));
            apply_impulse(A, c[i].ra, B, c[i].rb, Vec3<T>((acc - old) * c[i].n));
          }
        }
      }
      first = last;
    }
  }

  // Nonlinear Gauss-Seidel on positions; returns the largest penetration left (>= 0).
  static T solve_positions(const std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                           const SolverSettings<T>& s) {
    for (int it = 0; it < s.position_iterations; ++it) {
      bool done = true;
      for (const auto& c : cs) {
        SolverBody<T>& A = bodies[c.a];
        SolverBody<T>& B = bodies[c.b];
        const Vec3<T> pa = A.x + A.R * c.local_a, pb = B.x + B.R * c.local_b;
        const T sep = c.n.dot(pa - pb);
        const T C = std::clamp(s.baumgarte * (sep + s.linear_slop), -s.max_correction, T(0));
        if (C == T(0)) continue;
        done = false;
        const Vec3<T> ra = pa - A.x, rb = pb - B.x;
        const T k = inverse_effective_mass(A.dyn, ra, B.dyn, rb, c.n);
        if (!(k > T(0))) continue;
        const Vec3<T> P = (-C / k) * c.n;
        if (A.dyn.inv_mass > T(0)) {
          A.x += A.dyn.inv_mass * P;
          A.R = so3_cayley<T>(A.dyn.inv_inertia * ra.cross(P)) * A.R;
        }
        if (B.dyn.inv_mass > T(0)) {
          B.x -= B.dyn.inv_mass * P;
          B.R = so3_cayley<T>(Vec3<T>(-(B.dyn.inv_inertia * rb.cross(P)))) * B.R;
        }
      }
      if (done) break;
    }
    T worst = T(0);
    for (const auto& c : cs) {
      const SolverBody<T>& A = bodies[c.a];
      const SolverBody<T>& B = bodies[c.b];
      worst = std::max(worst, -c.n.dot(A.x + A.R * c.local_a - B.x - B.R * c.local_b));
    }
    return worst;
  }

 private:
  static T inverse_mass_of(T k) { return k > T(0) ? T(1) / k : T(0); }
  static T inverse_or_zero(T k) { return inverse_mass_of(k); }
};

}  // namespace rigid
