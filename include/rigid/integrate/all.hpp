#pragma once
/// @file
/// Every integrator the library offers.

#include "rigid/integrate/exact_free.hpp"
#include "rigid/integrate/gyroscopic_implicit_euler.hpp"
#include "rigid/integrate/integrator.hpp"
#include "rigid/integrate/lie_runge_kutta.hpp"
#include "rigid/integrate/runge_kutta.hpp"
#include "rigid/integrate/semi_implicit_euler.hpp"
#include "rigid/integrate/splitting.hpp"
#include "rigid/integrate/torque_free_solution.hpp"
