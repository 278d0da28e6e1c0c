#pragma once
/// @file
/// World's step (step(), which checks and restores, and advance(), stages 1-9 of world.hpp's file
/// comment) and measure_contacts(), defined out of the class. A member defined in the class is
/// inline, and the compiler instantiates it in every translation unit that uses it, explicit
/// instantiation declaration or not; these are not,
/// so `extern template class rigid::World<...>;` keeps a translation unit from instantiating them,
/// and they are most of the code a World instantiates (docs/build_time.md). world.hpp includes
/// this header at its end.

#include "rigid/world/world.hpp"

namespace rigid {

template <Scalar T, typename I, typename D>
  requires Integrator<I, MatrixOrientation<T>>
void World<T, I, D>::step(T h) {
  if (!(h > T(0)) || !std::isfinite(h)) throw InvalidArgument(detail::concat("step size must be finite and > 0, got ", h));
  store_.sort_awake();
  // Each applied load was finite, but their sum can overflow (two forces of 1e308 N): refused
  // here, naming the body, before anything changes (the contact solver would otherwise
  // carry the NaN to a neighbour, which the check at the end of the step names instead).
  // Only awake bodies carry loads: applying one wakes the body.
  for (const BodyIndex i : store_.awake())
    if (!store_.records[i].force.allFinite() || !store_.records[i].torque.allFinite())
      throw NumericalError(detail::concat("body ", i, ": the loads applied for this step sum to a non-finite force (",
                                          store_.records[i].force.transpose(), ") or torque (", store_.records[i].torque.transpose(),
                                          "); the world was left as it was"));
  // 0. the copy a failed step restores: the states of the bodies that move (a body woken
  //    within the step is logged by the store as it wakes)
  backup_.clear();
  for (const BodyIndex i : store_.awake()) backup_.emplace_back(i, store_.states[i]);
  for (const BodyIndex i : store_.kinematic()) backup_.emplace_back(i, store_.states[i]);
  store_.begin_wake_log();
  try {
    advance(h);
  } catch (...) {
    for (const auto& [i, state] : backup_) store_.states[i] = state;
    for (const auto& [i, state] : backup_) pairs_.cover(store_, i, D::enabled);
    store_.undo_wakes();
    throw;
  }
  store_.end_wake_log();
}

template <Scalar T, typename I, typename D>
  requires Integrator<I, MatrixOrientation<T>>
typename World<T, I, D>::Measurement World<T, I, D>::measure_contacts() {
  Measurement m;
  if constexpr (D::enabled) {
    const stages::Margins<T> margins{settings_, store_, T(0)};
    found_.clear();
    stages::detect_contacts(detector_, store_, pairs_.find(store_, margins, true), margins, found_);
    for (const auto& c : found_) {
      m.max_penetration = std::max(m.max_penetration, c.depth);
      m.contacts += stages::touching(c, settings_);
    }
    found_.clear();
  }
  return m;
}

template <Scalar T, typename I, typename D>
  requires Integrator<I, MatrixOrientation<T>>
void World<T, I, D>::advance(T h) {
  const stages::Margins<T> margins{settings_, store_, h};
  const stages::StepContext<T> step{store_, settings_, h, executor_};
  impacts_scratch_.clear();
  StageTimes times;
  detail::StageClock clock(settings_.time_stages);
  [[maybe_unused]] const std::size_t swept = D::enabled ? sweep_.classify(store_, settings_, h) : 0;
  if constexpr (D::enabled) {
    stages::find_contacts(detector_, store_, pairs_, margins, found_, woken_, executor_, contact_parts_,
                          [&] { clock.lap(times.pairs); });
    if (joints_.joints().ignores_any())
      found_.erase(std::remove_if(found_.begin(), found_.end(),
                                  [&](const Contact<T>& c) { return joints_.joints().ignores(c.body_a, c.body_b); }),
                   found_.end());
  } else {
    found_.clear();
  }
  clock.lap(times.contacts);
  solve_.cache().build(found_, store_, settings_, executor_);
  solver_bodies_.begin(store_, executor_);
  for_each_batch([&](auto& batch) { batch.prepare(step, solver_bodies_); });
  clock.lap(times.constraints);
  solver_bodies_.kick(store_, settings_, h, executor_);
  for_each_batch([&](auto& batch) { batch.warm_start(solver_bodies_); });
  for (int it = 0; it < settings_.solver.velocity_iterations; ++it)
    for_each_batch([&](auto& batch) { batch.solve_velocity(solver_bodies_); });
  clock.lap(times.velocities);
  for_each_batch([&](auto& batch) { batch.finish_velocity(step, solver_bodies_); });
  clock.lap(times.shock);
  const T t0 = time_;
  flight_.begin({store_, settings_, integrator_, detector_, pairs_.boxes(), impacts_scratch_});
  stages::integrate_positions(
      store_, solver_bodies_.bodies(), h, [&](BodyIndex i) { flight_.fly(i, t0, h); }, executor_);
  clock.lap(times.integrate);
  const T penetration_after = solve_.solve_position(step, solver_bodies_);
  joints_.solve_position(step, solver_bodies_);
  solver_bodies_.commit(store_, executor_);
  clock.lap(times.positions);
  if constexpr (D::enabled) {
    if (swept > 0)
      sweep_.run({store_, settings_, integrator_, detector_, pairs_.tree(), backup_, impacts_scratch_},
                 solve_.cache().constraints(), t0, h,
                 [&](BodyIndex a, BodyIndex b) { return joints_.joints().ignores_any() && joints_.joints().ignores(a, b); });
  }
  clock.lap(times.continuous);
  for (const auto& set : {&store_.awake(), &store_.kinematic()})
    for (const BodyIndex i : *set)
      if (!store_.states[i].all_finite())
        throw NumericalError(detail::concat("step from t = ", time_, " (h = ", h, ") made the state of body ", i,
                                          " non-finite; the world was left as it was"));
  for_each_batch([&](auto& batch) { batch.store(step, solver_bodies_); });
  contacts_.swap(found_);
  impacts_.swap(impacts_scratch_);
  for (const BodyIndex i : store_.awake()) store_.records[i].force.setZero(), store_.records[i].torque.setZero();
  time_ = t0 + h;
  // The queries between steps see the bodies where they are now (also those about to sleep).
  for (const auto& set : {&store_.awake(), &store_.kinematic()})
    for (const BodyIndex i : *set) pairs_.cover(store_, i, D::enabled);
  clock.lap(times.finish);
  if (settings_.sleeping) sleep_.update(store_, solve_.cache().cache(), joints_.links(), settings_, h);
  clock.lap(times.sleep);
  diagnostics_ = diagnose_(store_, contacts_, solve_.cache().cache(), impacts_, settings_, time_, penetration_after);
  diagnostics_.joints = joints_.active_count();
  diagnostics_.max_joint_error = joints_.max_error();
  diagnostics_.max_joint_angle_error = joints_.max_angle_error();
  clock.lap(times.diagnostics);
  diagnostics_.stage_seconds = times;
}

}  // namespace rigid
