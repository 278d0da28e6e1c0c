#pragma once
/// @file
/// What every joint type is made of: scalar rows of a position constraint C(x_a, R_a, x_b, R_b),
/// with their velocity Jacobians, and the limit, motor and spring settings the types share.
///
/// A row's Jacobian J gives the rate of its C from the two bodies' velocities (world frame):
///
///     dC/dt = J u = lin_a . v_a + ang_a . w_a + lin_b . v_b + ang_b . w_b,
///
/// and an impulse lambda along the row changes them by M^-1 J^T lambda:
///     v_a += lambda lin_a / m_a,  w_a += lambda I_a^-1 ang_a  (and the same for b).
/// The two kinds of row every joint is built from (derivations in docs/joints.md):
///   point row   C = d . (p_a - p_b) for a world direction d, p the anchors in the world:
///               lin_a = d, ang_a = (p_a - x_a) x d, lin_b = -d, ang_b = -((p_b - x_b) x d);
///   angle row   a rate of relative rotation about a world axis u: ang_a = u, ang_b = -u.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

#include "rigid/collision/pose.hpp"
#include "rigid/error.hpp"
#include "rigid/math/types.hpp"

namespace rigid {

/// How a row acts in the solve.
enum class RowKind : std::uint8_t {
  equality,  ///< C = 0, any impulse: kept to round-off by the projection onto the constraint
  limit,     ///< C >= 0, impulse >= 0: a joint limit (C the distance to it)
  motor,     ///< J u = target, |impulse| <= max_force h: a velocity motor
  spring,    ///< the force -k C - c dC/dt, implicit in the step: a soft row
};

/// One scalar row of a joint (the file comment): its Jacobian at the poses it was made at, its
/// value C there, and what it asks for.
template <Scalar T>
struct JointRow {
  ///@{
  Vec3<T> lin_a = Vec3<T>::Zero(), ang_a = Vec3<T>::Zero();  ///< J on body a: dC/dv_a (unitless), dC/dw_a (m; unitless for an angle row)
  Vec3<T> lin_b = Vec3<T>::Zero(), ang_b = Vec3<T>::Zero();  ///< J on body b
  ///@}
  T error{};   ///< C at the poses the row was made at (m, or rad for an angle row)
  T target{};  ///< motor: the target rate J u (m/s or rad/s)
  T max_force = std::numeric_limits<T>::infinity();  ///< motor: the force (N) or torque (N m) it may use
  ///@{
  T stiffness{}, damping{};  ///< spring: k (N/m), c (N s/m), or with `frequency` the spring's frequency (Hz) and damping ratio
  ///@}
  bool frequency = false;   ///< spring: stiffness, damping are a frequency (Hz) and a damping ratio of the row's effective mass
  bool angular = false;     ///< C is an angle (rad) rather than a length (m)
  RowKind kind = RowKind::equality;  ///< how the solve treats it
};

/// The point row along the world direction d between the world anchors p_a of body a (centre
/// of mass x_a) and p_b of body b (x_b); C = d . (p_a - p_b).
template <Scalar T>
[[nodiscard]] JointRow<T> point_row(const Vec3<T>& d, const Vec3<T>& p_a, const Vec3<T>& x_a, const Vec3<T>& p_b,
                                    const Vec3<T>& x_b) {
  JointRow<T> r;
  r.lin_a = d;
  r.ang_a = (p_a - x_a).cross(d);
  r.lin_b = -d;
  r.ang_b = -((p_b - x_b).cross(d));
  r.error = d.dot(p_a - p_b);
  return r;
}

/// The angle row about the world unit axis u whose value is `angle` (rad).
template <Scalar T>
[[nodiscard]] JointRow<T> angle_row(const Vec3<T>& u, T angle) {
  JointRow<T> r;
  r.ang_a = u;
  r.ang_b = -u;
  r.error = angle;
  r.angular = true;
  return r;
}

/// Lower and upper bounds of a joint coordinate (rad for a hinge's angle, m for a slider's
/// translation); lower <= upper.
template <Scalar T>
struct JointLimits {
  T lower{};  ///< the least value
  T upper{};  ///< the greatest value
};

/// A velocity motor on a joint coordinate: drives its rate to `speed` (rad/s, m/s) with at most
/// `max_force` (N m for a hinge, N for a slider).
template <Scalar T>
struct JointMotor {
  T speed{};      ///< target rate
  T max_force{};  ///< >= 0; infinity for a motor that always reaches its speed
};

/// A spring on a joint coordinate, in physical units (stiffness in N/m, damping in N s/m), or
/// from_frequency(): a frequency (Hz) and damping ratio of the coordinate's effective mass, as
/// Box2D's soft constraints.
template <Scalar T>
struct JointSpring {
  T stiffness{};  ///< k (N/m), or the frequency (Hz)
  T damping{};    ///< c (N s/m), or the damping ratio
  bool frequency = false;  ///< stiffness and damping are a frequency and a damping ratio

  /// The spring of frequency f (Hz) and damping ratio zeta (1: critically damped).
  [[nodiscard]] static JointSpring from_frequency(T f, T zeta) { return {f, zeta, true}; }
};

namespace detail {

/// InvalidArgument unless v is finite.
template <Scalar T>
void require_finite(const Vec3<T>& v, std::string_view what, std::string_view joint) {
  if (!v.allFinite()) throw InvalidArgument(concat(joint, ": ", what, " is not finite: ", v.transpose()));
}

/// v / |v|; InvalidArgument for a zero or non-finite axis.
template <Scalar T>
[[nodiscard]] Vec3<T> require_axis(const Vec3<T>& v, std::string_view what, std::string_view joint) {
  require_finite(v, what, joint);
  const T n = v.norm();
  if (!(n > T(0))) throw InvalidArgument(concat(joint, ": ", what, " is zero"));
  return v / n;
}

/// InvalidArgument unless the limits are finite and lower <= upper (and within +-span).
template <Scalar T>
void require_valid(const JointLimits<T>& l, std::string_view joint, T span = std::numeric_limits<T>::infinity()) {
  if (!std::isfinite(l.lower) || !std::isfinite(l.upper))
    throw InvalidArgument(concat(joint, ": limits must be finite, got [", l.lower, ", ", l.upper, "]"));
  if (l.lower > l.upper)
    throw InvalidArgument(concat(joint, ": lower limit ", l.lower, " is above the upper limit ", l.upper));
  if (l.lower < -span || l.upper > span)
    throw InvalidArgument(concat(joint, ": limits [", l.lower, ", ", l.upper, "] outside [", -span, ", ", span, "]"));
}

/// InvalidArgument unless the speed is finite and the force >= 0 (infinity allowed).
template <Scalar T>
void require_valid(const JointMotor<T>& m, std::string_view joint) {
  if (!std::isfinite(m.speed)) throw InvalidArgument(concat(joint, ": motor speed must be finite, got ", m.speed));
  if (!(m.max_force >= T(0)))
    throw InvalidArgument(concat(joint, ": motor max_force must be >= 0, got ", m.max_force));
}

/// InvalidArgument unless stiffness > 0 and damping >= 0, both finite.
template <Scalar T>
void require_valid(const JointSpring<T>& s, std::string_view joint) {
  if (!(s.stiffness > T(0)) || !std::isfinite(s.stiffness))
    throw InvalidArgument(concat(joint, ": spring ", s.frequency ? "frequency" : "stiffness", " must be finite and > 0, got ",
                                 s.stiffness));
  if (!(s.damping >= T(0)) || !std::isfinite(s.damping))
    throw InvalidArgument(concat(joint, ": spring ", s.frequency ? "damping ratio" : "damping", " must be finite and >= 0, got ",
                                 s.damping));
}

/// InvalidArgument unless the unit axes u_a (body a's frame) and u_b (body b's) point the same
/// way, within 1e-4 in cosine, at poses A and B: a joint is added where its axes agree.
template <Scalar T>
void require_parallel(const Pose<T>& A, const Vec3<T>& u_a, const Pose<T>& B, const Vec3<T>& u_b, std::string_view joint) {
  const T cos_angle = (A.rotation * u_a).dot(B.rotation * u_b);
  if (!(cos_angle > T(1) - T(1e-4)))
    throw InvalidArgument(concat(joint, ": axis_a and axis_b are ", std::acos(std::clamp(cos_angle, T(-1), T(1))),
                                 " rad apart in the bodies' poses; they must be parallel where the joint is added"));
}

/// A unit vector orthogonal to the unit u, chosen from u alone.
template <Scalar T>
[[nodiscard]] Vec3<T> orthogonal(const Vec3<T>& u) {
  const Vec3<T> t = std::abs(u.x()) < T(0.57735) ? Vec3<T>(T(0), u.z(), -u.y()) : Vec3<T>(-u.z(), T(0), u.x());
  return t.normalized();
}

/// The rotation vector phi of R (|phi| < pi), small-angle exact: vee(R - R^T) / 2 scaled by
/// angle / sin(angle).
template <Scalar T>
[[nodiscard]] Vec3<T> rotation_error(const Mat3<T>& R) {
  const Vec3<T> s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(angle) axis
  const T sin2 = s.norm(), cos2 = R.trace() - T(1);                          // 2 sin, 2 cos
  if (!(sin2 > T(0))) return Vec3<T>::Zero();
  return (std::atan2(sin2, cos2) / sin2) * s;
}

}  // namespace detail
}  // namespace rigid
