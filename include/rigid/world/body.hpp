#pragma once
/// @file
/// What a world body is made of: its motion type, an optional collision shape, a material and
/// (for dynamic bodies) mass properties, with the pose and velocities it starts with. Eigen
/// only: the shapes are plain descriptions (rigid/collision/shapes.hpp needs no FCL); only a
/// collision-enabled world (fcl_detector.hpp) turns them into FCL geometry.
///
/// The common case is one line, the mass properties computed exactly from the shape:
///
///     world.add_body(dynamic_body(Sphere{0.1}, TotalMass{1.0}).at({0, 0, 1}).moving({2, 0, 0}));
///     world.add_body(fixed_body(HalfSpace{Vec3<double>::UnitZ(), 0.0}));
///
/// and every field of BodyDesc can still be set by hand for the rest.

#include <cstdint>
#include <optional>
#include <utility>

#include "rigid/body/mass_properties.hpp"
#include "rigid/collision/contact.hpp"
#include "rigid/collision/filter.hpp"
#include "rigid/collision/mass.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/response/material.hpp"

namespace rigid {

/// How a body moves. The word for the second is "fixed" everywhere (messages, docs): `static`
/// is a C++ keyword.
enum class BodyType : std::uint8_t {
  dynamic,   ///< moved by forces and contacts (finite mass)
  fixed,     ///< never moves: infinite mass, never integrated, never tested against another fixed body
  kinematic  ///< moves at the velocity the user sets, infinite mass in contacts (a conveyor, a paddle)
};

/// "dynamic", "fixed" or "kinematic".
[[nodiscard]] inline const char* name(BodyType t) {
  return t == BodyType::dynamic ? "dynamic" : t == BodyType::fixed ? "fixed" : "kinematic";
}

/// A body to add to a World (World::add_body). Angular velocity may be given in either frame
/// (not both).
template <Scalar T>
struct BodyDesc {
  BodyType type = BodyType::dynamic;            ///< how it moves
  std::optional<Shape<T>> shape{};              ///< none: the body never collides
  std::optional<MassProperties<T>> mass{};      ///< required for a dynamic body, ignored otherwise
  Material<T> material{};                       ///< surface material
  Vec3<T> position = Vec3<T>::Zero();           ///< centre of mass, world frame (m)
  Mat3<T> orientation = Mat3<T>::Identity();    ///< R_wb: body to world
  Vec3<T> velocity = Vec3<T>::Zero();           ///< of the centre of mass, world frame (m/s)
  Vec3<T> angular_velocity_world = Vec3<T>::Zero();  ///< world frame (rad/s)
  Vec3<T> angular_velocity_body = Vec3<T>::Zero();   ///< body frame (rad/s): w_world = R_wb w_body
  CollisionFilter filter{};                     ///< groups and masks: which bodies it may touch
  /// Swept by continuous collision every step, however slowly it moves (a projectile; see
  /// WorldSettings::continuous_collision, which sweeps fast bodies without it).
  bool bullet = false;

  /// Places the centre of mass at x (world, m).
  BodyDesc& at(const Vec3<T>& x) {
    position = x;
    return *this;
  }
  /// Orients the body: R_wb, body to world.
  BodyDesc& oriented(const Mat3<T>& R_wb) {
    orientation = R_wb;
    return *this;
  }
  /// Starts the centre of mass at v (world, m/s).
  BodyDesc& moving(const Vec3<T>& v) {
    velocity = v;
    return *this;
  }
  /// Starts the body spinning at w, world frame (rad/s).
  BodyDesc& spinning_world(const Vec3<T>& w) {
    angular_velocity_world = w;
    return *this;
  }
  /// Starts the body spinning at w, body frame (rad/s).
  BodyDesc& spinning_body(const Vec3<T>& w) {
    angular_velocity_body = w;
    return *this;
  }
  /// Gives the body the surface material m.
  BodyDesc& with(const Material<T>& m) {
    material = m;
    return *this;
  }
  /// Puts the body in collision groups and masks f (two bodies touch when each accepts the other).
  BodyDesc& filtered(const CollisionFilter& f) {
    filter = f;
    return *this;
  }
};

namespace detail {

// A dynamic body of `shape` with mass properties `props` (computed from the shape): a hull or
// mesh whose centre of mass is not at its origin is recentred, since a body's frame sits at its
// centre of mass; `position` is then where that centre goes.
template <Scalar T>
[[nodiscard]] BodyDesc<T> dynamic_from(Shape<T> shape, const ShapeMassProperties<T>& props) {
  BodyDesc<T> d;
  d.type = BodyType::dynamic;
  d.mass = props.properties;
  d.shape = props.centre_of_mass == Vec3<T>::Zero() ? std::move(shape) : recentred(shape, props.centre_of_mass);
  return d;
}

}  // namespace detail

/// A dynamic body of the given shape and total mass (kg), its centre of mass and inertia
/// computed exactly from the shape (collision/mass.hpp), at rest at the origin. A hull or mesh
/// is recentred on its centre of mass. Throws InvalidArgument for a half-space or a bad mass.
template <Scalar T, typename S>
  requires std::constructible_from<Shape<T>, S>
[[nodiscard]] BodyDesc<T> dynamic_body(S shape, TotalMass<T> mass) {
  Shape<T> s(std::move(shape));
  const ShapeMassProperties<T> props = mass_properties(s, mass);
  return detail::dynamic_from(std::move(s), props);
}

/// The same from a density (kg/m^3).
template <Scalar T, typename S>
  requires std::constructible_from<Shape<T>, S>
[[nodiscard]] BodyDesc<T> dynamic_body(S shape, Density<T> density) {
  Shape<T> s(std::move(shape));
  const ShapeMassProperties<T> props = mass_properties(s, density);
  return detail::dynamic_from(std::move(s), props);
}

/// A shape type of one of the Shape<T> alternatives (Sphere<T>, Box<T>, ...).
template <typename S>
concept ShapeType = requires { typename S::Scalar; } && std::constructible_from<Shape<typename S::Scalar>, S>;

/// A fixed body (never moves) of the given shape, at the origin.
template <ShapeType S>
[[nodiscard]] BodyDesc<typename S::Scalar> fixed_body(S shape) {
  BodyDesc<typename S::Scalar> d;
  d.type = BodyType::fixed;
  d.shape = Shape<typename S::Scalar>(std::move(shape));
  return d;
}

/// A kinematic body (moves at the velocity it is given, World::set_velocity) of the given
/// shape, at the origin.
template <ShapeType S>
[[nodiscard]] BodyDesc<typename S::Scalar> kinematic_body(S shape) {
  BodyDesc<typename S::Scalar> d;
  d.type = BodyType::kinematic;
  d.shape = Shape<typename S::Scalar>(std::move(shape));
  return d;
}

}  // namespace rigid
