#pragma once
// Everything rigid offers. A scene without collision includes rigid/core.hpp instead and
// never needs FCL or libccd.

#include "rigid/core.hpp"
