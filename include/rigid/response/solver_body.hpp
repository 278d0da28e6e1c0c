#pragma once
/// @file
/// One body as the contact and joint solvers see it: the velocities the impulses change and the
/// pose the position passes move, copied from the world's states for the step and back.

#include "rigid/math/types.hpp"
#include "rigid/response/impulse.hpp"

namespace rigid {

/// One body as the solver sees it: what the impulses need and the pose the position pass moves.
template <Scalar T>
struct SolverBody {
  ImpulseBody<T> dyn;                      ///< inverse mass / inertia, velocities
  Vec3<T> x = Vec3<T>::Zero();             ///< centre of mass, world frame (m; moved by the position pass)
  Mat3<T> R = Mat3<T>::Identity();         ///< orientation R_wb, body to world (moved by the position pass)
  Vec3<T> L_correction = Vec3<T>::Zero();  ///< angular momentum the position pass moved (world, kg m^2/s)
};

}  // namespace rigid
