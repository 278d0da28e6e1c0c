#pragma once
/// @file
/// Everything rigid simulates with: the core (rigid/core.hpp), collision (rigid/collision.hpp),
/// the world with contacts (rigid::CollisionWorld) and the debug-draw hook. Needs Eigen, FCL,
/// libccd and Qhull (target rigid::collision or rigid::rigid); a scene without collision
/// includes rigid/core.hpp instead and never needs them. File input and output (rigid/io/:
/// OBJ/STL readers, glTF export) is not included: it needs compiled libraries of its own
/// (tinyobjloader, tinygltf) that a simulation does not, so it has its own header,
/// rigid/io.hpp, and target rigid::io.

#include "rigid/core.hpp"

#include "rigid/collision.hpp"
#include "rigid/debug/draw_world.hpp"
#include "rigid/debug/shape_mesh.hpp"
#include "rigid/world/all.hpp"
#include "rigid/world/collision_world.hpp"
#include "rigid/world/queries.hpp"
