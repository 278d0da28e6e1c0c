// Shapes: validation, support points, the convex hull, and mass properties (against the
// closed forms of MassProperties).
#include <catch2/catch.hpp>

#include "test_helpers.hpp"

using namespace rigid;

TEMPLATE_TEST_CASE("shapes reject invalid dimensions", "[collision][shapes]", float, double, long double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK_THROWS_AS(Sphere<T>(T(0)), InvalidArgument);
  CHECK_THROWS_AS(Sphere<T>(nan), InvalidArgument);
  CHECK_THROWS_AS(Box<T>(T(1), T(-1), T(1)), InvalidArgument);
  CHECK_THROWS_AS(Capsule<T>(T(1), T(-0.1)), InvalidArgument);
  CHECK_NOTHROW(Capsule<T>(T(1), T(0)));
  CHECK_THROWS_AS(Cylinder<T>(T(1), T(0)), InvalidArgument);
  CHECK_THROWS_AS(HalfSpace<T>(Vec3<T>::Zero(), T(0)), InvalidArgument);
  CHECK_THROWS_AS(Mesh<T>(TriangleMesh<T>{}), InvalidArgument);
  TriangleMesh<T> bad = test::cube_mesh<T>(Vec3<T>::Constant(T(1)));
  bad.triangles[0][1] = 99;
  CHECK_THROWS_AS(Mesh<T>(bad), InvalidArgument);
  // The half-space normal is normalised.
  CHECK(HalfSpace<T>(Vec3<T>(T(0), T(0), T(2)), T(1)).normal.isApprox(Vec3<T>::UnitZ()));
}

TEMPLATE_TEST_CASE("support points are the extreme points", "[collision][shapes]", float, double, long double) {
  using T = TestType;
  const T tol = T(64) * std::numeric_limits<T>::epsilon();
  const Vec3<T> d(T(0.3), T(-0.5), T(0.8));
  CHECK((support<T>(Box<T>(T(2), T(4), T(6)), d) - Vec3<T>(T(1), T(-2), T(3))).norm() <= tol);
  CHECK((support<T>(Sphere<T>(T(2)), d) - T(2) * d.normalized()).norm() <= tol);
  CHECK((support<T>(Capsule<T>(T(1), T(2)), d) - (Vec3<T>(T(0), T(0), T(1)) + d.normalized())).norm() <= tol);
  const Vec3<T> radial = Vec3<T>(d.x(), d.y(), T(0)).normalized();
  CHECK((support<T>(Cylinder<T>(T(1), T(2)), d) - (radial + Vec3<T>::UnitZ())).norm() <= tol);
}

TEMPLATE_TEST_CASE("convex hull of a point cloud", "[collision][shapes]", float, double, long double) {
  using T = TestType;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3<T>> pts = test::box_corners<T>(Vec3<T>(T(1), T(2), T(3)));
  for (int i = 0; i < 200; ++i) pts.push_back(Vec3<double>(u(rng), 2 * u(rng), 3 * u(rng)).cast<T>());
  const ConvexHull<T> hull = make_convex_hull(pts);
  // Interior points are dropped; the hull of a box cloud is the box: 8 vertices, 12 triangles.
  CHECK(hull.data->vertices.size() == 8);
  CHECK(hull.data->triangles.size() == 12);
  // Every input point is inside every face plane.
  for (const auto& t : hull.data->triangles) {
    const auto& v = hull.data->vertices;
    const Vec3<T> n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).normalized();
    for (const auto& p : pts) CHECK(n.dot(p - v[t[0]]) <= T(1e-4));
  }
  const auto mp = mass_properties<T>(hull, TotalMass<T>{T(3)});
  const auto box = MassProperties<T>::solid_box(T(3), Vec3<T>(T(2), T(4), T(6)));
  const T tol = std::is_same_v<T, float> ? T(1e-5) : T(1e-12);
  CHECK(std::abs(mp.volume - T(48)) <= tol * T(48));
  CHECK(mp.centre_of_mass.norm() <= tol);
  CHECK((mp.properties.I_body() - box.I_body()).norm() <= tol * box.I_body().norm());

  // Coplanar or too few points are rejected.
  CHECK_THROWS_AS(make_convex_hull<T>({Vec3<T>::Zero(), Vec3<T>::UnitX(), Vec3<T>::UnitY(), Vec3<T>(T(1), T(1), T(0))}),
                  InvalidArgument);
  CHECK_THROWS_AS(make_convex_hull<T>({Vec3<T>::Zero(), Vec3<T>::UnitX(), Vec3<T>::UnitY()}), InvalidArgument);
}

TEST_CASE("convex hull of points on a sphere approaches the ball", "[collision][shapes]") {
  using T = double;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3<T>> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(Vec3<T>(g(rng), g(rng), g(rng)).normalized());
  const ConvexHull<T> hull = make_convex_hull(pts);
  CHECK(hull.data->vertices.size() == 2000);  // every point is extreme
  // Euler: a triangulated sphere has F = 2V - 4.
  CHECK(hull.data->triangles.size() == 2 * hull.data->vertices.size() - 4);
  const auto mp = mass_properties<T>(hull, Density<T>{T(1)});
  const T ball = 4.0 / 3.0 * std::numbers::pi;
  CHECK(mp.volume < ball);
  CHECK(mp.volume > 0.99 * ball);  // 2000 random points: the inscribed polytope misses < 1 %
}

TEMPLATE_TEST_CASE("mesh mass properties by the divergence theorem", "[collision][shapes]", float, double, long double) {
  using T = TestType;
  const T tol = std::is_same_v<T, float> ? T(2e-5) : T(1e-11);
  const Vec3<T> h(T(0.5), T(1), T(1.5)), shift(T(3), T(-2), T(5));
  const Shape<T> cube = Mesh<T>(test::cube_mesh<T>(h, shift));
  const auto mp = mass_properties(cube, Density<T>{T(2)});
  CHECK(std::abs(mp.volume - T(6)) <= tol * T(6));
  CHECK((mp.centre_of_mass - shift).norm() <= tol * shift.norm());
  const auto box = MassProperties<T>::solid_box(T(12), T(2) * h);
  CHECK(std::abs(mp.properties.mass() - T(12)) <= tol * T(12));
  CHECK((mp.properties.I_body() - box.I_body()).norm() <= tol * box.I_body().norm());
  // Recentred, the centre of mass is the origin.
  CHECK(mass_properties(recentred(cube, mp.centre_of_mass), Density<T>{T(2)}).centre_of_mass.norm() <= tol * T(10));

  // The L prism: volume 6 h^3, centre of mass of three unit cubes' centres.
  const T a = T(1);
  const auto lp = mass_properties<T>(Mesh<T>(test::l_prism_mesh<T>(a)), Density<T>{T(1)});
  CHECK(std::abs(lp.volume - T(6)) <= tol * T(6));
  // Pieces: [-1,1]x[-1,1]x[-1,0] (volume 4, centre z -0.5) and [-1,0]x[-1,1]x[0,1] (volume 2, x -0.5, z 0.5).
  CHECK((lp.centre_of_mass - Vec3<T>(T(-1) / T(6), T(0), T(-1) / T(6))).norm() <= tol * T(10));
}

TEMPLATE_TEST_CASE("primitive mass properties are the closed forms", "[collision][shapes]", float, double, long double) {
  using T = TestType;
  const auto s = mass_properties<T>(Sphere<T>(T(2)), Density<T>{T(3)});
  const T pi = std::numbers::pi_v<T>;
  CHECK(std::abs(s.properties.mass() - T(3) * T(32) / T(3) * pi) <= T(1e-5) * s.properties.mass());
  const auto c = mass_properties<T>(Capsule<T>(T(1), T(2)), TotalMass<T>{T(5)});
  CHECK((c.properties.I_body() - MassProperties<T>::solid_capsule(T(5), T(1), T(2)).I_body()).norm() == T(0));
  CHECK_THROWS_AS(mass_properties<T>(HalfSpace<T>(), Density<T>{T(1)}), InvalidArgument);
  CHECK_THROWS_AS(mass_properties<T>(Sphere<T>(T(1)), Density<T>{T(-1)}), InvalidArgument);
}

TEST_CASE("open or inside-out meshes are rejected for mass properties", "[collision][shapes]") {
  using T = double;
  TriangleMesh<T> open = test::cube_mesh<T>(Vec3<T>::Constant(1));
  open.triangles.pop_back();
  CHECK_THROWS_AS(mass_properties<T>(Mesh<T>(open), Density<T>{1}), InvalidArgument);
  TriangleMesh<T> inverted = test::cube_mesh<T>(Vec3<T>::Constant(1));
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  CHECK_THROWS_WITH(mass_properties<T>(Mesh<T>(inverted), Density<T>{1}), Catch::Contains("oriented inward"));
}
