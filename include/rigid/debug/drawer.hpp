#pragma once
/// @file
/// The debug-draw interface: what a world looks like, handed to the application's own renderer
/// one primitive at a time (in the spirit of Bullet's btIDebugDraw, Box2D's b2Draw and Jolt's
/// DebugRenderer, but static: a drawer is any type with the three member functions below, so
/// a world that is never drawn pays nothing, and a drawn one pays no virtual calls).
///
///   draw_body(const DrawnBody<T>&)       every body, with its shape (if any) and its pose
///   draw_contact(const Contact<T>&)      every contact of the last step: point, normal from
///                                        body B towards body A (docs/conventions.md, "The
///                                        contact convention"), depth
///   draw_velocity(const DrawnVelocity<T>&)  linear and angular velocity at the centre of mass
///
/// rigid::debug_draw (draw_world.hpp) walks a World and calls them. Shapes arrive as the
/// library's shape descriptions in body coordinates; shape_mesh.hpp turns one into triangles
/// for a renderer that wants a mesh.

#include <concepts>

#include "rigid/collision/contact.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/world/body.hpp"
#include "rigid/world/body_id.hpp"

namespace rigid {

/// One body as the drawer sees it.
template <Scalar T>
struct DrawnBody {
  /// The body's id in the world.
  BodyId id{};
  /// dynamic, static or kinematic.
  BodyType type = BodyType::dynamic;
  /// Asleep (not moving until woken).
  bool sleeping = false;
  const Shape<T>* shape = nullptr;  ///< null: the body has no collision shape
  Pose<T> pose;                     ///< body (centre of mass) to world
};

/// One body's velocities, for arrows.
template <Scalar T>
struct DrawnVelocity {
  /// The body's id in the world.
  BodyId id{};
  Vec3<T> x_world = Vec3<T>::Zero();  ///< the centre of mass, where both arrows start
  Vec3<T> v_world = Vec3<T>::Zero();  ///< m/s
  Vec3<T> w_world = Vec3<T>::Zero();  ///< rad/s, its direction the axis (right-hand rule)
};

/// What debug_draw hands over. Velocities are off by default: most pictures do not want them.
struct DebugDrawOptions {
  /// Call draw_body for every body.
  bool bodies = true;
  /// Call draw_contact for every contact of the last step.
  bool contacts = true;
  /// Call draw_velocity for every dynamic body.
  bool velocities = false;
  bool static_bodies = true;  ///< false: skip fixed bodies (the ground) in draw_body
};

template <typename D, typename T>
concept DebugDrawer = Scalar<T> && requires(D& d, const DrawnBody<T>& b, const Contact<T>& c,
                                            const DrawnVelocity<T>& v) {
  d.draw_body(b);
  d.draw_contact(c);
  d.draw_velocity(v);
};

/// Empty defaults: derive from it and define only what you draw (a derived member hides the
/// base one, so the walker calls yours).
template <Scalar T>
struct NullDebugDrawer {
  /// Draws nothing.
  void draw_body(const DrawnBody<T>&) {}
  /// Draws nothing.
  void draw_contact(const Contact<T>&) {}
  /// Draws nothing.
  void draw_velocity(const DrawnVelocity<T>&) {}
};

}  // namespace rigid
