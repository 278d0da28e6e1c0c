#pragma once
/// @file
/// A world with contacts (needs rigid::collision): `World<T, I, FclDetector<T>>`.

#include "rigid/integrate/exact_free.hpp"
#include "rigid/integrate/semi_implicit_euler.hpp"
#include "rigid/world/all.hpp"
#include "rigid/world/fcl_detector.hpp"

namespace rigid {

/// The accurate default: free flight along the exact flow (ExactFreeKick) and exact impact
/// times against fixed bodies (WorldSettings::exact_toi).
template <Scalar T, typename I = ExactFreeKick>
using CollisionWorld = World<T, I, FclDetector<T>>;

/// The fast first-order world: semi-implicit Euler in free flight; construct it with
/// `WorldSettings<T>::fast()` to leave out the exact impact times as well.
template <Scalar T>
using FastCollisionWorld = World<T, SemiImplicitEuler, FclDetector<T>>;

}  // namespace rigid
