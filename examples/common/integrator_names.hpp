#pragma once
// Run-time selection of a compile-time integrator by the name the examples accept.

#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "rigid/core.hpp"

namespace rigid::examples {

using Integrators = std::tuple<ExplicitEuler, SemiImplicitEuler, ExplicitMidpoint, Heun, Kutta3, RungeKutta4,
                               LieEuler, LieRungeKutta4, GyroscopicImplicitEuler, Split2, Split4, ExactFree,
                               ExactFreeKick>;

inline std::vector<std::string> integrator_names() {
  return std::apply([](auto... integrators) { return std::vector<std::string>{std::string(decltype(integrators)::name)...}; },
                    Integrators{});
}

// Calls visit(integrator) with a default-constructed integrator whose name is `name`;
// returns false if there is none.
template <typename Visitor>
bool with_integrator(std::string_view name, Visitor&& visit) {
  return std::apply(
      [&](auto... integrators) {
        return ((decltype(integrators)::name == name ? (visit(decltype(integrators){}), true) : false) || ...);
      },
      Integrators{});
}

}  // namespace rigid::examples
