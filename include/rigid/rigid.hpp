#pragma once
// Everything rigid offers. A scene without collision includes rigid/core.hpp instead and
// never needs FCL or libccd.

#include "rigid/core.hpp"

#if defined(RIGID_HAS_COLLISION)
#include "rigid/collision.hpp"
#endif

#if defined(RIGID_HAS_IO)
#include "rigid/io/mesh_reader.hpp"
#endif
