#pragma once
/// @file
/// The single collision impulse, derived in docs/conventions.md ("The collision impulse"; Baraff,
/// "An Introduction to Physically Based Modeling: Rigid Body Simulation II", 1997; Mirtich 1996,
/// impulse-based simulation):
///
///     j = -(1 + e) v_rel- / ( 1/m_a + 1/m_b + n.((Ia^-1 (ra x n)) x ra) + n.((Ib^-1 (rb x n)) x rb) )
///
/// with n from B towards A and v_rel = n . (xdot_a - xdot_b). Used directly for an impact at
/// its exact time of impact (world/), and by the sequential-impulse solver (contact_solver.hpp)
/// as the normal row's effective mass. A static or kinematic body enters with 1/m = 0 and
/// I^-1 = 0.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "rigid/math/types.hpp"

namespace rigid {

/// What the impulse formula needs of one body: inverse mass, world inverse inertia, velocities.
template <Scalar T>
struct ImpulseBody {
  T inv_mass = T(0);                      ///< 1/m (1/kg); 0 for a body that cannot move
  Mat3<T> inv_inertia = Mat3<T>::Zero();  ///< world frame: R_wb I_body^-1 R_wb^T (1/(kg m^2)); 0 for a body that cannot move
  Vec3<T> v = Vec3<T>::Zero();            ///< velocity of the centre of mass, world frame (m/s)
  Vec3<T> w = Vec3<T>::Zero();            ///< angular velocity, world frame (rad/s)
};

/// 1/m_a + 1/m_b + (ra x d).Ia^-1 (ra x d) + (rb x d).Ib^-1 (rb x d): the inverse of the
/// effective mass along the unit direction d (n.((I^-1 (r x n)) x r) = (r x n).I^-1 (r x n)),
/// in 1/kg; ra and rb are the contact point minus each centre of mass, world frame (m).
template <Scalar T>
[[nodiscard]] T inverse_effective_mass(const ImpulseBody<T>& a, const Vec3<T>& ra, const ImpulseBody<T>& b,
                                       const Vec3<T>& rb, const Vec3<T>& d) {
  const Vec3<T> ca = ra.cross(d), cb = rb.cross(d);
  return a.inv_mass + b.inv_mass + ca.dot(a.inv_inertia * ca) + cb.dot(b.inv_inertia * cb);
}

/// Velocity of A's material point at A's offset ra minus B's at rb (world frame, m/s).
template <Scalar T>
[[nodiscard]] Vec3<T> relative_velocity(const ImpulseBody<T>& a, const Vec3<T>& ra, const ImpulseBody<T>& b,
                                        const Vec3<T>& rb) {
  return a.v + a.w.cross(ra) - b.v - b.w.cross(rb);
}

/// Applies the impulse P (N s, world) to A at ra and -P to B at rb (velocities: p += P, L += r x P).
template <Scalar T>
void apply_impulse(ImpulseBody<T>& a, const Vec3<T>& ra, ImpulseBody<T>& b, const Vec3<T>& rb, const Vec3<T>& P) {
  a.v += a.inv_mass * P;
  a.w += a.inv_inertia * ra.cross(P);
  b.v -= b.inv_mass * P;
  b.w -= b.inv_inertia * rb.cross(P);
}

/// The impulse magnitude j (N s; the formula above) for a colliding contact (v_rel- < 0); 0 when the
/// contact is separating or resting (v_rel- >= 0) or both bodies are immovable.
template <Scalar T>
[[nodiscard]] T collision_impulse(const ImpulseBody<T>& a, const Vec3<T>& ra, const ImpulseBody<T>& b,
                                  const Vec3<T>& rb, const Vec3<T>& n, T restitution) {
  const T v_rel = n.dot(relative_velocity(a, ra, b, rb));
  if (!(v_rel < T(0))) return T(0);
  const T k = inverse_effective_mass(a, ra, b, rb, n);
  if (!(k > T(0))) return T(0);
  return -(T(1) + restitution) * v_rel / k;
}

/// The impact (the formula above) plus Coulomb friction in the same impulse: the normal impulse j
/// makes v_rel+ = -e v_rel-, then a tangential impulse opposes the tangential slip, at most
/// mu j (sticking if that suffices, sliding otherwise). Returns j (N s).
template <Scalar T>
T resolve_impact(ImpulseBody<T>& a, const Vec3<T>& ra, ImpulseBody<T>& b, const Vec3<T>& rb, const Vec3<T>& n,
                 T restitution, T friction) {
  const T j = collision_impulse(a, ra, b, rb, n, restitution);
  if (j == T(0)) return j;
  apply_impulse(a, ra, b, rb, Vec3<T>(j * n));
  if (friction > T(0)) {
    const Vec3<T> dv = relative_velocity(a, ra, b, rb);
    const Vec3<T> vt = dv - n.dot(dv) * n;
    const T speed = vt.norm();
    if (speed > T(0)) {
      const Vec3<T> t = vt / speed;
      const T kt = inverse_effective_mass(a, ra, b, rb, t);
      if (kt > T(0)) {
        const T jt = std::min(speed / kt, friction * j);  // stop the slip, within the cone
        apply_impulse(a, ra, b, rb, Vec3<T>(-jt * t));
      }
    }
  }
  return j;
}

/// One point of an impact at several points (resolve_impact_points): lever arms from each
/// body's centre of mass and the normal from B towards A (world frame).
template <Scalar T>
struct ImpactPoint {
  Vec3<T> ra = Vec3<T>::Zero();  ///< the point minus A's centre of mass (m)
  Vec3<T> rb = Vec3<T>::Zero();  ///< the point minus B's centre of mass (m)
  Vec3<T> n = Vec3<T>::UnitZ();  ///< unit normal, from B towards A
  T vn0 = 0;     ///< normal relative velocity before the impact (m/s; < 0 approaching)
  T target = 0;  ///< the normal relative velocity the impact aims at (m/s): -e vn0
  T k = 0;       ///< inverse effective mass along n (1/kg)
  T j = 0;       ///< accumulated normal impulse (N s)
};

/// An impact at several points at once (a face landing on a face), each point given its ra, rb
/// and n: one point is resolve_impact; several share the impact by sequential impulses, the
/// accumulated normal impulse of each clamped >= 0, sweeping until every point leaves at -e
/// times its approach speed (to 64 ulps of `approach`, the largest approach speed) or `sweeps`
/// sweeps, then each point's Coulomb friction within mu times its normal impulse. Fills each
/// point's vn0, target, k and j.
template <Scalar T>
void resolve_impact_points(ImpulseBody<T>& a, ImpulseBody<T>& b, std::vector<ImpactPoint<T>>& points, T restitution,
                           T friction, T approach, int sweeps) {
  if (points.size() == 1) {
    resolve_impact(a, points[0].ra, b, points[0].rb, points[0].n, restitution, friction);
    return;
  }
  for (auto& p : points) {
    p.vn0 = p.n.dot(relative_velocity(a, p.ra, b, p.rb));
    p.target = p.vn0 < T(0) ? -restitution * p.vn0 : T(0);
    p.k = inverse_effective_mass(a, p.ra, b, p.rb, p.n);
  }
  const T met = T(64) * std::numeric_limits<T>::epsilon() * approach;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    T worst = 0;
    for (auto& p : points) {
      if (!(p.k > T(0))) continue;
      const T vn = p.n.dot(relative_velocity(a, p.ra, b, p.rb));
      const T j = std::max(p.j + (p.target - vn) / p.k, T(0));
      const T dj = j - p.j;
      p.j = j;
      apply_impulse(a, p.ra, b, p.rb, Vec3<T>(dj * p.n));
      worst = std::max(worst, std::abs(dj) * p.k);
    }
    if (worst <= met) break;
  }
  if (!(friction > T(0))) return;
  for (const auto& p : points) {
    if (!(p.j > T(0))) continue;
    const Vec3<T> dv = relative_velocity(a, p.ra, b, p.rb);
    const Vec3<T> vt = dv - p.n.dot(dv) * p.n;
    const T slip = vt.norm();
    if (!(slip > T(0))) continue;
    const Vec3<T> tangent = vt / slip;
    const T kt = inverse_effective_mass(a, p.ra, b, p.rb, tangent);
    if (kt > T(0)) apply_impulse(a, p.ra, b, p.rb, Vec3<T>(-std::min(slip / kt, friction * p.j) * tangent));
  }
}

}  // namespace rigid
