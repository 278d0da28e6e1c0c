// Bad input to the Eigen-only entry points hardened for issue 7: each throws the library's
// InvalidArgument with a message naming the bad value, before anything changes. (The
// integrators' step checks, mass properties and force sets are covered by
// tests/core/test_bad_input.cpp; mesh validation by tests/mesh/test_mesh_validation.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/core.hpp"
#include "rigid/integrate/all.hpp"
#include "rigid/mesh/all.hpp"
#include "rigid/world/all.hpp"

using namespace rigid;
using Catch::Matchers::Contains;
using O = MatrixOrientation<double>;

namespace {
const double not_a_number = std::numeric_limits<double>::quiet_NaN();
const double infinity = std::numeric_limits<double>::infinity();
}  // namespace

TEST_CASE("integrate_steps rejects a negative step count before stepping", "[hardening][integrate]") {
  const auto m = MassProperties<double>::solid_box(1, Vec3<double>(1, 2, 3));
  const State<O> s0 = make_state<O>(m, Vec3<double>::Zero(), O::identity(), Vec3<double>::UnitX(), Vec3<double>(0, 1, 2));
  State<O> s = s0;
  CHECK_THROWS_WITH(integrate_steps(RungeKutta4{}, s, m, 0.0, 0.01, -3, NoForces{}), Contains("step count") && Contains("-3"));
  CHECK(s == s0);
  // Zero steps is a valid no-op that returns t0.
  CHECK(integrate_steps(RungeKutta4{}, s, m, 2.0, 0.01, 0, NoForces{}) == 2.0);
  CHECK(s == s0);
}

TEST_CASE("torque_free_flow rejects non-positive moments, a non-finite momentum or time", "[hardening][integrate]") {
  const Vec3<double> J(1, 2, 3), M(0.1, 1, 0.2);
  CHECK_THROWS_WITH(torque_free_flow<double>(Vec3<double>(1, 0, 3), M, 1.0), Contains("principal moments") && Contains("0"));
  CHECK_THROWS_WITH(torque_free_flow<double>(Vec3<double>(1, -2, 3), M, 1.0), Contains("-2"));
  CHECK_THROWS_WITH(torque_free_flow<double>(Vec3<double>(1, infinity, 3), M, 1.0), Contains("inf"));
  CHECK_THROWS_WITH(torque_free_flow<double>(J, Vec3<double>(not_a_number, 1, 0), 1.0), Contains("angular momentum") && Contains("nan"));
  CHECK_THROWS_WITH(torque_free_flow<double>(J, M, not_a_number), Contains("time") && Contains("nan"));
  CHECK_THROWS_AS(torque_free_flow<double>(J, M, infinity), InvalidArgument);
  // The valid call still works: the flow conserves |M| (the closed form's first integral).
  CHECK(torque_free_flow<double>(J, M, 1.5).M.norm() == Approx(M.norm()).epsilon(1e-14));
}

TEST_CASE("relative_weld_tolerance rejects a negative or non-finite factor, naming it", "[hardening][mesh]") {
  TriangleMesh<double> m;
  m.vertices = {Vec3<double>(0, 0, 0), Vec3<double>(3, 4, 0)};
  CHECK_THROWS_WITH(relative_weld_tolerance(m, -0.5), Contains("relative weld tolerance") && Contains("-0.5"));
  CHECK_THROWS_WITH(relative_weld_tolerance(m, not_a_number), Contains("nan"));
  CHECK_THROWS_AS(relative_weld_tolerance(m, infinity), InvalidArgument);
  // The diagonal of the box spanned by (0, 0, 0) and (3, 4, 0) is 5.
  CHECK(relative_weld_tolerance(m, 0.5) == 2.5);
}

TEST_CASE("a world step whose loads overflow throws NumericalError naming the body and changes nothing",
          "[hardening][world]") {
  // apply_force checks each force for finiteness, but their sum may still overflow: two
  // forces of 1e308 N add up to infinity. The step must then refuse, name the body and leave
  // every state, the time and the pending loads as they were (a second attempt fails alike).
  World<double> world;
  BodyDesc<double> d;
  d.mass = MassProperties<double>::solid_sphere(1.0, 0.5);
  const BodyId first = world.add_body(d);
  d.position = Vec3<double>(3, 0, 0);
  const BodyId id = world.add_body(d);
  world.step(0.01);
  const auto s0 = world.state(first), s1 = world.state(id);
  const double t0 = world.time();
  world.apply_force(id, Vec3<double>(1e308, 0, 0));
  world.apply_force(id, Vec3<double>(1e308, 0, 0));
  for (int attempt = 0; attempt < 2; ++attempt) {
    CHECK_THROWS_WITH(world.step(0.01), Contains("body 1"));
    CHECK(world.state(first) == s0);
    CHECK(world.state(id) == s1);
    CHECK(world.time() == t0);
  }
}
