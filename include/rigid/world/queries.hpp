#pragma once
/// @file
/// The scene queries against a World, each through its broad phase and with a QueryFilter
/// (groups, masks, a callback to skip bodies):
///
///   queries/ray.hpp            cast_ray, cast_ray_all, cast_ray_any
///   queries/shape_cast.hpp     cast_shape, cast_shape_all: a swept bounded shape
///   queries/overlap.hpp        overlap: the bodies a shape at a pose touches; overlap_point
///   queries/closest_point.hpp  closest_point (one body), nearest_body (within a distance)
///
/// The rays need only rigid::core (world/all.hpp includes them); the others use the narrow
/// phase and FCL (rigid::collision).
///
/// Every result names a body by its id and carries a world point and the body's outward normal
/// (the contact normal's convention, the body as B).

#include "rigid/world/queries/closest_point.hpp"
#include "rigid/world/queries/overlap.hpp"
#include "rigid/world/queries/ray.hpp"
#include "rigid/world/queries/shape_cast.hpp"
