#pragma once
// The integrators and orientation representations the property battery runs over: every
// test written against `Setup` runs for each (integrator, representation, scalar).

#include <string>
#include <tuple>

#include "rigid/core.hpp"

namespace rigid::testing {

template <typename IntegratorT, typename OrientationT>
struct Setup {
  using Integrator = IntegratorT;
  using Orientation = OrientationT;
  using T = typename OrientationT::Scalar;
  using StateT = State<OrientationT>;
};

template <typename O>
using IntegratorsFor = std::tuple<Setup<ExplicitEuler, O>, Setup<SemiImplicitEuler, O>,
                                  Setup<ExplicitMidpoint, O>, Setup<Heun, O>, Setup<Kutta3, O>,
                                  Setup<RungeKutta4, O>, Setup<LieEuler, O>, Setup<LieRungeKutta4, O>,
                                  Setup<GyroscopicImplicitEuler, O>, Setup<Split2, O>, Setup<Split4, O>>;

template <typename... Tuples>
using Concat = decltype(std::tuple_cat(std::declval<Tuples>()...));

template <typename T>
using AllIntegrators = Concat<IntegratorsFor<MatrixOrientation<T>>, IntegratorsFor<QuaternionOrientation<T>>>;

using AllSetups = Concat<AllIntegrators<float>, AllIntegrators<double>, AllIntegrators<long double>>;
using DoubleSetups = AllIntegrators<double>;
using PreciseSetups = Concat<AllIntegrators<double>, AllIntegrators<long double>>;

// Whether a scheme advances the orientation through the exponential map.
template <typename I> constexpr bool moves_on_group = false;
template <typename B> constexpr bool moves_on_group<LieRungeKutta<B>> = true;
template <> constexpr bool moves_on_group<GyroscopicImplicitEuler> = true;
template <> constexpr bool moves_on_group<SemiImplicitEuler> = true;  // by the Cayley map
template <> constexpr bool moves_on_group<Split2> = true;  // exact rotations about body axes
template <> constexpr bool moves_on_group<Split4> = true;

template <typename T> constexpr const char* scalar_name = "float";
template <> constexpr const char* scalar_name<double> = "double";
template <> constexpr const char* scalar_name<long double> = "long double";

// "rk4 / quaternion / double": ctest names template-list cases by index, so every battery
// case logs this first, and a failure says which combination it was.
template <typename S>
std::string setup_name() {
  return std::string(S::Integrator::name) + " / " + std::string(S::Orientation::name) + " / " +
         scalar_name<typename S::T>;
}

template <typename T>
T eps() {
  return std::numeric_limits<T>::epsilon();
}

}  // namespace rigid::testing
