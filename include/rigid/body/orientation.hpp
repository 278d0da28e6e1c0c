#pragma once
// The two ways a state stores its orientation (body to world), behind one interface so the
// integrators are written once: a rotation matrix R_wb, or a unit quaternion q_wb.
//
// Additive updates (o += h rate) leave the group; project() brings the value back, drift()
// measures how far it had gone, and exp_update() moves along the group exactly; cayley_update()
// moves along it too, by the Cayley map (no trigonometry, exp's equal to second order).

#include <string_view>

#include "rigid/math/quaternion.hpp"
#include "rigid/math/so3.hpp"

namespace rigid {

template <Scalar T>
struct MatrixOrientation {
  using Scalar = T;
  using Value = Mat3<T>;    // R_wb: its columns are the body axes in world coordinates
  using Tangent = Mat3<T>;  // dR/dt in the embedding space
  static constexpr std::string_view name = "matrix";

  static Value identity() { return Value::Identity(); }
  static Mat3<T> to_matrix(const Value& R) { return R; }
  static Value from_matrix(const Mat3<T>& R) { return R; }
  static Quat<T> to_quaternion(const Value& R) { return Quat<T>(R); }
  static Value from_quaternion(const Quat<T>& q) { return q.toRotationMatrix(); }

  // R^T a and R a without forming anything else; R^T a as three plain dot products, which
  // have half the latency of Eigen's packet code at this size.
  static Vec3<T> to_body(const Value& R, const Vec3<T>& a_world) {
    auto column_dot = [&](int j) { return R(0, j) * a_world.x() + R(1, j) * a_world.y() + R(2, j) * a_world.z(); };
    return Vec3<T>(column_dot(0), column_dot(1), column_dot(2));
  }
  static Vec3<T> to_world(const Value& R, const Vec3<T>& a_body) { return R * a_body; }

  // dR/dt = [w]x R (docs/conventions.md, "The state derivative"), w in the world frame: the
  // cross product of w with each column.
  static Tangent rate(const Value& R, const Vec3<T>& w_world) {
    Tangent dR;
    dR.col(0) = w_world.cross(R.col(0));
    dR.col(1) = w_world.cross(R.col(1));
    dR.col(2) = w_world.cross(R.col(2));
    return dR;
  }
  static void add_scaled(Value& R, const Tangent& dR, T h) { R.noalias() += h * dR; }
  static Value exp_update(const Value& R, const Vec3<T>& phi_world) { return so3_exp(phi_world) * R; }
  static Value cayley_update(const Value& R, const Vec3<T>& phi_world) { return so3_cayley_left(phi_world, R); }
  // The same move given in the body frame: cay(R a) = R cay(a) R^T on SO(3), so
  // cay(phi_world) R = R cay(R^T phi_world).
  static Value cayley_update_body(const Value& R, const Vec3<T>& phi_body) { return so3_cayley_right(R, phi_body); }
  static void project(Value& R) { orthonormalize(R); }
  static T drift(const Value& R) { return orthonormality_error(R); }
  static bool all_finite(const Value& R) { return R.allFinite(); }
  static T finite_probe(const Value& R) { return (R - R).sum(); }  // 0 iff all finite
  static T coefficient_sum(const Value& R) { return R.sum(); }
};

template <Scalar T>
struct QuaternionOrientation {
  using Scalar = T;
  using Value = Quat<T>;    // q_wb, Hamilton convention, Eigen storage [x y z w]
  using Tangent = Vec4<T>;  // dq/dt as coefficients [x y z w]
  static constexpr std::string_view name = "quaternion";

  static Value identity() { return Value::Identity(); }
  // For a q that has drifted off the unit sphere this is Eigen's formula, which is then not
  // orthogonal: exactly what drift() reports.
  static Mat3<T> to_matrix(const Value& q) { return q.toRotationMatrix(); }
  static Value from_matrix(const Mat3<T>& R) { return Value(R).normalized(); }
  static Quat<T> to_quaternion(const Value& q) { return q; }
  static Value from_quaternion(const Quat<T>& q) { return q; }

  // A unit q rotates as q v q*; on a drifted q both act through its matrix, so that the
  // dynamics sees the same rotation drift() measures.
  static Vec3<T> to_body(const Value& q, const Vec3<T>& a_world) {
    return MatrixOrientation<T>::to_body(to_matrix(q), a_world);
  }
  static Vec3<T> to_world(const Value& q, const Vec3<T>& a_body) { return to_matrix(q) * a_body; }

  static Tangent rate(const Value& q, const Vec3<T>& w_world) { return quat_rate(q, w_world); }
  static void add_scaled(Value& q, const Tangent& dq, T h) { q.coeffs().noalias() += h * dq; }
  static Value exp_update(const Value& q, const Vec3<T>& phi_world) { return quat_exp(phi_world) * q; }
  static Value cayley_update(const Value& q, const Vec3<T>& phi_world) { return quat_cayley(phi_world) * q; }
  static Value cayley_update_body(const Value& q, const Vec3<T>& phi_body) { return quat_times_cayley(q, phi_body); }
  // Renormalise only when |q|^2 is off by more than round-off: the square root and division
  // are most of the cost of a cheap step.
  static void project(Value& q) {
    const T n2 = q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z();
    if (std::abs(n2 - T(1)) > T(8) * std::numeric_limits<T>::epsilon()) q.coeffs() /= std::sqrt(n2);
  }
  static T drift(const Value& q) { return orthonormality_error(to_matrix(q)); }
  static bool all_finite(const Value& q) { return q.coeffs().allFinite(); }
  static T finite_probe(const Value& q) { return (q.coeffs() - q.coeffs()).sum(); }  // 0 iff all finite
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
