#pragma once
/// @file
/// Where a step's time goes: the wall time of each stage of the last step, kept when
/// WorldSettings::time_stages is on (off by default: two clock reads a stage, some 40 ns).
/// The stages are those of world.hpp's file comment; a stage shared out on threads is timed
/// from its start to the end of its last task, so the shares show what stays serial.

#include <chrono>

namespace rigid {

/// Seconds of wall time per stage of one step.
struct StageTimes {
  double pairs = 0;        ///< 1a: boxes, the tree, the pairs (stages/find_pairs.hpp)
  double contacts = 0;     ///< 1b: narrow phase, the islands it wakes (stages/narrow_phase.hpp)
  double constraints = 0;  ///< 2: constraints from the contacts, their preparation, the collision pass
  double velocities = 0;   ///< 3-4: velocity update, warm start, velocity iterations
  double shock = 0;        ///< 4: shock propagation, the joints' velocity projection
  double integrate = 0;    ///< 5: the position update, free flight
  double positions = 0;    ///< 6: position projection (contacts and joints)
  double continuous = 0;   ///< 6b: continuous collision
  double finish = 0;       ///< 7: checks, the warm-start cache, the boxes the queries see
  double sleep = 0;        ///< 8: sleeping
  double diagnostics = 0;  ///< 9: the step's figures
  /// Adds each stage's time of `o` (a sum over steps).
  StageTimes& operator+=(const StageTimes& o) {
    pairs += o.pairs, contacts += o.contacts, constraints += o.constraints, velocities += o.velocities;
    shock += o.shock, integrate += o.integrate, positions += o.positions, continuous += o.continuous;
    finish += o.finish, sleep += o.sleep, diagnostics += o.diagnostics;
    return *this;
  }
  /// f(name, seconds) for each stage, in step order, named as the fields are.
  template <typename F>
  void for_each(F&& f) const {
    f("pairs", pairs), f("contacts", contacts), f("constraints", constraints), f("velocities", velocities);
    f("shock", shock), f("integrate", integrate), f("positions", positions), f("continuous", continuous);
    f("finish", finish), f("sleep", sleep), f("diagnostics", diagnostics);
  }
  /// Their sum (s).
  [[nodiscard]] double total() const {
    return pairs + contacts + constraints + velocities + shock + integrate + positions + continuous + finish + sleep +
           diagnostics;
  }
};

namespace detail {

/// Laps of a steady clock into StageTimes' fields; does nothing when off.
class StageClock {
 public:
  /// Starts timing now if on.
  explicit StageClock(bool on) : on_(on) {
    if (on_) last_ = std::chrono::steady_clock::now();
  }
  /// Adds the time since the last lap (or the start) to `into`.
  void lap(double& into) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    into += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace detail
}  // namespace rigid
