#pragma once
/// @file
/// The rows the contact solve's velocity sweeps read, kept apart from the constraints they are
/// made from: each point's normal row, and each manifold's friction and twist rows once.
///
/// A ContactConstraint (contact_constraint.hpp) is about 1 kB a point. It carries what the
/// constraints' build, the warm-start cache, the friction anchors and the position pass need
/// (anchors in the bodies' frames, feature keys, the tangent basis, the points' offsets), and a
/// manifold's friction rows on its first point only, the others' left unused. The velocity
/// sweeps, run ten times a step and more, read about a third of it; on a pile too large for the
/// caches each sweep paid for all of it. The rows are a copy made once a step, when the rows and
/// their targets are final (ContactRows::gather), swept, and their impulses copied back
/// (ContactRows::scatter): the same operations on the same values as on the constraints, so
/// the results do not change by a bit.

#include <cstdint>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/inlining.hpp"
#include "rigid/response/contact_constraint.hpp"
#include "rigid/response/velocity_row.hpp"

namespace rigid {

/// One contact point's normal row, as the velocity sweeps read and write it. Its members are
/// named as the constraint's, so that one kernel serves both.
template <Scalar T>
struct NormalRow {
  VelocityRow<T> row_n;  ///< along the contact normal n (ContactConstraint::row_n)
  T impulse_n{};         ///< accumulated normal impulse (N s)
  T bias{};              ///< target normal velocity (m/s): 0 resting, -gap / h for a speculative point
};

/// A manifold's friction part: its two tangential rows and its twist row about n, with their
/// impulses, targets and bounds (ContactConstraint's members of the same names, from the
/// manifold's first point, which carries them), and the pair.
template <Scalar T>
struct FrictionRows {
  ///@{
  VelocityRow<T> row_t1, row_t2, row_twist;  ///< along t1 and t2 at the friction point; spin about n
  ///@}
  ///@{
  T impulse_t1{}, impulse_t2{}, impulse_twist{};  ///< accumulated impulses (N s; N m s for the twist)
  ///@}
  ///@{
  T bias_t1{}, bias_t2{};  ///< target tangential velocities (m/s; the friction anchors')
  ///@}
  T friction{};      ///< the pair's Coulomb mu
  T twist_radius{};  ///< the twist bound's lever (m)
  ///@{
  BodyIndex a{}, b{};  ///< the pair's bodies (n from b towards a)
  ///@}
  bool central = false;        ///< a manifold's friction at its centroid, with the twist row
  bool point_friction = true;  ///< a single point's friction at the point, no twist row
};

/// The rows of a list of constraints, manifold by manifold in the list's order: points()[i]
/// from constraint i, manifolds()[m] from the first constraint of manifold m.
template <Scalar T>
class ContactRows {
 public:
  /// Room for the rows of `points` contact points.
  void reserve(std::size_t points) {
    points_.reserve(points);
    manifolds_.reserve(points);
  }

  /// Sized for the constraints cs cut into manifolds at `starts` (a run of one pair each,
  /// starts.back() == cs.size()); the rows themselves are gather's.
  void resize(const std::vector<ContactConstraint<T>>& cs, const std::vector<std::uint32_t>& starts) {
    points_.resize(cs.size());
    manifolds_.resize(starts.empty() ? 0 : starts.size() - 1);
  }

  /// The rows of the manifolds [m0, m1) from the constraints (resize first). Each range writes
  /// only its own rows, so ranges can be gathered at once.
  RIGID_KERNEL void gather(const std::vector<ContactConstraint<T>>& cs, const std::vector<std::uint32_t>& starts,
                           std::size_t m0, std::size_t m1) {
    for (std::size_t m = m0; m < m1; ++m) {
      const ContactConstraint<T>& c = cs[starts[m]];
      FrictionRows<T>& f = manifolds_[m];
      f.row_t1 = c.row_t1;
      f.row_t2 = c.row_t2;
      f.row_twist = c.row_twist;
      f.impulse_t1 = c.impulse_t1;
      f.impulse_t2 = c.impulse_t2;
      f.impulse_twist = c.impulse_twist;
      f.bias_t1 = c.bias_t1;
      f.bias_t2 = c.bias_t2;
      f.friction = c.friction;
      f.twist_radius = c.twist_radius;
      f.a = c.a;
      f.b = c.b;
      f.central = c.central;
      f.point_friction = c.point_friction;
      for (std::uint32_t i = starts[m]; i < starts[m + 1]; ++i) {
        points_[i].row_n = cs[i].row_n;
        points_[i].impulse_n = cs[i].impulse_n;
        points_[i].bias = cs[i].bias;
      }
    }
  }

  /// The impulses of the rows back to the constraints cs (cut at cs_starts): the rows' manifold
  /// k to cs's manifold order[k], or to manifold k without an order. The friction impulses go
  /// to the manifold's first constraint, which carries them.
  void scatter(std::vector<ContactConstraint<T>>& cs, const std::vector<std::uint32_t>& cs_starts,
               const std::vector<std::uint32_t>* order = nullptr) const {
    std::uint32_t from = 0;
    for (std::size_t k = 0; k < manifolds_.size(); ++k) {
      const std::size_t m = order ? (*order)[k] : k;
      const std::uint32_t first = cs_starts[m], last = cs_starts[m + 1];
      const FrictionRows<T>& f = manifolds_[k];
      cs[first].impulse_t1 = f.impulse_t1;
      cs[first].impulse_t2 = f.impulse_t2;
      cs[first].impulse_twist = f.impulse_twist;
      for (std::uint32_t i = first; i < last; ++i) cs[i].impulse_n = points_[from++].impulse_n;
    }
  }

  /// Every normal and tangential impulse set to 0 (a solve without warm starting).
  void clear_impulses() {
    for (auto& p : points_) p.impulse_n = T(0);
    for (auto& f : manifolds_) f.impulse_t1 = f.impulse_t2 = T(0);
  }

  /// The points' normal rows, in the constraints' order.
  [[nodiscard]] std::vector<NormalRow<T>>& points() { return points_; }
  /// The same, read-only.
  [[nodiscard]] const std::vector<NormalRow<T>>& points() const { return points_; }
  /// The manifolds' friction parts, in the constraints' order.
  [[nodiscard]] std::vector<FrictionRows<T>>& manifolds() { return manifolds_; }
  /// The same, read-only.
  [[nodiscard]] const std::vector<FrictionRows<T>>& manifolds() const { return manifolds_; }

 private:
  std::vector<NormalRow<T>> points_;
  std::vector<FrictionRows<T>> manifolds_;
};

}  // namespace rigid
