#pragma once
/// @file
/// The loop of conservative advancement (Mirtich 1996, "Impulse-based dynamic simulation of
/// rigid body systems", PhD thesis, §2.3), shared by every time-of-impact search of the library
/// (collision/time_of_impact.hpp along interpolated poses, the world's exact impact times along
/// the integrator's trajectory, its continuous collision along both bodies' paths): only the
/// distance function and the speed bound differ between them.
///
/// If no point of one body moves relative to the other faster than mu (distance per unit of
/// the search's time), two surfaces d apart at time t cannot touch before t + d / mu. Stepping
/// by that bound never steps over the first contact, and lands on it in one step for a pure
/// translation along the separating direction at speed mu.

#include "rigid/math/types.hpp"

namespace rigid {

/// Where conservative advancement stopped.
template <Scalar T>
struct Advancement {
  /// How the search ended.
  enum class Result {
    touching,  ///< the distance came within the tolerance at `time`
    apart,     ///< the next safe step leaves the horizon: no contact within it
    gave_up    ///< the step limit was reached; `time` is still safe (apart)
  };
  Result result = Result::apart;  ///< how it ended
  T time = T(0);                  ///< the last time reached (its distance was evaluated)
  T distance = T(0);              ///< the distance there
  T previous_time = T(0);         ///< the time before (the start if no step was taken)
  T previous_distance = T(0);     ///< the distance there
  int steps = 0;                  ///< advancements taken (distance evaluations after the start)
};

/// Advances from time 0, where the distance is d0 (> tolerance, evaluated by the caller), by
/// safe steps d / mu until distance(t) <= tolerance (touching), the next step would pass the
/// horizon (apart), or max_steps steps were taken (gave up). mu <= 0: nothing approaches (apart).
template <Scalar T, typename Distance>
[[nodiscard]] Advancement<T> advance_to_touch(Distance&& distance, T d0, T mu, T horizon, T tolerance, int max_steps) {
  using R = typename Advancement<T>::Result;
  Advancement<T> a;
  a.distance = a.previous_distance = d0;
  if (!(mu > T(0))) return a;
  for (;;) {
    if (a.distance <= tolerance) {
      a.result = R::touching;
      return a;
    }
    if (a.steps == max_steps) {
      a.result = R::gave_up;
      return a;
    }
    const T next = a.time + a.distance / mu;
    if (!(next <= horizon)) {
      a.result = R::apart;
      return a;
    }
    a.previous_time = a.time, a.previous_distance = a.distance;
    a.time = next;
    a.distance = distance(next);
    ++a.steps;
  }
}

}  // namespace rigid
