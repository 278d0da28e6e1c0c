#pragma once
/// @file
/// External loads on one body: f = sum f_i and tau = sum (x_i - x) x f_i about the centre of
/// mass (docs/conventions.md, "The state derivative"). A force field is any callable
/// (t, state, mass properties) -> Wrench; the integrators evaluate it once per stage.

#include <functional>
#include <vector>

#include "rigid/body/derived.hpp"

namespace rigid {

/// A force and a torque on one body, both in the world frame (N, N m).
template <Scalar T>
struct Wrench {
  Vec3<T> force = Vec3<T>::Zero();   ///< world frame, applied at the centre of mass
  Vec3<T> torque = Vec3<T>::Zero();  ///< world frame, about the centre of mass
};

/// Collects forces applied anywhere on the body into one wrench about its centre of mass.
template <Scalar T>
class ForceAccumulator {
 public:
  /// An empty wrench about the centre of mass at x_com_world (world frame, m).
  explicit ForceAccumulator(const Vec3<T>& x_com_world) : x_com_(x_com_world) {}

  /// A force through the centre of mass (world frame, N).
  void add_force(const Vec3<T>& f_world) { wrench_.force += f_world; }
  /// A force through a world point also turns the body: tau += (x_i - x) x f.
  void add_force_at_point(const Vec3<T>& f_world, const Vec3<T>& point_world) {
    wrench_.force += f_world;
    wrench_.torque += (point_world - x_com_).cross(f_world);
  }
  /// A pure torque (world frame, N m).
  void add_torque(const Vec3<T>& tau_world) { wrench_.torque += tau_world; }

  /// The sum so far, about the centre of mass.
  [[nodiscard]] const Wrench<T>& wrench() const { return wrench_; }
  /// The centre of mass the torques are taken about (world frame, m).
  [[nodiscard]] const Vec3<T>& centre_of_mass() const { return x_com_; }

 private:
  Vec3<T> x_com_;
  Wrench<T> wrench_;
};

template <typename F, typename O>
concept ForceField = OrientationRepresentation<O> &&
    requires(const F& field, typename O::Scalar t, const State<O>& s,
             const MassProperties<typename O::Scalar>& m) {
      { field(t, s, m) } -> std::convertible_to<Wrench<typename O::Scalar>>;
    };

/// Torque-free, force-free motion.
struct NoForces {
  /// The zero wrench, whatever the time, state and mass properties.
  template <OrientationRepresentation O>
  Wrench<typename O::Scalar> operator()(typename O::Scalar, const State<O>&,
                                        const MassProperties<typename O::Scalar>&) const {
    return {};
  }
};

/// A force field known at compile time to exert neither force nor torque: the integrators
/// then keep p and L constant instead of adding zero loads stage by stage, which is most of
/// the arithmetic of a free-flight step.
template <typename F>
inline constexpr bool exerts_no_load = std::is_same_v<std::remove_cvref_t<F>, NoForces>;

/// The common loads, each optional, plus user callbacks:
///   gravity            f = m g
///   linear damping     f = -c_v v
///   angular damping    tau = -c_w w
///   constant loads     a torque, and forces at body-fixed points (they turn with the body)
///   callbacks          void(t, state, accumulator): anything else
template <OrientationRepresentation O>
class ForceSet {
 public:
  using T = typename O::Scalar;  ///< the scalar
  /// A load computed from the time t (s) and the state, added to the accumulator.
  using Callback = std::function<void(T t, const State<O>& s, ForceAccumulator<T>& acc)>;

  /// The gravitational acceleration g (world frame, m/s^2; default (0, 0, -9.81)).
  ForceSet& set_gravity(const Vec3<T>& g) {
    if (!g.allFinite()) throw InvalidArgument(detail::concat("gravity must be finite, got ", g.transpose()));
    gravity_ = g;
    return *this;
  }
  /// c_v >= 0 in f = -c_v v (N s/m).
  ForceSet& set_linear_damping(T c) {
    require_damping(c, "linear damping");
    linear_damping_ = c;
    return *this;
  }
  /// c_w >= 0 in tau = -c_w w (N m s).
  ForceSet& set_angular_damping(T c) {
    require_damping(c, "angular damping");
    angular_damping_ = c;
    return *this;
  }
  /// A constant torque (world frame, N m).
  ForceSet& add_torque(const Vec3<T>& tau_world) {
    require_finite_vector(tau_world, "torque");
    torque_world_ += tau_world;
    return *this;
  }
  /// A constant force through the centre of mass (world frame, N).
  ForceSet& add_force(const Vec3<T>& f_world) {
    require_finite_vector(f_world, "force");
    force_world_ += f_world;
    return *this;
  }
  /// A constant world-frame force acting on the material point r_body (body coordinates).
  ForceSet& add_force_at_body_point(const Vec3<T>& f_world, const Vec3<T>& r_body) {
    require_finite_vector(f_world, "force");
    require_finite_vector(r_body, "application point");
    body_point_forces_.push_back({f_world, r_body});
    return *this;
  }
  /// Any other load, evaluated at every stage of a step.
  ForceSet& add_callback(Callback callback) {
    if (!callback) throw InvalidArgument("force callback is empty");
    callbacks_.push_back(std::move(callback));
    return *this;
  }

  /// The total wrench at time t (s) on the body in state s with mass properties m.
  Wrench<T> operator()(T t, const State<O>& s, const MassProperties<T>& m) const {
    ForceAccumulator<T> acc(s.x_world);
    acc.add_force(m.mass() * gravity_ + force_world_);
    acc.add_torque(torque_world_);
    if (linear_damping_ != T(0)) acc.add_force(-linear_damping_ * velocity(m, s));
    if (angular_damping_ != T(0)) acc.add_torque(-angular_damping_ * angular_velocity(m, s));
    for (const auto& [f_world, r_body] : body_point_forces_)
      acc.add_force_at_point(f_world, body_point_to_world(s, r_body));
    for (const auto& callback : callbacks_) callback(t, s, acc);
    return acc.wrench();
  }

  /// The gravitational acceleration (world frame, m/s^2).
  [[nodiscard]] const Vec3<T>& gravity() const { return gravity_; }

 private:
  struct BodyPointForce {
    Vec3<T> f_world;
    Vec3<T> r_body;
  };
  static void require_damping(T c, const char* what) {
    if (!(c >= T(0)) || !std::isfinite(c))
      throw InvalidArgument(detail::concat(what, " must be finite and >= 0, got ", c));
  }
  static void require_finite_vector(const Vec3<T>& a, const char* what) {
    if (!a.allFinite()) throw InvalidArgument(detail::concat(what, " must be finite, got ", a.transpose()));
  }

  Vec3<T> gravity_ = Vec3<T>(T(0), T(0), T(-9.81));
  Vec3<T> force_world_ = Vec3<T>::Zero();
  Vec3<T> torque_world_ = Vec3<T>::Zero();
  T linear_damping_ = T(0);
  T angular_damping_ = T(0);
  std::vector<BodyPointForce> body_point_forces_;
  std::vector<Callback> callbacks_;
};

}  // namespace rigid
