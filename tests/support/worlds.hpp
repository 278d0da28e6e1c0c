#pragma once
// The worlds most tests build, instantiated once for the whole suite (tests/CMakeLists.txt
// compiles cmake/world_instance.cpp.in once for each) rather than in every test program. An explicit
// instantiation declaration stops the step (World's out-of-line members, world/step.hpp) from
// being instantiated where it is in view, and the step is most of the code a World instantiates
// (docs/build_time.md has the figures). Include this header first; rigid_add_test links the
// instances.
#include "rigid/integrate/exact_free.hpp"
#include "rigid/world/world.hpp"

extern template class rigid::World<float>;
extern template class rigid::World<double>;
extern template class rigid::World<long double>;

#if defined(RIGID_HAS_COLLISION)
#include "rigid/world/collision_world.hpp"

extern template class rigid::World<float, rigid::ExactFreeKick, rigid::FclDetector<float>>;
extern template class rigid::World<double, rigid::ExactFreeKick, rigid::FclDetector<double>>;
extern template class rigid::World<long double, rigid::ExactFreeKick, rigid::FclDetector<long double>>;
#endif
