// Mass properties, state conversions, derived quantities and force accumulation.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>

#include "integrator_list.hpp"

using namespace rigid;
using namespace rigid::testing;

namespace {

// Independent answer for a primitive's inertia: I = sum m_i (r.r E - r r^T) over the cells of
// a uniform grid whose centres fall inside the solid (midpoint rule). For a body with a curved
// surface the error is O(1/N) from cells cut by the surface; N = 200 puts it near 1%.
// Every solid tested is symmetric under reflection in the three coordinate planes, and so is
// the grid (N even, cells centred on the planes' sides): the products of inertia vanish and
// each moment is eight times that of the positive octant, which is all that is summed.
Mat3<double> grid_inertia(double mass, const Vec3<double>& half_extent,
                          const std::function<bool(const Vec3<double>&)>& inside, int N) {
  REQUIRE(N % 2 == 0);
  Vec3<double> second_moments = Vec3<double>::Zero();  // sum of x^2, y^2, z^2 over the octant
  long count = 0;
  const Vec3<double> cell = 2.0 * half_extent / N;
  for (int i = N / 2; i < N; ++i)
    for (int j = N / 2; j < N; ++j)
      for (int k = N / 2; k < N; ++k) {
        const Vec3<double> r = -half_extent + cell.cwiseProduct(Vec3<double>(i + 0.5, j + 0.5, k + 0.5));
        if (!inside(r)) continue;
        second_moments += r.cwiseProduct(r);
        ++count;
      }
  const double sum = second_moments.sum();
  const Vec3<double> moments(sum - second_moments.x(), sum - second_moments.y(), sum - second_moments.z());
  return mass / double(count) * Mat3<double>(moments.asDiagonal());
}

}  // namespace

TEST_CASE("primitive inertias match a direct volume sum", "[body]") {
  const int N = 120;
  SECTION("box: the grid sum converges as 1/N^2, the closed form must agree to 1e-4") {
    const Vec3<double> sides(1.0, 2.0, 3.0);
    const auto box = MassProperties<double>::solid_box(2.0, sides);
    const auto grid = grid_inertia(2.0, sides / 2, [](const Vec3<double>&) { return true; }, N);
    CHECK((box.I_body() - grid).norm() / box.I_body().norm() <= 1e-4);
  }
  SECTION("sphere, cylinder and capsule: agree to the grid's O(1/N) surface error, 3%") {
    const double r = 0.5, h = 0.8;
    const auto sphere = MassProperties<double>::solid_sphere(3.0, r);
    const auto sphere_grid = grid_inertia(3.0, Vec3<double>::Constant(r),
                                          [&](const Vec3<double>& p) { return p.norm() <= r; }, N);
    CHECK((sphere.I_body() - sphere_grid).norm() / sphere.I_body().norm() <= 0.03);

    const auto cylinder = MassProperties<double>::solid_cylinder(3.0, r, h);
    const auto cylinder_grid =
        grid_inertia(3.0, Vec3<double>(r, r, h / 2),
                     [&](const Vec3<double>& p) { return p.head<2>().norm() <= r && std::abs(p.z()) <= h / 2; }, N);
    CHECK((cylinder.I_body() - cylinder_grid).norm() / cylinder.I_body().norm() <= 0.03);

    const auto capsule = MassProperties<double>::solid_capsule(3.0, r, h);
    const auto capsule_grid = grid_inertia(3.0, Vec3<double>(r, r, h / 2 + r), [&](const Vec3<double>& p) {
      const double z = std::clamp(p.z(), -h / 2, h / 2);
      return (p - Vec3<double>(0, 0, z)).norm() <= r;
    }, N);
    CHECK((capsule.I_body() - capsule_grid).norm() / capsule.I_body().norm() <= 0.03);
  }
}

TEMPLATE_TEST_CASE("primitive closed forms and their limits", "[body]", float, double, long double) {
  using T = TestType;
  using MP = MassProperties<T>;
  const T tol = T(16) * eps<T>();
  // A capsule with no cylinder is a sphere; a cube is isotropic.
  const MP capsule = MP::solid_capsule(T(2), T(0.3), T(0));
  const MP sphere = MP::solid_sphere(T(2), T(0.3));
  CHECK((capsule.I_body() - sphere.I_body()).norm() <= tol * sphere.I_body().norm());
  CHECK(sphere.isotropic());
  CHECK(MP::solid_box(T(1), Vec3<T>::Constant(T(0.5))).isotropic());
  CHECK_FALSE(MP::solid_box(T(1), Vec3<T>(T(1), T(2), T(3))).isotropic());
  // Box: I_x = m (b^2 + c^2) / 12 for sides (a, b, c).
  const MP box = MP::solid_box(T(12), Vec3<T>(T(1), T(2), T(3)));
  CHECK(std::abs(box.I_body()(0, 0) - T(13)) <= T(13) * tol);
  CHECK(std::abs(box.I_body()(1, 1) - T(10)) <= T(10) * tol);
  CHECK(std::abs(box.I_body()(2, 2) - T(5)) <= T(5) * tol);
  CHECK((box.I_body() * box.I_body_inverse() - Mat3<T>::Identity()).norm() <= tol);
  CHECK(box.inverse_mass() == T(1) / T(12));
}

TEMPLATE_TEST_CASE("matrix and quaternion states convert both ways", "[body]", float, double, long double) {
  using T = TestType;
  MatrixState<T> s;
  s.x_world = Vec3<T>(T(1), T(2), T(3));
  s.orientation = so3_exp<T>(Vec3<T>(T(0.4), T(-1.3), T(2.2)));
  s.p_world = Vec3<T>(T(-1), T(0), T(4));
  s.L_world = Vec3<T>(T(0.1), T(0.2), T(-0.3));
  const QuaternionState<T> q = to_quaternion_state(s);
  CHECK(std::abs(q.orientation.norm() - T(1)) <= T(4) * eps<T>());
  CHECK((q.R_wb() - s.R_wb()).norm() <= T(16) * eps<T>());
  const MatrixState<T> back = to_matrix_state(q);
  CHECK((back.orientation - s.orientation).norm() <= T(16) * eps<T>());
  CHECK(back.x_world == s.x_world);
  CHECK(back.p_world == s.p_world);
  CHECK(back.L_world == s.L_world);
}

TEMPLATE_TEST_CASE("all_finite tells a non-finite component from large finite ones", "[body]", float, double,
                   long double) {
  using T = TestType;
  // The fast path sums the components; a sum of large finite values overflows to inf, which
  // must not be taken for a non-finite state.
  const T big = std::numeric_limits<T>::max() / T(2);
  MatrixState<T> s;
  s.x_world = Vec3<T>(big, big, big);
  s.p_world = Vec3<T>(big, big, T(0));
  CHECK(s.all_finite());
  for (const T bad : {std::numeric_limits<T>::infinity(), -std::numeric_limits<T>::infinity(),
                      std::numeric_limits<T>::quiet_NaN()}) {
    MatrixState<T> a = s;
    a.orientation(2, 1) = bad;
    CHECK_FALSE(a.all_finite());
    QuaternionState<T> q;
    q.L_world.y() = bad;
    CHECK_FALSE(q.all_finite());
  }
}

using OneSchemeEveryRepresentation =
    Concat<std::tuple<Setup<RungeKutta4, MatrixOrientation<float>>, Setup<RungeKutta4, QuaternionOrientation<float>>>,
           std::tuple<Setup<RungeKutta4, MatrixOrientation<double>>, Setup<RungeKutta4, QuaternionOrientation<double>>>,
           std::tuple<Setup<RungeKutta4, MatrixOrientation<long double>>,
                      Setup<RungeKutta4, QuaternionOrientation<long double>>>>;

TEMPLATE_LIST_TEST_CASE("derived quantities follow their definitions", "[body]", OneSchemeEveryRepresentation) {
  using T = typename TestType::T;
  using O = typename TestType::Orientation;
  const auto m = MassProperties<T>::solid_box(T(3), Vec3<T>(T(1), T(2), T(3)));
  const Mat3<T> R = so3_exp<T>(Vec3<T>(T(0.3), T(0.2), T(-0.9)));
  const Vec3<T> v(T(1), T(-2), T(0.5)), w_body(T(0.3), T(-1), T(2));
  const State<O> s = make_state<O>(m, Vec3<T>(T(5), T(0), T(1)), O::from_matrix(R), v, w_body);
  const T tol = T(64) * eps<T>();

  CHECK((velocity(m, s) - v).norm() <= tol * v.norm());
  // w_world = R w_body, and I_world^-1 is the inverse of R I0 R^T.
  CHECK((angular_velocity(m, s) - R * w_body).norm() <= tol * w_body.norm());
  CHECK((angular_velocity_body(m, s) - w_body).norm() <= tol * w_body.norm());
  CHECK((inverse_inertia_world(m, s) * inertia_world(m, s) - Mat3<T>::Identity()).norm() <= tol * T(10));
  // Kinetic energy: 1/2 m v^2 + 1/2 w_body . I0 w_body (the body-frame form, computed independently).
  const T expected_energy = T(0.5) * m.mass() * v.squaredNorm() + T(0.5) * w_body.dot(m.I_body() * w_body);
  CHECK(std::abs(kinetic_energy(m, s) - expected_energy) <= tol * expected_energy);
  // A material point: v + w x r.
  const Vec3<T> r_body(T(0.5), T(1), T(-1.5));
  const Vec3<T> point = body_point_to_world(s, r_body);
  CHECK((point - (R * r_body + s.x_world)).norm() <= tol * T(10));
  CHECK((point_velocity(m, s, point) - (v + (R * w_body).cross(R * r_body))).norm() <= tol * T(10));
  // Angular momentum about the origin: x x p + L.
  CHECK((angular_momentum_about_origin(s) - (s.x_world.cross(m.mass() * v) + s.L_world)).norm() <= tol * T(10));
  // The same spin given in the world frame, w_world = R w_body, makes the same state.
  const State<O> sw =
      make_state<O>(m, Vec3<T>(T(5), T(0), T(1)), O::from_matrix(R), v, WorldAngularVelocity<T>{Vec3<T>(R * w_body)});
  CHECK((sw.L_world - s.L_world).norm() <= tol * T(10) * s.L_world.norm());
}

TEMPLATE_TEST_CASE("forces accumulate into f = sum f_i and tau = sum (x_i - x) x f_i", "[body]", float, double,
                   long double) {
  using T = TestType;
  using O = MatrixOrientation<T>;
  const auto m = MassProperties<T>::solid_box(T(2), Vec3<T>(T(1), T(1), T(2)));
  const Mat3<T> R = so3_exp<T>(Vec3<T>(T(0), T(0), std::numbers::pi_v<T> / 2));  // body x -> world y
  const State<O> s = make_state<O>(m, Vec3<T>(T(1), T(1), T(1)), R, Vec3<T>(T(1), T(0), T(0)),
                                   Vec3<T>(T(0), T(0), T(2)));
  const T tol = T(64) * eps<T>();

  ForceSet<O> forces;
  forces.set_gravity(Vec3<T>(T(0), T(0), T(-10)))
      .set_linear_damping(T(0.5))
      .set_angular_damping(T(0.25))
      .add_torque(Vec3<T>(T(0), T(1), T(0)))
      // Force along world z at body point (1, 0, 0), which is world (1, 2, 1): lever arm world y.
      .add_force_at_body_point(Vec3<T>(T(0), T(0), T(3)), Vec3<T>(T(1), T(0), T(0)))
      .add_callback([](T t, const State<O>& state, ForceAccumulator<T>& acc) {
        acc.add_force_at_point(Vec3<T>(t, T(0), T(0)), state.x_world + Vec3<T>(T(0), T(0), T(1)));
      });
  const Wrench<T> load = forces(T(2), s, m);
  // By hand: gravity (0,0,-20), damping -0.5 v = (-0.5,0,0), body-point force (0,0,3),
  // callback (2,0,0) at lever (0,0,1).
  const Vec3<T> f_expected(T(-0.5) + T(2), T(0), T(-20) + T(3));
  // Torques: applied (0,1,0); angular damping -0.25 w with w = R (0,0,2) = (0,0,2);
  // lever (0,1,0) x (0,0,3) = (3,0,0); lever (0,0,1) x (2,0,0) = (0,2,0).
  const Vec3<T> tau_expected(T(3), T(1) + T(2), T(-0.5));
  CHECK((load.force - f_expected).norm() <= tol * T(20));
  CHECK((load.torque - tau_expected).norm() <= tol * T(20));
}
