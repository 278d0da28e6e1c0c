#pragma once
/// @file
/// Collision detection (target rigid::collision, needs FCL, libccd and Qhull): shapes and their
/// mass properties, the narrow phase, the broad phase, time of impact.

#include "rigid/collision/aabb_tree.hpp"
#include "rigid/collision/collider.hpp"
#include "rigid/collision/compound.hpp"
#include "rigid/collision/compound_contacts.hpp"
#include "rigid/collision/contact.hpp"
#include "rigid/collision/convex_hull.hpp"
#include "rigid/collision/filter.hpp"
#include "rigid/collision/manifold.hpp"
#include "rigid/collision/mass.hpp"
#include "rigid/collision/narrow_phase.hpp"
#include "rigid/collision/point_query.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/ray_cast.hpp"
#include "rigid/collision/shape_cast.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/collision/time_of_impact.hpp"
