#pragma once
/// @file
/// What a world body is made of: its motion type, an optional collision shape, a material and
/// (for dynamic bodies) mass properties. Eigen only: the shapes are plain descriptions
/// (rigid/collision/shapes.hpp needs no FCL); only a collision-enabled world (fcl_detector.hpp)
/// turns them into FCL geometry.

#include <optional>

#include "rigid/body/mass_properties.hpp"
#include "rigid/collision/contact.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/response/material.hpp"

namespace rigid {

/// How a body moves.
enum class BodyType : std::uint8_t {
  dynamic,   ///< moved by forces and contacts (finite mass)
  fixed,     ///< static: infinite mass, never integrated, never tested against another static body
  kinematic  ///< moves at the velocity the user sets, infinite mass in contacts (a conveyor, a paddle)
};

/// "dynamic", "static" or "kinematic".
[[nodiscard]] inline const char* name(BodyType t) {
  return t == BodyType::dynamic ? "dynamic" : t == BodyType::fixed ? "static" : "kinematic";
}

/// A body to add to a World (World::add_body).
template <Scalar T>
struct BodyDesc {
  BodyType type = BodyType::dynamic;        ///< how it moves
  std::optional<Shape<T>> shape;            ///< none: the body never collides
  std::optional<MassProperties<T>> mass;    ///< required for a dynamic body, ignored otherwise
  Material<T> material{};                   ///< surface material
  Vec3<T> position = Vec3<T>::Zero();       ///< centre of mass, world frame (m)
  Mat3<T> orientation = Mat3<T>::Identity();  ///< R_wb: body to world
  Vec3<T> velocity = Vec3<T>::Zero();       ///< of the centre of mass, world frame (m/s)
  Vec3<T> angular_velocity = Vec3<T>::Zero();  ///< world frame (rad/s)
};

}  // namespace rigid
