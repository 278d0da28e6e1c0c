#pragma once
// Every integrator the library offers.

#include "rigid/integrate/gyroscopic_implicit_euler.hpp"
#include "rigid/integrate/integrator.hpp"
#include "rigid/integrate/lie_runge_kutta.hpp"
#include "rigid/integrate/runge_kutta.hpp"
#include "rigid/integrate/semi_implicit_euler.hpp"
