// Bad input gets an exception that names what is wrong, raised before anything changes.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "integrator_list.hpp"

using namespace rigid;
using namespace rigid::testing;
using Catch::Matchers::Contains;

TEMPLATE_TEST_CASE("mass properties reject impossible bodies with the value named", "[body][bad-input]",
                   float, double, long double) {
  using T = TestType;
  using MP = MassProperties<T>;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK_THROWS_WITH(MP::solid_sphere(T(0), T(1)), Contains("mass") && Contains("0"));
  CHECK_THROWS_WITH(MP::solid_sphere(T(-2), T(1)), Contains("mass") && Contains("-2"));
  CHECK_THROWS_WITH(MP::solid_sphere(nan, T(1)), Contains("mass"));
  CHECK_THROWS_WITH(MP::solid_sphere(T(1), T(-1)), Contains("radius"));
  CHECK_THROWS_WITH(MP::solid_box(T(1), Vec3<T>(T(1), T(0), T(1))), Contains("box side"));
  CHECK_THROWS_WITH(MP::from_principal(T(1), Vec3<T>(T(1), T(-1), T(1))), Contains("positive definite"));
  CHECK_THROWS_WITH(MP::from_principal(T(1), Vec3<T>(T(1), T(1), T(3))), Contains("triangle inequality"));
  Mat3<T> asymmetric = Mat3<T>::Identity();
  asymmetric(0, 1) = T(0.1);
  CHECK_THROWS_WITH(MP(T(1), asymmetric), Contains("not symmetric"));
  Mat3<T> non_finite = Mat3<T>::Identity();
  non_finite(2, 2) = std::numeric_limits<T>::infinity();
  CHECK_THROWS_WITH(MP(T(1), non_finite), Contains("non-finite"));
  // A thin plate sits exactly on the triangle inequality and is a valid body.
  CHECK_NOTHROW(MP::from_principal(T(1), Vec3<T>(T(1), T(2), T(3))));
  CHECK_THROWS_AS(MP::solid_sphere(T(0), T(1)), InvalidArgument);
}

TEMPLATE_TEST_CASE("a lamina's moments pass the triangle inequality in every scalar, a violation does not",
                   "[body][bad-input]", float, double, long double) {
  using T = TestType;
  using MP = MassProperties<T>;
  // 0.7 + 1.9 = 2.6 in decimal: a lamina (I3 = I1 + I2 for any plane mass distribution). As
  // doubles the three are each rounded (0.7 -> 0.69999999999999996, 1.9 -> 1.8999999999999999,
  // 2.6 -> 2.6000000000000001), so in long double I1 + I2 - I3 = -2.2e-16, i.e. -8.5e-17 of I3:
  // far beyond 64 eps of long double (6.9e-18), within the stated 4 eps of double (8.9e-16).
  const double I1 = 0.7, I2 = 1.9, I3 = 2.6;
  CHECK_NOTHROW(MP::from_principal(T(1), Vec3<T>(T(I1), T(I2), T(I3))));
  // The same lamina computed in T: a 3 x 5 plate of mass 12 has 25, 9 and 34 about its axes.
  CHECK_NOTHROW(MP::from_principal(T(12), Vec3<T>(T(12) * T(25) / T(12), T(12) * T(9) / T(12), T(34))));
  // A real violation is rejected and named: 0.7 + 1.9 < 2.7 by 0.1, 3.7 % of I3.
  CHECK_THROWS_WITH(MP::from_principal(T(1), Vec3<T>(T(0.7), T(1.9), T(2.7))),
                    Contains("triangle inequality") && Contains("2.7"));
  // The boundary: the tolerance is 64 eps of T (the eigensolver) + 4 eps of double (the input).
  // Half of it past the bound is accepted, twice it rejected (each product below rounds by
  // at most eps_T, a small part of either margin).
  const T tol = T(64) * std::numeric_limits<T>::epsilon() + T(4) * T(std::numeric_limits<double>::epsilon());
  const T sum = T(I1) + T(I2);
  CHECK_NOTHROW(MP::from_principal(T(1), Vec3<T>(T(I1), T(I2), sum * (T(1) + tol / T(2)))));
  CHECK_THROWS_WITH(MP::from_principal(T(1), Vec3<T>(T(I1), T(I2), sum * (T(1) + T(2) * tol))),
                    Contains("triangle inequality"));
  // A general (rotated) lamina tensor goes through the eigensolver: the plate above turned by
  // 0.3 rad about (1, 2, 2) / 3.
  const Vec3<T> axis = Vec3<T>(T(1), T(2), T(2)) / T(3);
  const Mat3<T> R = Eigen::AngleAxis<T>(T(0.3), axis).toRotationMatrix();
  const Mat3<T> I = R * Vec3<T>(T(25), T(9), T(34)).asDiagonal() * R.transpose();
  CHECK_NOTHROW(MP(T(12), I));
}

TEMPLATE_LIST_TEST_CASE("a step with bad input throws and leaves the state untouched", "[integrate][bad-input]",
                        AllSetups) {
  INFO(setup_name<TestType>());
  using T = typename TestType::T;
  using O = typename TestType::Orientation;
  const auto m = MassProperties<T>::solid_box(T(1), Vec3<T>(T(1), T(2), T(3)));
  const State<O> original = make_state<O>(m, Vec3<T>(T(1), T(2), T(3)), O::identity(),
                                          Vec3<T>(T(0.5), T(0), T(0)), Vec3<T>(T(0), T(1), T(2)));
  typename TestType::Integrator integrator;
  const T inf = std::numeric_limits<T>::infinity();
  const T nan = std::numeric_limits<T>::quiet_NaN();

  State<O> s = original;
  CHECK_THROWS_WITH(integrator.step(s, m, T(0), T(0), NoForces{}), Contains("step size h") && Contains("0"));
  CHECK_THROWS_WITH(integrator.step(s, m, T(0), T(-0.1), NoForces{}), Contains("-0.1"));
  CHECK_THROWS_AS(integrator.step(s, m, T(0), inf, NoForces{}), InvalidArgument);
  CHECK_THROWS_AS(integrator.step(s, m, T(0), nan, NoForces{}), InvalidArgument);
  CHECK_THROWS_WITH(integrator.step(s, m, nan, T(0.1), NoForces{}), Contains("time t"));
  CHECK(s == original);

  State<O> bad = original;
  bad.p_world.x() = nan;
  CHECK_THROWS_WITH(integrator.step(bad, m, T(0), T(0.01), NoForces{}), Contains("p_world"));
  CHECK(std::isnan(bad.p_world.x()));
  CHECK(bad.x_world == original.x_world);
  CHECK(bad.L_world == original.L_world);

  // A force field that returns NaN: the step throws NumericalError and the state is unchanged.
  s = original;
  ForceSet<O> broken;
  broken.add_callback([](T, const State<O>&, ForceAccumulator<T>& acc) {
    acc.add_force(Vec3<T>(std::numeric_limits<T>::quiet_NaN(), T(0), T(0)));
  });
  CHECK_THROWS_AS(integrator.step(s, m, T(0), T(0.01), broken), NumericalError);
  CHECK(s == original);
}

TEMPLATE_TEST_CASE("gyroscopic-implicit-euler rejects fewer than one Newton iteration, naming the count",
                   "[integrate][bad-input]", float, double, long double) {
  using T = TestType;
  const auto m = MassProperties<T>::solid_box(T(1), Vec3<T>(T(1), T(2), T(3)));
  const MatrixState<T> original = make_state<MatrixOrientation<T>>(m, Vec3<T>::Zero(), Mat3<T>::Identity(),
                                                                   Vec3<T>::Zero(), Vec3<T>(T(0), T(1), T(2)));
  GyroscopicImplicitEuler integrator;
  integrator.newton_iterations = 0;
  MatrixState<T> s = original;
  CHECK_THROWS_WITH(integrator.step(s, m, T(0), T(0.01), NoForces{}), Contains("newton_iterations") && Contains("0"));
  CHECK(s == original);
}

TEMPLATE_TEST_CASE("force set rejects non-finite and negative parameters", "[body][bad-input]", float, double,
                   long double) {
  using T = TestType;
  using O = MatrixOrientation<T>;
  ForceSet<O> forces;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK_THROWS_WITH(forces.set_gravity(Vec3<T>(T(0), nan, T(0))), Contains("gravity"));
  CHECK_THROWS_WITH(forces.set_linear_damping(T(-1)), Contains("linear damping") && Contains("-1"));
  CHECK_THROWS_WITH(forces.set_angular_damping(nan), Contains("angular damping"));
  CHECK_THROWS_WITH(forces.add_torque(Vec3<T>(nan, T(0), T(0))), Contains("torque"));
  CHECK_THROWS_WITH(forces.add_callback({}), Contains("empty"));
  // Nothing was changed by the rejected calls.
  CHECK(forces.gravity() == Vec3<T>(T(0), T(0), T(-9.81)));
}
