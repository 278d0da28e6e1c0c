#pragma once
/// @file
/// One contact point as the contact solver (contact_solver.hpp) sees it, and the tangent basis
/// its friction rows use: what the world builds from a narrow-phase contact each step and keeps
/// as the warm-start cache of the next.

#include <cmath>
#include <cstdint>

#include "rigid/collision/contact.hpp"
#include "rigid/math/types.hpp"
#include "rigid/response/velocity_row.hpp"

namespace rigid {

/// One contact point as the solver sees it: the pair, its geometry and material, the velocity
/// rows and the accumulated impulses (kept for the next step's warm start).
template <Scalar T>
struct ContactConstraint {
  ///@{
  BodyIndex a{}, b{};                         ///< body indices, n from b towards a
  ///@}
  std::uint32_t feature = 0;  ///< the narrow phase's key of the features that made it (Contact::feature)
  ///@{
  Vec3<T> n = Vec3<T>::UnitZ(), t1 = Vec3<T>::UnitX(), t2 = Vec3<T>::UnitY();  ///< world unit vectors: the normal, two tangents
  ///@}
  ///@{
  Vec3<T> ra = Vec3<T>::Zero(), rb = Vec3<T>::Zero();  ///< contact point minus centres of mass (world, m)
  ///@}
  /// Each side's anchor in its body's frame and how far behind it the surface lies along n:
  /// a material surface point and 0, or, for a round surface (sphere, capsule), the point of
  /// its core (centre, axis) under the contact and the radius. A
  /// rolling body's surface point turns away from the contact within the step, so anchored on
  /// it the position pass would measure r (1 - cos(w h)) of lift that is not there and leave
  /// that much penetration in place (a capsule rolling at 5 m/s at h = 1/60: 2.6 cm); the core
  /// point stays under the contact (Box2D's circle manifolds keep the centre for this reason).
  /// A cylinder rolling on a cap's rim (its axis tilted against n) is round too: its anchor is
  /// the cap's centre, and the surface lies the radius from it along n projected onto the cap's
  /// plane (rim_a / rim_b); the axis is the body's z.
  ///@{
  Vec3<T> local_a = Vec3<T>::Zero(), local_b = Vec3<T>::Zero();
  ///@}
  ///@{
  T round_a{}, round_b{};  ///< how far behind the anchor each surface lies (m): 0, or the round surface's radius
  ///@}
  ///@{
  bool rim_a = false, rim_b = false;  ///< a cylinder's cap rim: the radius lies along rim_direction(), not along n
  ///@}
  T bias{};                                ///< target normal velocity, m/s (-gap / h for a speculative contact)
  T separation{};                          ///< at detection: -depth, or the gap of a speculative contact (m)
  ///@{
  T friction{}, restitution{};  ///< the pair's combined Coulomb mu and restitution e (combine_friction, combine_restitution)
  ///@}
  ///@{
  T impulse_n{}, impulse_t1{}, impulse_t2{};  ///< accumulated impulses along n, t1, t2 (N s)
  ///@}
  /// Friction of a manifold (2+ points of one pair) acts once, at the centroid of its points,
  /// on the first constraint of the run: two tangential rows and a twist row about n, bounded
  /// by mu times the manifold's total normal impulse (and mu * that * twist_radius). Per-point
  /// friction on a flat face fights itself in Gauss-Seidel (the corners' tangential impulses
  /// twist against each other and use up the Coulomb disc: a box on a slope then slid 2.5 %
  /// too fast); the central form is the one of Catto's and Gregorius' manifold solvers.
  /// Set on the row that carries its manifold's friction.
  bool central = false;
  bool point_friction = true;              ///< false for the other rows of a manifold
  ///@{
  Vec3<T> rca = Vec3<T>::Zero(), rcb = Vec3<T>::Zero();  ///< centroid minus centres of mass (world, m)
  ///@}
  ///@{
  T twist_radius{}, impulse_twist{};  ///< mean distance of the points from the centroid (m, the twist bound's lever); accumulated twist impulse about n (N m s)
  ///@}
  ///@{
  VelocityRow<T> row_n, row_t1, row_t2, row_twist;  ///< row_n set by prepare(), the others by prepare_friction()
  ///@}
  /// Static friction anchor: the material points of A and B (body frames) that were together
  /// when the pair began to stick; the friction rows then aim at closing their tangential
  /// offset (bias_t1, bias_t2) instead of at zero relative velocity. Set while the pair has one.
  bool anchored = false;
  ///@{
  Vec3<T> anchor_a = Vec3<T>::Zero(), anchor_b = Vec3<T>::Zero();  ///< the anchor points, each in its body's frame (m)
  ///@}
  ///@{
  T bias_t1{}, bias_t2{};  ///< target tangential velocities along t1, t2 that close the anchors' offset (m/s)
  ///@}

  /// Each side's surface point at a pose (x, R) of its body (world, m).
  [[nodiscard]] Vec3<T> surface_a(const Vec3<T>& x, const Mat3<T>& R) const {
    return x + R * local_a - round_a * (rim_a ? rim_direction(R) : n);
  }
  /// The same for side b.
  [[nodiscard]] Vec3<T> surface_b(const Vec3<T>& x, const Mat3<T>& R) const {
    return x + R * local_b + round_b * (rim_b ? rim_direction(R) : n);
  }
  /// n without its component along the body's z axis, unit: a cap's rim point most extreme
  /// along +n lies the radius from the cap's centre this way (along -n: the other way).
  [[nodiscard]] Vec3<T> rim_direction(const Mat3<T>& R) const {
    const Vec3<T> axis = R.col(2);
    const Vec3<T> radial = n - n.dot(axis) * axis;
    const T len = radial.norm();
    return len > T(0) ? Vec3<T>(radial / len) : n;
  }
};

/// An orthonormal pair spanning the plane orthogonal to the unit n, chosen from n alone
/// (so the same normal always gets the same tangents: warm-started friction stays meaningful).
template <Scalar T>
void tangent_basis(const Vec3<T>& n, Vec3<T>& t1, Vec3<T>& t2) {
  if (std::abs(n.x()) < T(0.57735)) t1 = Vec3<T>(T(0), n.z(), -n.y());  // n x e_x
  else t1 = Vec3<T>(-n.z(), T(0), n.x());                               // e_y x n
  t1.normalize();
  t2 = n.cross(t1);
}

}  // namespace rigid
