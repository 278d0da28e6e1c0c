// Bad input to the collision and file-reading entry points hardened for issue 7, and a
// non-finite step in a world with contacts: each throws the library's exception with a
// message naming the bad value, and nothing changes. (Shapes, poses and the broad phase's
// checks are covered by tests/collision/; the readers' parse errors by tests/mesh/test_io.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/collision/convex_hull.hpp"
#include "rigid/collision/time_of_impact.hpp"
#include "rigid/io/mesh_reader.hpp"
#include "scenes/scenes.hpp"

using namespace rigid;
using Catch::Matchers::Contains;

namespace {
const double not_a_number = std::numeric_limits<double>::quiet_NaN();
const double infinity = std::numeric_limits<double>::infinity();

std::shared_ptr<ConvexHullData<double>> tetrahedron_hull() {
  auto d = std::make_shared<ConvexHullData<double>>();
  d->vertices = {Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0), Vec3<double>(0, 1, 0), Vec3<double>(0, 0, 1)};
  d->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return d;
}
}  // namespace

TEST_CASE("a convex hull shape checks hand-made data before the collision code dereferences it",
          "[hardening][collision]") {
  CHECK_THROWS_WITH(ConvexHull<double>(nullptr), Contains("null"));
  auto few = tetrahedron_hull();
  few->triangles.pop_back();
  CHECK_THROWS_WITH(ConvexHull<double>(few), Contains("at least 4") && Contains("3"));
  auto out_of_range = tetrahedron_hull();
  out_of_range->triangles[2] = {0, 3, 9};
  CHECK_THROWS_WITH(ConvexHull<double>(out_of_range), Contains("triangle 2") && Contains("index 9"));
  auto non_finite = tetrahedron_hull();
  non_finite->vertices[1].y() = not_a_number;
  CHECK_THROWS_WITH(ConvexHull<double>(non_finite), Contains("vertex 1") && Contains("nan"));
  // Valid data, by hand or from the builder, is accepted and collides.
  const Collider<double> hull{ConvexHull<double>(tetrahedron_hull())};
  const Collider<double> built{make_convex_hull(tetrahedron_hull()->vertices)};
  const Collider<double> ground(HalfSpace<double>{});
  // The tetrahedron's lowest vertex at z = -0.1: one contact 0.1 deep, normal +z (B -> A).
  const auto c = contacts(hull, Pose<double>{Vec3<double>(0, 0, -0.1), Mat3<double>::Identity()}, ground, Pose<double>{});
  REQUIRE_FALSE(c.empty());
  double deepest = 0;
  for (const auto& k : c) deepest = std::max(deepest, k.depth);
  CHECK(deepest == Approx(0.1).epsilon(1e-9));
  CHECK(built.convex());
}

TEST_CASE("contact options with a negative or non-finite distance are refused before any contact is added",
          "[hardening][collision]") {
  const Collider<double> a(Sphere<double>(0.5)), b(Sphere<double>(0.5));
  const Pose<double> pa{Vec3<double>(0, 0, 0.9), Mat3<double>::Identity()}, pb{};
  std::vector<Contact<double>> out(1);  // one contact already there: it must stay alone
  ContactOptions<double> bad;
  bad.margin = -1e-3;
  CHECK_THROWS_WITH(append_contacts(a, pa, 0, b, pb, 1, out, bad), Contains("margin") && Contains("-0.001"));
  bad = {};
  bad.margin = not_a_number;
  CHECK_THROWS_WITH(append_contacts(a, pa, 0, b, pb, 1, out, bad), Contains("margin") && Contains("nan"));
  bad = {};
  bad.merge_distance = infinity;
  CHECK_THROWS_WITH(append_contacts(a, pa, 0, b, pb, 1, out, bad), Contains("merge distance") && Contains("inf"));
  bad = {};
  bad.manifold_reach = -0.02;
  CHECK_THROWS_WITH(append_contacts(a, pa, 0, b, pb, 1, out, bad), Contains("manifold reach") && Contains("-0.02"));
  CHECK(out.size() == 1);
  // Two unit spheres 0.9 apart overlap by 0.1: the valid call appends that one contact.
  CHECK(append_contacts(a, pa, 0, b, pb, 1, out) == 1);
  CHECK(out.back().depth == Approx(0.1).epsilon(1e-12));
}

TEST_CASE("time of impact options out of range are refused, naming the value", "[hardening][collision]") {
  const Collider<double> s(Sphere<double>(0.1)), g(HalfSpace<double>{});
  const Pose<double> a0{Vec3<double>(0, 0, 1), Mat3<double>::Identity()}, a1{Vec3<double>(0, 0, -1), Mat3<double>::Identity()};
  const Pose<double> b{};
  TimeOfImpactOptions<double> o;
  o.distance_tolerance = -1;
  CHECK_THROWS_WITH(conservative_advancement(s, a0, a1, g, b, b, o), Contains("distance tolerance") && Contains("-1"));
  CHECK_THROWS_WITH(bisection(s, a0, a1, g, b, b, o), Contains("distance tolerance"));
  o = {};
  o.time_tolerance = not_a_number;
  CHECK_THROWS_WITH(bisection(s, a0, a1, g, b, b, o), Contains("time tolerance") && Contains("nan"));
  o = {};
  o.max_iterations = 0;
  CHECK_THROWS_WITH(conservative_advancement(s, a0, a1, g, b, b, o), Contains("max_iterations") && Contains("0"));
  o = {};
  o.samples = -5;
  CHECK_THROWS_WITH(bisection(s, a0, a1, g, b, b, o), Contains("samples") && Contains("-5"));
  // Defaults: the sphere's surface meets z = 0 at s = 0.9 / 2 of the step.
  const auto hit = conservative_advancement(s, a0, a1, g, b, b);
  CHECK(hit.hit);
  CHECK(hit.time == Approx(0.45).margin(1e-6));
}

TEST_CASE("recentred refuses a non-finite offset", "[hardening][collision]") {
  const Shape<double> hull{ConvexHull<double>(tetrahedron_hull())};
  CHECK_THROWS_WITH(recentred(hull, Vec3<double>(0, not_a_number, 0)), Contains("offset") && Contains("nan"));
  const Shape<double> moved = recentred(hull, Vec3<double>(1, 0, 0));
  CHECK(std::get<ConvexHull<double>>(moved).data->vertices[0] == Vec3<double>(-1, 0, 0));
}

TEST_CASE("mesh readers refuse a NaN or infinite weld tolerance before reading", "[hardening][io]") {
  const std::string stl = "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                          "endloop\nendfacet\nendsolid t\n";
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  io::ReadOptions<double> bad;
  bad.weld_relative_tolerance = not_a_number;
  CHECK_THROWS_WITH(io::parse_stl<double>(stl, bad), Contains("weld_relative_tolerance") && Contains("nan"));
  CHECK_THROWS_WITH(io::parse_obj<double>(obj, bad), Contains("weld_relative_tolerance"));
  bad.weld_relative_tolerance = infinity;
  CHECK_THROWS_AS(io::parse_stl<double>(stl, bad), io::ReadError);
  // Checked before the file is opened: the message is about the option, not the missing file.
  CHECK_THROWS_WITH(io::read_mesh<double>("does-not-exist.stl", bad), Contains("weld_relative_tolerance"));
  // -inf disables welding like any negative value: the three corners stay three vertices.
  io::ReadOptions<double> off;
  off.weld_relative_tolerance = -infinity;
  CHECK(io::parse_stl<double>(stl, off).vertices.size() == 3);
}

// The world checks the summed loads before the step: without that check the contact solver
// carried the NaN to the box below, and the end-of-step scan named body 1.
TEST_CASE("a world step with contacts whose loads overflow names the body and restores the world",
          "[hardening][world]") {
  // Two unit cubes stacked on the ground, at rest: both are in contact, so the step goes
  // through the contact solver (not the free-flight integrator). The top box (id 2) gets two
  // forces of 1e308 N, which sum to infinity. The step must throw NumericalError naming body
  // 2, the one whose load was bad, and leave every state and the time as they were.
  CollisionWorld<double> w;
  const auto ids = scenes::stack(w, 2);
  for (int i = 0; i < 5; ++i) w.step(1.0 / 60.0);
  const auto s1 = w.state(ids[0]), s2 = w.state(ids[1]);
  const double t0 = w.time();
  w.apply_force(ids[1], Vec3<double>(0, 0, 1e308));
  w.apply_force(ids[1], Vec3<double>(0, 0, 1e308));
  std::string message;
  try {
    w.step(1.0 / 60.0);
  } catch (const NumericalError& e) {
    message = e.what();
  }
  INFO("message: " << message);
  CHECK_THAT(message, Contains("body " + std::to_string(ids[1].index)));
  CHECK(w.state(ids[0]) == s1);
  CHECK(w.state(ids[1]) == s2);
  CHECK(w.time() == t0);
}
