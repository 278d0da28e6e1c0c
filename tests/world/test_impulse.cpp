// The impulse of DESIGN.md §2 and the material combine rule, against their defining
// properties (not against the code's own formula).
#include <catch2/catch.hpp>

#include <cmath>

#include "rigid/response/impulse.hpp"
#include "rigid/response/material.hpp"
#include "rigid/body/mass_properties.hpp"
#include "rigid/math/so3.hpp"

using namespace rigid;

TEMPLATE_TEST_CASE("the collision impulse gives v_rel+ = -e v_rel- at the contact point", "[response]", float, double,
                   long double) {
  using T = TestType;
  // A tumbling box hits a static plane with a corner: the normal relative velocity of the
  // material point after the impulse must be -e times the one before. Round-off tolerance.
  const auto m = MassProperties<T>::solid_box(T(2), Vec3<T>(T(1), T(2), T(0.5)));
  const Mat3<T> R = so3_exp(Vec3<T>(T(0.3), T(-0.2), T(0.7)));
  ImpulseBody<T> a, ground;
  a.inv_mass = m.inverse_mass();
  a.inv_inertia = R * m.I_body_inverse() * R.transpose();
  a.v = Vec3<T>(T(1), T(0.5), T(-3));
  a.w = Vec3<T>(T(2), T(-1), T(0.5));
  const Vec3<T> ra = R * Vec3<T>(T(-0.5), T(1), T(-0.25));
  const Vec3<T> rb = Vec3<T>::Zero(), n = Vec3<T>::UnitZ();
  const T e = T(0.6);
  const T before = n.dot(relative_velocity(a, ra, ground, rb));
  REQUIRE(before < T(0));
  const Vec3<T> p0 = a.v / a.inv_mass;
  const T j = collision_impulse(a, ra, ground, rb, n, e);
  apply_impulse(a, ra, ground, rb, Vec3<T>(j * n));
  const T after = n.dot(relative_velocity(a, ra, ground, rb));
  const T tol = T(100) * std::numeric_limits<T>::epsilon() * std::abs(before);
  CHECK(std::abs(after + e * before) < tol);
  CHECK(j > T(0));
  // The impulse is j n: momentum changes by exactly that.
  CHECK((a.v / a.inv_mass - p0 - j * n).norm() < tol * T(10));
  // Separating or resting contacts get nothing.
  CHECK(collision_impulse(a, ra, ground, rb, n, e) == T(0));
}

TEST_CASE("friction in an impact stays within the Coulomb cone and never adds energy", "[response]") {
  const auto m = MassProperties<double>::solid_sphere(1.0, 0.5);
  ImpulseBody<double> a, b;
  a.inv_mass = 1.0;
  a.inv_inertia = Mat3<double>::Identity() * m.I_body_inverse()(0, 0);
  a.v = Vec3<double>(5, 0, -1);  // grazing: the slip cannot be stopped by mu j
  const Vec3<double> ra(0, 0, -0.5), rb = Vec3<double>::Zero(), n = Vec3<double>::UnitZ();
  auto energy = [&] { return 0.5 * a.v.squaredNorm() + 0.5 * a.w.dot(a.w / a.inv_inertia(0, 0)); };
  const double e0 = energy();
  const Vec3<double> v0 = a.v;
  const double j = resolve_impact(a, ra, b, rb, n, 0.5, 0.2);
  const Vec3<double> dp = a.v - v0;  // m = 1
  CHECK(j == Approx(1.5));           // (1 + e) * 1
  CHECK(std::hypot(dp.x(), dp.y()) <= 0.2 * j * (1 + 1e-12));
  CHECK(energy() <= e0);
}

TEST_CASE("materials combine symmetrically: sqrt(mu_a mu_b), max(e_a, e_b)", "[response]") {
  const Material<double> a{0.2, 0.5}, b{0.8, 0.0};
  CHECK(combine_friction(a, b) == 0.0);
  CHECK(combine_friction(a, a) == Approx(0.5));
  CHECK(combine_restitution(a, b) == 0.8);
  CHECK(combine_restitution(b, a) == 0.8);
  CHECK_THROWS_AS(require_valid(Material<double>{1.5, 0.5}), InvalidArgument);
  CHECK_THROWS_AS(require_valid(Material<double>{0.5, -1.0}), InvalidArgument);
}
