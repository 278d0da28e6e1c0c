#pragma once
/// @file
/// World's add_body and remove_body, defined out of the class (as the step is, world/step.hpp,
/// which says why); world.hpp includes this header at its end.

#include "rigid/world/world.hpp"

namespace rigid {

template <Scalar T, typename I, typename D>
  requires Integrator<I, MatrixOrientation<T>>
BodyId World<T, I, D>::add_body(const BodyDesc<T>& d) {
  const std::size_t n = store_.count();  // the new body, in the messages
  if (!d.position.allFinite() || !d.orientation.allFinite() || !d.velocity.allFinite() ||
      !d.angular_velocity_world.allFinite() || !d.angular_velocity_body.allFinite())
    throw InvalidArgument(detail::concat("body ", n, ": non-finite initial pose or velocity"));
  if (d.angular_velocity_world != Vec3<T>::Zero() && d.angular_velocity_body != Vec3<T>::Zero())
    throw InvalidArgument(detail::concat("body ", n, ": angular velocity given in both frames (world ",
                                         d.angular_velocity_world.transpose(), ", body ",
                                         d.angular_velocity_body.transpose(), "): give one"));
  require_valid_pose(Pose<T>{d.position, d.orientation}, "initial pose");
  require_valid(d.material);
  if (d.type == BodyType::dynamic && !d.mass)
    throw InvalidArgument(detail::concat("body ", n, ": a dynamic body needs mass properties"));
  if (d.shape && d.type == BodyType::dynamic && !is_bounded(*d.shape))
    throw InvalidArgument(detail::concat("body ", n, ": a half-space can only be fixed or kinematic"));
  const Vec3<T> w_world = d.angular_velocity_world + d.orientation * d.angular_velocity_body;
  if (d.type == BodyType::fixed && (d.velocity != Vec3<T>::Zero() || w_world != Vec3<T>::Zero()))
    throw InvalidArgument(detail::concat("body ", n, ": a fixed body cannot move"));
  // Fixed and kinematic bodies carry unit mass properties so that their state stores the
  // velocities as p = v and L = w; contacts see them as infinitely heavy. The shape is
  // copy-constructed, not assigned: GCC 12 at -O3 warns (falsely) that an assigned shape
  // variant's index may be uninitialised.
  BodyRecord<T> b{.type = d.type,
                  .mass = d.type == BodyType::dynamic ? *d.mass : MassProperties<T>::from_principal(T(1), Vec3<T>::Ones()),
                  .shape = d.shape,
                  .material = d.material,
                  .filter = d.filter};
  b.bullet = d.bullet;
  if (d.shape) {
    b.half_space = !is_bounded(*d.shape);
    b.radius = std::holds_alternative<Sphere<T>>(*d.shape) ? std::get<Sphere<T>>(*d.shape).radius : T(0);
    b.mesh = has_mesh(*d.shape);
    if (!b.half_space) b.thickness = inner_radius(*d.shape), b.outer_radius = bounding_radius(*d.shape);
  }
  BodyState s;
  s.x_world = d.position;
  s.orientation = d.orientation;
  s.p_world = b.mass.mass() * d.velocity;
  s.L_world = inertia_world(b.mass, s) * w_world;
  const BodyIndex i = store_.add(std::move(b), s);
  if constexpr (D::enabled) {
    if (d.shape) detector_.add(i, *d.shape);
  }
  pairs_.add(i, store_.records[i], store_.pose(i), settings_.broad_phase_margin);
  return store_.id(i);
}

template <Scalar T, typename I, typename D>
  requires Integrator<I, MatrixOrientation<T>>
void World<T, I, D>::remove_body(BodyId id) {
  const BodyIndex i = checked(id);
  store_.wake_island(i);
  // What it touched last step wakes: its support may be gone.
  for (const auto& c : solve_.cache().cache())
    if (c.a == i || c.b == i) store_.wake_island(c.a == i ? c.b : c.a);
  // Its joints go with it.
  JointStore<T>& joints = joints_.joints();
  for (std::uint32_t j = 0; j < joints.size(); ++j)
    if (joints.alive(j) && (joints[j].a == i || joints[j].b == i)) remove_joint(joints.id(j));
  if (store_.records[i].shape && !store_.records[i].half_space) pairs_.remove(store_.records[i]);
  if constexpr (D::enabled) {
    if (store_.records[i].shape) detector_.remove(i);
  }
  solve_.cache().forget(i);
  contacts_.erase(std::remove_if(contacts_.begin(), contacts_.end(),
                                 [i](const Contact<T>& c) { return c.body_a == i || c.body_b == i; }),
                  contacts_.end());
  store_.sort_awake();
  store_.remove(i);
}

}  // namespace rigid
