#pragma once
/// @file
/// The two ways a state stores its orientation (body to world), behind one interface so the
/// integrators are written once: a rotation matrix R_wb, or a unit quaternion q_wb.
///
/// Additive updates (o += h rate) leave the group; project() brings the value back, drift()
/// measures how far it had gone, and exp_update() moves along the group exactly; cayley_update()
/// moves along it too, by the Cayley map (no trigonometry, exp's equal to second order).

#include <string_view>

#include "rigid/math/quaternion.hpp"
#include "rigid/math/so3.hpp"

namespace rigid {

/// The orientation as a rotation matrix R_wb (body to world); 9 numbers, projected back to SO(3)
/// by the polar factor.
template <Scalar T>
struct MatrixOrientation {
  /// float, double or long double.
  using Scalar = T;
  using Value = Mat3<T>;    ///< R_wb: its columns are the body axes in world coordinates
  using Tangent = Mat3<T>;  ///< dR/dt in the embedding space
  /// The name the examples accept (--rotation).
  static constexpr std::string_view name = "matrix";

  /// No rotation.
  static Value identity() { return Value::Identity(); }
  /// R itself.
  static Mat3<T> to_matrix(const Value& R) { return R; }
  /// R itself.
  static Value from_matrix(const Mat3<T>& R) { return R; }
  /// The unit quaternion of R.
  static Quat<T> to_quaternion(const Value& R) { return Quat<T>(R); }
  /// The rotation matrix of q.
  static Value from_quaternion(const Quat<T>& q) { return q.toRotationMatrix(); }

  /// R^T a and R a without forming anything else; R^T a as three plain dot products, which
  /// have half the latency of Eigen's packet code at this size.
  static Vec3<T> to_body(const Value& R, const Vec3<T>& a_world) {
    auto column_dot = [&](int j) { return R(0, j) * a_world.x() + R(1, j) * a_world.y() + R(2, j) * a_world.z(); };
    return Vec3<T>(column_dot(0), column_dot(1), column_dot(2));
  }
  /// R a: a body-frame vector in world coordinates.
  static Vec3<T> to_world(const Value& R, const Vec3<T>& a_body) { return R * a_body; }

  /// dR/dt = [w]x R (docs/conventions.md, "The state derivative"), w in the world frame: the
  /// cross product of w with each column.
  static Tangent rate(const Value& R, const Vec3<T>& w_world) {
    Tangent dR;
    dR.col(0) = w_world.cross(R.col(0));
    dR.col(1) = w_world.cross(R.col(1));
    dR.col(2) = w_world.cross(R.col(2));
    return dR;
  }
  /// The additive update R += h dR (leaves SO(3) by O(h^2)).
  static void add_scaled(Value& R, const Tangent& dR, T h) { R.noalias() += h * dR; }
  /// exp([phi]x) R: the rotation by phi (world frame, rad) applied to R, exactly on SO(3).
  static Value exp_update(const Value& R, const Vec3<T>& phi_world) { return so3_exp(phi_world) * R; }
  /// cay(phi) R: the Cayley rotation of phi (world frame, rad) applied to R, on SO(3).
  static Value cayley_update(const Value& R, const Vec3<T>& phi_world) { return so3_cayley_left(phi_world, R); }
  /// The same move given in the body frame: cay(R a) = R cay(a) R^T on SO(3), so
  /// cay(phi_world) R = R cay(R^T phi_world).
  static Value cayley_update_body(const Value& R, const Vec3<T>& phi_body) { return so3_cayley_right(R, phi_body); }
  /// R back to the nearest rotation (the orthogonal polar factor).
  static void project(Value& R) { orthonormalize(R); }
  /// ||R^T R - E||_F, how far R is from a rotation.
  static T drift(const Value& R) { return orthonormality_error(R); }
  /// Every entry is finite.
  static bool all_finite(const Value& R) { return R.allFinite(); }
  /// 0 if every entry is finite, NaN otherwise (State::all_finite).
  static T finite_probe(const Value& R) { return (R - R).sum(); }  // 0 iff all finite
  /// The sum of the entries (State::all_finite).
  static T coefficient_sum(const Value& R) { return R.sum(); }
};

/// The orientation as a unit quaternion q_wb (body to world); 4 numbers, projected back by
/// normalising.
template <Scalar T>
struct QuaternionOrientation {
  /// float, double or long double.
  using Scalar = T;
  using Value = Quat<T>;    ///< q_wb, Hamilton convention, Eigen storage [x y z w]
  using Tangent = Vec4<T>;  ///< dq/dt as coefficients [x y z w]
  /// The name the examples accept (--rotation).
  static constexpr std::string_view name = "quaternion";

  /// No rotation.
  static Value identity() { return Value::Identity(); }
  /// For a q that has drifted off the unit sphere this is Eigen's formula, which is then not
  /// orthogonal: exactly what drift() reports.
  static Mat3<T> to_matrix(const Value& q) { return q.toRotationMatrix(); }
  /// The unit quaternion of R.
  static Value from_matrix(const Mat3<T>& R) { return Value(R).normalized(); }
  /// q itself.
  static Quat<T> to_quaternion(const Value& q) { return q; }
  /// q itself.
  static Value from_quaternion(const Quat<T>& q) { return q; }

  /// A unit q rotates as q v q*; on a drifted q both act through its matrix, so that the
  /// dynamics sees the same rotation drift() measures.
  static Vec3<T> to_body(const Value& q, const Vec3<T>& a_world) {
    return MatrixOrientation<T>::to_body(to_matrix(q), a_world);
  }
  /// R(q) a: a body-frame vector in world coordinates.
  static Vec3<T> to_world(const Value& q, const Vec3<T>& a_body) { return to_matrix(q) * a_body; }

  /// dq/dt = 1/2 (0, w) * q, w in the world frame (rad/s), as coefficients [x y z w].
  static Tangent rate(const Value& q, const Vec3<T>& w_world) { return quat_rate(q, w_world); }
  /// The additive update q += h dq (leaves the unit sphere by O(h^2)).
  static void add_scaled(Value& q, const Tangent& dq, T h) { q.coeffs().noalias() += h * dq; }
  /// exp(phi/2) q: the rotation by phi (world frame, rad) applied to q, exactly.
  static Value exp_update(const Value& q, const Vec3<T>& phi_world) { return quat_exp(phi_world) * q; }
  /// cay(phi) q: the Cayley rotation of phi (world frame, rad) applied to q.
  static Value cayley_update(const Value& q, const Vec3<T>& phi_world) { return quat_cayley(phi_world) * q; }
  /// q cay(phi_body): the same move given in the body frame.
  static Value cayley_update_body(const Value& q, const Vec3<T>& phi_body) { return quat_times_cayley(q, phi_body); }
  /// Renormalise only when |q|^2 is off by more than round-off: the square root and division
  /// are most of the cost of a cheap step.
  static void project(Value& q) {
    const T n2 = q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z();
    if (std::abs(n2 - T(1)) > T(8) * std::numeric_limits<T>::epsilon()) q.coeffs() /= std::sqrt(n2);
  }
  /// ||R(q)^T R(q) - E||_F, measured on the matrix as for MatrixOrientation.
  static T drift(const Value& q) { return orthonormality_error(to_matrix(q)); }
  /// Every coefficient is finite.
  static bool all_finite(const Value& q) { return q.coeffs().allFinite(); }
  /// 0 if every coefficient is finite, NaN otherwise (State::all_finite).
  static T finite_probe(const Value& q) { return (q.coeffs() - q.coeffs()).sum(); }  // 0 iff all finite
  /// The sum of the coefficients (State::all_finite).
  static T coefficient_sum(const Value& q) { return q.coeffs().sum(); }
};

template <typename O>
concept OrientationRepresentation = requires {
  typename O::Scalar;
  typename O::Value;
  typename O::Tangent;
  { O::name } -> std::convertible_to<std::string_view>;
};

}  // namespace rigid
