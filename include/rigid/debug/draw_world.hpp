#pragma once
/// @file
/// debug_draw(world, drawer): walks a World's public state and calls the drawer
/// (rigid/debug/drawer.hpp) for every body, every contact of the last step and, if asked, every
/// velocity. Reads only; costs nothing unless called, and never allocates.

#include "rigid/debug/drawer.hpp"

namespace rigid {

/// W is any rigid::World<T, I, D>: the walker uses only its public accessors.
template <typename W, typename D>
  requires DebugDrawer<D, typename W::Scalar>
void debug_draw(const W& world, D& drawer, const DebugDrawOptions& options = {}) {
  using T = typename W::Scalar;
  if (options.bodies) {
    world.for_each_body([&](BodyId id) {
      const BodyType type = world.type(id);
      if (type == BodyType::fixed && !options.static_bodies) return;
      const auto& shape = world.shape(id);
      drawer.draw_body(DrawnBody<T>{id, type, world.sleeping(id), shape ? &*shape : nullptr, world.pose(id)});
    });
  }
  if (options.contacts)
    for (const Contact<T>& c : world.contacts()) drawer.draw_contact(c);
  if (options.velocities) {
    world.for_each_body([&](BodyId id) {
      if (world.type(id) == BodyType::fixed) return;
      drawer.draw_velocity(DrawnVelocity<T>{id, world.state(id).x_world, world.velocity(id), world.angular_velocity(id)});
    });
  }
}

}  // namespace rigid
