#pragma once
/// @file
/// What an integrator must provide: a name (the one the examples accept), its order, and
/// a step that advances one body's state by h under a force field, throwing before any
/// change on bad input and leaving the state as it was if the result is not finite.

#include <concepts>
#include <string_view>

#include "rigid/integrate/step_common.hpp"

namespace rigid {

template <typename I, typename O>
concept Integrator = OrientationRepresentation<O> &&
    requires(const I& integrator, State<O>& s, const MassProperties<typename O::Scalar>& m,
             typename O::Scalar t, typename O::Scalar h, const NoForces& forces) {
      { I::name } -> std::convertible_to<std::string_view>;
      { I::order } -> std::convertible_to<int>;
      { integrator.step(s, m, t, h, forces) } -> std::same_as<void>;
    };

/// n steps of size h from time t0; returns the final time t0 + n h (accumulated as t0 + i h,
/// not by repeated addition, so long runs do not drift in time). n < 0 is InvalidArgument.
template <OrientationRepresentation O, Integrator<O> I, ForceField<O> F>
typename O::Scalar integrate_steps(const I& integrator, State<O>& s,
                                   const MassProperties<typename O::Scalar>& m,
                                   typename O::Scalar t0, typename O::Scalar h, long long n,
                                   const F& forces) {
  using T = typename O::Scalar;
  if (n < 0) throw InvalidArgument(detail::concat("integrate_steps: step count must be >= 0, got ", n));
  for (long long i = 0; i < n; ++i) integrator.step(s, m, t0 + T(i) * h, h, forces);
  return t0 + T(n) * h;
}

}  // namespace rigid
