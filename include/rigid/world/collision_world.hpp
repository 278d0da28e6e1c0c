#pragma once
// A world with contacts (needs rigid::collision): World<T, I, FclDetector<T>>.

#include "rigid/integrate/semi_implicit_euler.hpp"
#include "rigid/world/all.hpp"
#include "rigid/world/fcl_detector.hpp"

namespace rigid {

template <Scalar T, typename I = SemiImplicitEuler>
using CollisionWorld = World<T, I, FclDetector<T>>;

}  // namespace rigid
