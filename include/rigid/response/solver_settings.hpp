#pragma once
/// @file
/// The contact solver's iteration counts and tolerances (WorldSettings::solver), apart from the
/// solver so that the world's settings need not include it.

#include <algorithm>
#include <limits>

#include "rigid/math/types.hpp"

namespace rigid {

/// The contact solver's iteration counts and tolerances.
template <Scalar T>
struct SolverSettings {
  int velocity_iterations = 10;      ///< Gauss-Seidel sweeps of the contact velocity solve
  int position_iterations = 4;       ///< sweeps of the position projection at most
  T restitution_threshold = T(0.1);  ///< m/s: slower impacts are plastic (resting contact)
  int collision_sweeps = 16;         ///< collision pass: sweeps over the contacts at most
  int shock_iterations = 4;          ///< per level of the shock-propagation pass (0: off)
  T baumgarte = T(0.2);              ///< fraction of the penetration removed per position iteration
  T linear_slop = std::max(T(2e-6), T(256) * std::numeric_limits<T>::epsilon());  ///< m: penetration left in place
  T max_correction = T(0.2);         ///< m per position iteration
  T shock_mass_ratio = T(4);         ///< position shock pass where the upper body is this much heavier
  /// A world's contact solve of at least this many manifolds (pairs in contact) runs level by
  /// level in graph colours (stages/solve_schedule.hpp: the order that lets threads share it,
  /// the same on any number of threads); smaller ones sweep the manifolds in pair order, on the
  /// calling thread. Off by default (never): a coloured step is slower on one thread than one
  /// in pair order (the bodies a colour's manifolds read lie anywhere in memory), and its sweep
  /// order converges a cold-started stack less well (tests/stress/test_world_stress.cpp, the
  /// pyramid; benchmarks/RESULTS.md, "The step on threads"). 1 024 shares the solve of large
  /// scenes out; 0 colours every solve.
  int colouring_min_manifolds = std::numeric_limits<int>::max();
};

}  // namespace rigid
