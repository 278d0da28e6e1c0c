#pragma once
// The Worlds the examples build, instantiated once for all of them (examples/CMakeLists.txt)
// instead of in each program: the extern template declarations stop the step from being
// instantiated where they are in view (docs/build_time.md shows an application the same).
// Included before anything else of rigid.
#include "rigid/integrate/exact_free.hpp"
#include "rigid/world/world.hpp"

extern template class rigid::World<double>;

#if defined(RIGID_HAS_COLLISION)
#include "rigid/world/collision_world.hpp"

extern template class rigid::World<double, rigid::ExactFreeKick, rigid::FclDetector<double>>;
#endif
