// An integrator step allocates nothing (docs/conventions.md, "Allocation"): counted by replacing
// the global operator new.
#include <catch2/catch.hpp>

#include "allocation_counter.hpp"
#include "integrator_list.hpp"

using namespace rigid;
using namespace rigid::testing;

TEMPLATE_LIST_TEST_CASE("a step makes no heap allocation, with or without loads", "[integrate]", AllSetups) {
  INFO(setup_name<TestType>());
  using T = typename TestType::T;
  using O = typename TestType::Orientation;
  const auto m = MassProperties<T>::solid_box(T(1), Vec3<T>(T(1), T(2), T(3)));
  State<O> s = make_state<O>(m, Vec3<T>::Zero(), O::identity(), Vec3<T>(T(1), T(0), T(0)),
                             Vec3<T>(T(0.3), T(2), T(1)));
  // Set up (and allocate) the force set before counting; evaluating it must not allocate.
  ForceSet<O> loads;
  loads.set_linear_damping(T(0.1))
      .set_angular_damping(T(0.01))
      .add_force_at_body_point(Vec3<T>(T(0), T(0), T(1)), Vec3<T>(T(0.5), T(0), T(0)))
      .add_callback([](T t, const State<O>&, ForceAccumulator<T>& acc) { acc.add_torque(Vec3<T>(t, T(0), T(0))); });
  typename TestType::Integrator integrator;
  const T h = T(1e-3);
  const long long before = heap_allocations();
  integrate_steps(integrator, s, m, T(0), h, 100, NoForces{});
  integrate_steps(integrator, s, m, T(0.1), h, 100, loads);
  CHECK(heap_allocations() - before == 0);
}
