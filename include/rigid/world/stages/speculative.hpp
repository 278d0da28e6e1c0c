#pragma once
/// @file
/// Which contacts the velocity solve sees, and their normal targets: touching contacts aim at
/// a normal velocity of 0, speculative ones (surfaces still apart) may close their gap within
/// the step and no more. A rule of stage 3 (stages/solve_contacts.hpp).

#include <algorithm>
#include <vector>

#include "rigid/math/so3.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/settings.hpp"

namespace rigid::stages {

/// Whether continuous collision sweeps the pair (a, b) as a pair of moving bodies
/// (stages/continuous_collision.hpp): one of them swept this step, neither fixed, no mesh.
template <Scalar T>
[[nodiscard]] bool swept_moving_pair(const BodyStore<T>& store, BodyIndex a, BodyIndex b) {
  const BodyRecord<T>& ra = store.records[a];
  const BodyRecord<T>& rb = store.records[b];
  return (ra.swept || rb.swept) && ra.type != BodyType::fixed && rb.type != BodyType::fixed && !ra.mesh && !rb.mesh;
}

/// The normal target of a contact (bias: the solve keeps v_n >= bias), with the velocities
/// before this step's forces; false for a speculative point the solve must not see.
///   - touching (within the touching margin): 0, and the collision pass may bounce it;
///   - speculative (surfaces gap > 0 apart): the point may close its gap within the step, no
///     more. Its gap after the step is predicted along the path the position update gives
///     the point (x += h v, R <- cay(h w) R), not along a straight line: gap + h v_n + c with
///     c = n.((cay(h w_a) - E - h [w_a]x) q_a) - the same for B, q the anchor (a core point
///     for a round surface). A point of a rolling rim turns towards the plane and away again
///     within the step; on a straight line it was predicted to pass through it, and the
///     impulse that stopped it braked the roll (a rolling cylinder lost 18 % of its speed in
///     2 s). The target is -(gap + c) / h, never above 0 (a contact is never made to push);
///   - an elastic pair's speculative point (combined restitution > 0) is dropped when it
///     approaches faster than the restitution threshold (it must meet, or reach its exact
///     impact time, to bounce at the speed it had) or when it cannot close its gap within
///     the step (predicted with this step's gravity and loads): then the body flies on with
///     the world's integrator. Below the threshold an impact is plastic for every pair, so
///     there the elastic pair gets the plastic pair's speculative contact: a restitution of
///     0.01 and one of 0 make the same resting contact;
///   - a speculative point of a moving pair that continuous collision sweeps (a swept body, no
///     fixed one, no mesh: stages/continuous_collision.hpp) and that approaches faster than
///     the restitution threshold is dropped for every restitution: the pair meets at its impact
///     time there.
template <Scalar T>
bool speculative_target(ContactConstraint<T>& c, const std::vector<SolverBody<T>>& bodies, const BodyStore<T>& store,
                        const WorldSettings<T>& settings, T h) {
  c.bias = T(0);
  if (!(c.separation > settings.broad_phase_margin)) return true;
  const SolverBody<T>& A = bodies[c.a];
  const SolverBody<T>& B = bodies[c.b];
  const auto curvature = [h](const SolverBody<T>& body, const Vec3<T>& local) {
    if (body.dyn.w == Vec3<T>::Zero()) return Vec3<T>::Zero().eval();
    const Vec3<T> q = body.R * local;
    const Vec3<T> hw = h * body.dyn.w;
    return Vec3<T>(so3_cayley<T>(hw) * q - q - hw.cross(q));
  };
  const T bend = c.n.dot(curvature(A, c.local_a) - curvature(B, c.local_b));
  const T gap = c.separation + bend;
  if (swept_moving_pair(store, c.a, c.b) && -row_velocity(c.row_n, A.dyn, B.dyn) > settings.solver.restitution_threshold)
    return false;  // it meets at its impact time instead
  if (c.restitution > T(0)) {
    const T vn = row_velocity(c.row_n, A.dyn, B.dyn);
    if (-vn > settings.solver.restitution_threshold) return false;
    const auto accel = [&](BodyIndex i) {
      const BodyRecord<T>& b = store.records[i];
      if (b.type != BodyType::dynamic || b.sleeping) return Vec3<T>::Zero().eval();
      return Vec3<T>(settings.gravity + b.mass.inverse_mass() * b.force);
    };
    if (gap + h * (vn + h * c.n.dot(accel(c.a) - accel(c.b))) > T(0)) return false;
  }
  c.bias = std::min(T(0), -gap / h);
  return true;
}

}  // namespace rigid::stages
