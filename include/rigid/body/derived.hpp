#pragma once
/// @file
/// Quantities derived from a state and the body's mass properties, never stored
/// (docs/conventions.md, "The formulation"):
///   v = p / m,  I^-1 = R I0^-1 R^T,  w = I^-1 L,  point velocity w x (x_i - x) + v.
/// The world inverse inertia is applied as R (I0^-1 (R^T L)): three matrix-vector products
/// instead of forming the 3x3 sandwich.

#include "rigid/body/mass_properties.hpp"
#include "rigid/body/state.hpp"

namespace rigid {

/// v = p / m, the velocity of the centre of mass, world frame (m/s).
template <OrientationRepresentation O>
[[nodiscard]] Vec3<typename O::Scalar> velocity(const MassProperties<typename O::Scalar>& m,
                                                const State<O>& s) {
  return s.p_world * m.inverse_mass();
}

/// I^-1 = R I0^-1 R^T, the inverse inertia tensor in the world frame (1/(kg m^2)).
template <OrientationRepresentation O>
[[nodiscard]] Mat3<typename O::Scalar> inverse_inertia_world(
    const MassProperties<typename O::Scalar>& m, const State<O>& s) {
  const Mat3<typename O::Scalar> R = s.R_wb();
  return R * m.I_body_inverse() * R.transpose();
}

/// I = R I0 R^T, the inertia tensor about the centre of mass in the world frame (kg m^2).
template <OrientationRepresentation O>
[[nodiscard]] Mat3<typename O::Scalar> inertia_world(const MassProperties<typename O::Scalar>& m,
                                                     const State<O>& s) {
  const Mat3<typename O::Scalar> R = s.R_wb();
  return R * m.I_body() * R.transpose();
}

/// w = R I0^-1 R^T L, in the world frame. For an isotropic body it is L / I, whatever R is.
template <Scalar T, typename OrientationValue>
[[nodiscard]] Vec3<T> angular_velocity(const MassProperties<T>& m, const OrientationValue& orientation,
                                       const Vec3<T>& L_world) {
  if (m.isotropic()) return m.I_body_inverse()(0, 0) * L_world;
  // Formed once: a quaternion would otherwise convert twice.
  const Mat3<T> R = [&] {
    if constexpr (std::is_same_v<OrientationValue, Mat3<T>>)
      return orientation;
    else
      return orientation.toRotationMatrix();
  }();
  return R * m.apply_inverse_inertia(R.transpose() * L_world);
}

/// w = I^-1 L, the angular velocity in the world frame (rad/s).
template <OrientationRepresentation O>
[[nodiscard]] Vec3<typename O::Scalar> angular_velocity(const MassProperties<typename O::Scalar>& m,
                                                        const State<O>& s) {
  return angular_velocity(m, s.orientation, s.L_world);
}

/// The angular velocity in the body frame, I0^-1 R^T L (rad/s).
template <OrientationRepresentation O>
[[nodiscard]] Vec3<typename O::Scalar> angular_velocity_body(
    const MassProperties<typename O::Scalar>& m, const State<O>& s) {
  return m.apply_inverse_inertia(O::to_body(s.orientation, s.L_world));
}

/// The world velocity of the material point now at point_world.
template <OrientationRepresentation O>
[[nodiscard]] Vec3<typename O::Scalar> point_velocity(const MassProperties<typename O::Scalar>& m,
                                                      const State<O>& s,
                                                      const Vec3<typename O::Scalar>& point_world) {
  return angular_velocity(m, s).cross(point_world - s.x_world) + velocity(m, s);
}

/// The world position of a point given in body coordinates: R r + x.
template <OrientationRepresentation O>
[[nodiscard]] Vec3<typename O::Scalar> body_point_to_world(const State<O>& s,
                                                           const Vec3<typename O::Scalar>& r_body) {
  return O::to_world(s.orientation, r_body) + s.x_world;
}

/// T = 1/2 p.v + 1/2 L.w, the kinetic energy (J).
template <OrientationRepresentation O>
[[nodiscard]] typename O::Scalar kinetic_energy(const MassProperties<typename O::Scalar>& m,
                                                const State<O>& s) {
  using T = typename O::Scalar;
  return T(0.5) * (s.p_world.squaredNorm() * m.inverse_mass() + s.L_world.dot(angular_velocity(m, s)));
}

/// 1/2 L.w, the kinetic energy of the rotation alone (J).
template <OrientationRepresentation O>
[[nodiscard]] typename O::Scalar rotational_kinetic_energy(
    const MassProperties<typename O::Scalar>& m, const State<O>& s) {
  using T = typename O::Scalar;
  return T(0.5) * s.L_world.dot(angular_velocity(m, s));
}

/// L, the angular momentum about the centre of mass in the world frame (kg m^2/s); about the
/// world origin (angular_momentum_about_origin) it is x x p + L, the one conserved by a free
/// system of several bodies.
template <OrientationRepresentation O>
[[nodiscard]] const Vec3<typename O::Scalar>& angular_momentum_world(const State<O>& s) {
  return s.L_world;
}
/// x x p + L, the angular momentum about the world origin, world frame (kg m^2/s).
template <OrientationRepresentation O>
[[nodiscard]] Vec3<typename O::Scalar> angular_momentum_about_origin(const State<O>& s) {
  return s.x_world.cross(s.p_world) + s.L_world;
}

/// A state from velocities, the way users think of initial conditions: p = m v and
/// L = R I0 R^T w, with w given in the body frame (w_world = R w_body).
template <OrientationRepresentation O>
[[nodiscard]] State<O> make_state(const MassProperties<typename O::Scalar>& m,
                                  const Vec3<typename O::Scalar>& x_world,
                                  const typename O::Value& orientation,
                                  const Vec3<typename O::Scalar>& v_world,
                                  const Vec3<typename O::Scalar>& w_body) {
  State<O> s;
  s.x_world = x_world;
  s.orientation = orientation;
  s.p_world = m.mass() * v_world;
  s.L_world = O::to_world(orientation, m.I_body() * w_body);
  require_finite(s, "initial state");
  return s;
}

/// An angular velocity given in the world frame (rad/s), for make_state.
template <Scalar T>
struct WorldAngularVelocity {
  Vec3<T> w_world;  ///< world frame (rad/s)
};

/// The same with w given in the world frame: `make_state<O>(m, x, R, v, WorldAngularVelocity{w})`
/// (w_body = R^T w_world).
template <OrientationRepresentation O>
[[nodiscard]] State<O> make_state(const MassProperties<typename O::Scalar>& m,
                                  const Vec3<typename O::Scalar>& x_world,
                                  const typename O::Value& orientation,
                                  const Vec3<typename O::Scalar>& v_world,
                                  const WorldAngularVelocity<typename O::Scalar>& w) {
  return make_state<O>(m, x_world, orientation, v_world, O::to_body(orientation, w.w_world));
}

}  // namespace rigid
