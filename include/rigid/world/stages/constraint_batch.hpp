#pragma once
/// @file
/// The constraint seam of the step: a batch is every constraint of one kind (the contacts, the
/// joints), solved over the same solver bodies (stages/solver_bodies.hpp) in the phases below,
/// each batch in turn within a phase, so a contact and a joint on one body see each other's
/// impulses within a sweep (Catto's sequential impulses, GDC 2005; Box2D v3 and Jolt solve
/// their contact and joint constraints in one loop the same way). A batch keeps its rows in
/// arrays of its own concrete types: no call through a pointer per row.
///
///   prepare(step, bodies)          the rows at the poses x_n; the immovable bodies it touches
///                                  reached (SolverBodies::reach), in_contact set on the awake
///                                  bodies it moves; a contact batch also runs the collision
///                                  pass here, with the velocities before this step's forces
///   (the velocity update, SolverBodies::kick)
///   warm_start(bodies)             last step's impulses applied
///   solve_velocity(bodies)         one Gauss-Seidel sweep (the world runs velocity_iterations)
///   finish_velocity(step, bodies)  after the sweeps: contacts' shock propagation; the joints'
///                                  projection onto their position constraints at t + h
///   (the position update, stages/integrate.hpp)
///   solve_position(step, bodies)   position passes (positions only); returns the largest
///                                  violation left (m)
///   store(step, bodies)            impulses kept for the next step's warm start, reactions

#include <concepts>

#include "rigid/world/body_store.hpp"
#include "rigid/world/executor.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/solver_bodies.hpp"

namespace rigid::stages {

/// What every phase of a constraint batch is given: the bodies, the world's settings, the step h (s).
template <Scalar T>
struct StepContext {
  BodyStore<T>& store;                ///< the bodies' records and states
  const WorldSettings<T>& settings;   ///< the world's settings
  T h;                                ///< the step (s)
  const ExecutorRef& executor;        ///< what the phases may share their work out on (world/executor.hpp)
};

/// A batch of constraints of one kind (the file comment has the phases and their order).
template <typename C, typename T>
concept ConstraintBatch = requires(C& c, const StepContext<T>& step, SolverBodies<T>& bodies) {
  c.prepare(step, bodies);
  c.warm_start(bodies);
  c.solve_velocity(bodies);
  c.finish_velocity(step, bodies);
  { c.solve_position(step, bodies) } -> std::convertible_to<T>;
  c.store(step, bodies);
};

}  // namespace rigid::stages
