#pragma once
// Everything rigid offers. A scene without collision includes rigid/core.hpp instead and
// never needs FCL or libccd.

#include "rigid/core.hpp"

#include "rigid/world/all.hpp"
#include "rigid/debug/draw_world.hpp"
#include "rigid/debug/shape_mesh.hpp"

#if defined(RIGID_HAS_COLLISION)
#include "rigid/collision.hpp"
#include "rigid/world/collision_world.hpp"
#endif

#if defined(RIGID_HAS_IO)
#include "rigid/io/mesh_reader.hpp"
#include "rigid/io/recording.hpp"
#endif
