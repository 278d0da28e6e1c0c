#pragma once
/// @file
/// The state vector s = (x, R, p, L) of docs/conventions.md ("The formulation"), every quantity
/// in the world frame.

#include <cmath>

#include "rigid/body/orientation.hpp"
#include "rigid/error.hpp"

namespace rigid {

/// The state s = (x, R, p, L) of one rigid body, every component in the world frame (SI units).
/// O is the orientation representation: MatrixOrientation<T> or QuaternionOrientation<T>.
template <OrientationRepresentation O>
struct State {
  using Orientation = O;             ///< the orientation representation
  using Scalar = typename O::Scalar;  ///< float, double or long double
  using T = Scalar;                   ///< shorthand for Scalar

  Vec3<T> x_world = Vec3<T>::Zero();                        ///< centre of mass
  typename O::Value orientation = O::identity();            ///< body to world
  Vec3<T> p_world = Vec3<T>::Zero();                        ///< linear momentum m v
  Vec3<T> L_world = Vec3<T>::Zero();                        ///< angular momentum about the centre of mass

  /// The rotation body to world as a matrix (its columns are the body axes in world coordinates).
  [[nodiscard]] Mat3<T> R_wb() const { return O::to_matrix(orientation); }
  /// The rotation body to world as a quaternion.
  [[nodiscard]] Quat<T> q_wb() const { return O::to_quaternion(orientation); }
  /// A sum of floating-point numbers is finite only if every term is, so one pass of additions
  /// clears all 18 components of a valid state. A non-finite sum is either a non-finite
  /// component or an overflow of large finite ones; v - v (0 for a finite v, NaN otherwise)
  /// then tells the two apart.
  [[nodiscard]] bool all_finite() const {
    const T sum = x_world.sum() + O::coefficient_sum(orientation) + p_world.sum() + L_world.sum();
    if (std::isfinite(sum)) [[likely]] return true;
    const T zero = (x_world - x_world).sum() + O::finite_probe(orientation) + (p_world - p_world).sum() +
                   (L_world - L_world).sum();
    return zero == T(0);
  }
  /// Component-wise equality (bit-exact comparisons in tests).
  friend bool operator==(const State&, const State&) = default;
};

/// A state with its orientation as a rotation matrix.
template <Scalar T> using MatrixState = State<MatrixOrientation<T>>;
/// A state with its orientation as a unit quaternion.
template <Scalar T> using QuaternionState = State<QuaternionOrientation<T>>;

/// The same physical state in another orientation representation. Matrix to quaternion
/// goes through Eigen's Shepperd-style conversion and is normalised; a quaternion state
/// converted to a matrix and back returns the same rotation to round-off.
template <OrientationRepresentation To, OrientationRepresentation From>
  requires std::same_as<typename To::Scalar, typename From::Scalar>
[[nodiscard]] State<To> convert(const State<From>& s) {
  State<To> out;
  out.x_world = s.x_world;
  out.p_world = s.p_world;
  out.L_world = s.L_world;
  if constexpr (std::same_as<To, From>) {
    out.orientation = s.orientation;
  } else {
    out.orientation = To::from_matrix(From::to_matrix(s.orientation));
  }
  return out;
}

/// convert() to the quaternion representation.
template <Scalar T>
[[nodiscard]] QuaternionState<T> to_quaternion_state(const MatrixState<T>& s) {
  return convert<QuaternionOrientation<T>>(s);
}
/// convert() to the matrix representation.
template <Scalar T>
[[nodiscard]] MatrixState<T> to_matrix_state(const QuaternionState<T>& s) {
  return convert<MatrixOrientation<T>>(s);
}

/// Throws InvalidArgument naming the first non-finite component.
template <OrientationRepresentation O>
void require_finite(const State<O>& s, std::string_view what = "state") {
  if (s.all_finite()) return;
  const char* part = !s.x_world.allFinite()         ? "x_world (position)"
                     : !O::all_finite(s.orientation) ? "orientation"
                     : !s.p_world.allFinite()        ? "p_world (linear momentum)"
                                                     : "L_world (angular momentum)";
  throw InvalidArgument(detail::concat(what, " has a non-finite ", part, ": x = ",
                                       s.x_world.transpose(), ", p = ", s.p_world.transpose(),
                                       ", L = ", s.L_world.transpose()));
}

}  // namespace rigid
