#pragma once
/// @file
/// Stage 5 of the step, the position update:
///   kinematic  x += h v, R <- exp(h w) R at its prescribed velocity;
///   in contact momenta from the solved velocities at R_n, then semi-implicit Euler positions
///              x_{n+1} = x_n + h v_{n+1}, R_{n+1} = cay(h w_{n+1}) R_n (into the solver's
///              poses: the position projection moves them next);
///   free       the world's integrator, between exact impacts (stages/free_flight.hpp);
///   fixed and sleeping bodies are not touched.
///
/// In:  the solver's bodies after the velocity solve (by index: every kinematic and awake
///      body has one); each record's in_contact.
/// Out: the states at t + h (free and kinematic bodies), the solver's poses (bodies in contact).

#include <cstddef>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/error.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/executor.hpp"

namespace rigid::stages {

/// The file comment's update of every body; fly(i) moves a free body i over the step (a
/// NumericalError it throws is re-thrown naming the body).
/// The bodies in contact are shared out on ex (each writes only its own state); the free ones
/// fly after them on the calling thread (free flight reads only the poses of others, which
/// neither pass changes), in the awake order.
template <Scalar T, typename Fly>
void integrate_positions(BodyStore<T>& store, std::vector<SolverBody<T>>& bodies, T h, Fly&& fly,
                         const ExecutorRef& ex = {}) {
  for (const BodyIndex i : store.kinematic()) {
    auto& s = store.states[i];
    s.x_world += h * s.p_world;
    if (s.L_world != Vec3<T>::Zero()) s.orientation = so3_exp<T>(Vec3<T>(h * s.L_world)) * s.orientation;
    bodies[i].x = s.x_world, bodies[i].R = s.orientation;
  }
  const std::vector<BodyIndex>& awake = store.awake();
  detail::for_each_range(ex, awake.size(), 512, [&](std::size_t first, std::size_t last) {
    for (std::size_t k = first; k < last; ++k) {
      const BodyIndex i = awake[k];
      const BodyRecord<T>& b = store.records[i];
      if (!b.in_contact) continue;
      auto& s = store.states[i];
      SolverBody<T>& sb = bodies[i];
      s.p_world = b.mass.mass() * sb.dyn.v;
      s.L_world = inertia_world(b.mass, s) * sb.dyn.w;
      sb.x = s.x_world + h * sb.dyn.v;
      sb.R = so3_cayley<T>(Vec3<T>(h * sb.dyn.w)) * s.orientation;
    }
  });
  for (const BodyIndex i : awake) {
    if (store.records[i].in_contact) continue;
    try {
      fly(i);
    } catch (const NumericalError& e) {
      throw NumericalError(detail::concat("body ", i, ": ", e.what()));
    }
  }
}

}  // namespace rigid::stages
