#pragma once
/// @file
/// A velocity row of a contact or a joint, J u along one direction with M^-1 J^T beside it, and
/// the three things a sequential-impulse solver does with one: make it, read its relative
/// velocity, apply an impulse along it. Every solver pass is built from these.

#include "rigid/math/types.hpp"
#include "rigid/response/impulse.hpp"

namespace rigid {

/// One velocity row of a contact: the relative velocity along a direction, v_row = J u with
/// u = (vA, wA, vB, wB), J = (d, ra x d, -d, -(rb x d)), and the images M^-1 J^T that an
/// impulse along the row applies. Computed once a step, so an iteration of the solver is a few
/// dot products and axpys, with no cross product or 3x3 product left in it (the layout of
/// Bullet's btSolverConstraint and of Box2D's contact points; Catto, GDC 2009). All world frame.
template <Scalar T>
struct VelocityRow {
  Vec3<T> lin = Vec3<T>::Zero();              ///< d, a unit direction (zero for the twist row)
  ///@{
  Vec3<T> ang_a = Vec3<T>::Zero(), ang_b = Vec3<T>::Zero();          ///< ra x d, rb x d in m (n, n for twist)
  ///@}
  ///@{
  Vec3<T> inv_ang_a = Vec3<T>::Zero(), inv_ang_b = Vec3<T>::Zero();  ///< IA^-1 (ra x d), IB^-1 (rb x d)
  ///@}
  ///@{
  T k_a{}, k_b{};                            ///< each body's share of J M^-1 J^T (1/kg; 1/(kg m^2) for twist)
  ///@}
  T mass{};                                  ///< 1 / (k_a + k_b), 0 if no body can respond (the row's effective mass)
};

/// The row along the unit direction d (world) of a contact at ra from A's centre of mass and rb
/// from B's (world, m).
template <Scalar T>
[[nodiscard]] VelocityRow<T> make_row(const ImpulseBody<T>& A, const Vec3<T>& ra, const ImpulseBody<T>& B,
                                      const Vec3<T>& rb, const Vec3<T>& d) {
  VelocityRow<T> r;
  r.lin = d;
  r.ang_a = ra.cross(d);
  r.ang_b = rb.cross(d);
  r.inv_ang_a.noalias() = A.inv_inertia * r.ang_a;
  r.inv_ang_b.noalias() = B.inv_inertia * r.ang_b;
  r.k_a = A.inv_mass + r.ang_a.dot(r.inv_ang_a);
  r.k_b = B.inv_mass + r.ang_b.dot(r.inv_ang_b);
  const T k = r.k_a + r.k_b;
  r.mass = k > T(0) ? T(1) / k : T(0);
  return r;
}

/// The twist row of a manifold: relative spin about the unit normal n (world).
template <Scalar T>
[[nodiscard]] VelocityRow<T> make_twist_row(const ImpulseBody<T>& A, const ImpulseBody<T>& B, const Vec3<T>& n) {
  VelocityRow<T> r;
  r.ang_a = r.ang_b = n;
  r.inv_ang_a.noalias() = A.inv_inertia * n;
  r.inv_ang_b.noalias() = B.inv_inertia * n;
  r.k_a = n.dot(r.inv_ang_a);
  r.k_b = n.dot(r.inv_ang_b);
  const T k = r.k_a + r.k_b;
  r.mass = k > T(0) ? T(1) / k : T(0);
  return r;
}

/// The row's relative velocity J u of A and B (m/s; rad/s for a twist row).
template <Scalar T>
[[nodiscard]] inline T row_velocity(const VelocityRow<T>& r, const ImpulseBody<T>& A, const ImpulseBody<T>& B) {
  return r.lin.dot(A.v - B.v) + r.ang_a.dot(A.w) - r.ang_b.dot(B.w);
}

/// An impulse `lambda` along the row (N s; N m s for a twist row): +lambda d on A, -lambda d on B.
template <Scalar T>
inline void apply_row(const VelocityRow<T>& r, ImpulseBody<T>& A, ImpulseBody<T>& B, T lambda) {
  A.v += (A.inv_mass * lambda) * r.lin;
  A.w += lambda * r.inv_ang_a;
  B.v -= (B.inv_mass * lambda) * r.lin;
  B.w -= lambda * r.inv_ang_b;
}

}  // namespace rigid
