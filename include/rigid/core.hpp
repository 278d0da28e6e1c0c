#pragma once
/// @file
/// Everything that needs only Eigen: math, bodies, forces, integrators, mesh mass properties.

#include "rigid/body/derived.hpp"
#include "rigid/body/forces.hpp"
#include "rigid/body/mass_properties.hpp"
#include "rigid/body/orientation.hpp"
#include "rigid/body/state.hpp"
#include "rigid/error.hpp"
#include "rigid/integrate/all.hpp"
#include "rigid/math/elliptic.hpp"
#include "rigid/math/quaternion.hpp"
#include "rigid/math/skew.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/math/types.hpp"
#include "rigid/mesh/all.hpp"
#include "rigid/version.hpp"
