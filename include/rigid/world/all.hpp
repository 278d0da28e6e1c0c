#pragma once
/// @file
/// The world: bodies, the step loop, contacts, sleeping, diagnostics. Without collision (the
/// default detector) it needs only rigid::core; include rigid/world/fcl_detector.hpp (target
/// rigid::collision) and use `World<T, I, FclDetector<T>>` for contacts, and
/// rigid/world/queries.hpp for the shape, overlap and point queries beside the rays.

#include "rigid/response/contact_solver.hpp"
#include "rigid/response/impulse.hpp"
#include "rigid/response/material.hpp"
#include "rigid/world/body.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/no_contacts.hpp"
#include "rigid/world/queries/ray.hpp"  // the rest of world/queries.hpp needs rigid::collision
#include "rigid/world/world.hpp"
#include "rigid/world/state_hash.hpp"
