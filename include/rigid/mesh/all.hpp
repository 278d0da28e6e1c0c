#pragma once
/// @file
/// The mesh module's Eigen-only part: mesh type, welding, validation, mass properties,
/// principal frame and test shapes. File readers live in rigid/io/ (target rigid::io).

#include "rigid/mesh/integrals.hpp"
#include "rigid/mesh/mass_properties.hpp"
#include "rigid/mesh/numbering.hpp"
#include "rigid/mesh/operations.hpp"
#include "rigid/mesh/primitives/tessellation.hpp"
#include "rigid/mesh/principal_axes.hpp"
#include "rigid/mesh/principal_body.hpp"
#include "rigid/mesh/triangle_mesh.hpp"
#include "rigid/mesh/validation.hpp"
#include "rigid/mesh/weld.hpp"
