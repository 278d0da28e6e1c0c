// Mesh mass properties against closed forms: boxes and tetrahedra to round-off, regular
// prisms to round-off, tessellated curved solids converging at the predicted rate.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "rigid/mesh/all.hpp"

using namespace rigid;

namespace {

template <typename T>
T eps() {
  return std::numeric_limits<T>::epsilon();
}

template <typename T>
T rel_err(const Mat3<T>& a, const Mat3<T>& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// Inertia about the centre of mass from the second moment about the origin
// (int r r^T dm = S), the centre of mass c and the mass m: the parallel-axis theorem.
template <typename T>
Mat3<T> inertia_from_second_moment(const Mat3<T>& S, T m, const Vec3<T>& c) {
  const Mat3<T> I_origin = S.trace() * Mat3<T>::Identity() - S;
  return I_origin - m * (c.squaredNorm() * Mat3<T>::Identity() - c * c.transpose());
}

// Outward faces of the tetrahedron (p0, p1, p2, p3) when det[p1-p0, p2-p0, p3-p0] > 0.
template <typename T>
TriangleMesh<T> tetrahedron(const Vec3<T>& p0, const Vec3<T>& p1, const Vec3<T>& p2, const Vec3<T>& p3) {
  return TriangleMesh<T>{{p0, p1, p2, p3}, {{{0, 2, 1}}, {{0, 1, 3}}, {{0, 3, 2}}, {{1, 2, 3}}}};
}

}  // namespace

// Round-off: 12 triangles, each term a handful of operations, the sums bounded by
// (8 + 12) eps of their magnitude (validation.hpp); 64 eps covers that with the vertex
// shift and the parallel-axis step.
TEMPLATE_TEST_CASE("box: volume, centre of mass and inertia match the closed form to round-off",
                   "[mesh][mass]", float, double, long double) {
  using T = TestType;
  const Vec3<T> sides(T(1), T(2), T(3));
  const Vec3<T> centre(T(0.3), T(-0.2), T(0.7));
  const T density = T(2.5);
  const auto mesh = transformed(tessellate::box(sides), Mat3<T>::Identity(), centre);
  MeshMassOptions<T> options;
  options.density = density;
  const auto p = mesh_mass_properties(mesh, options);

  const T V = T(6), m = density * V;
  const Mat3<T> I = Vec3<T>(m / 12 * (4 + 9), m / 12 * (1 + 9), m / 12 * (1 + 4)).asDiagonal();
  CHECK(std::abs(p.volume - V) <= 64 * eps<T>() * V);
  CHECK(std::abs(p.mass - m) <= 64 * eps<T>() * m);
  CHECK(std::abs(p.area - T(22)) <= 64 * eps<T>() * T(22));  // 2 (1*2 + 2*3 + 1*3)
  CHECK((p.com - centre).norm() <= 64 * eps<T>());
  CHECK(rel_err<T>(p.inertia, I) <= 64 * eps<T>());
  CHECK_FALSE(p.flipped);
  // The same body as the core's primitive.
  const auto primitive = MassProperties<T>::solid_box(m, sides);
  CHECK(rel_err<T>(p.mass_properties().I_body(), primitive.I_body()) <= 64 * eps<T>());
}

TEMPLATE_TEST_CASE("box shell: area and inertia of six uniform plates", "[mesh][mass]", float, double,
                   long double) {
  using T = TestType;
  // Independent answer: each face is a plate, I_plate = m/12 (u^2 + v^2) about its normal
  // axis and m u^2/12 about the in-plane axis along v, moved out by the parallel-axis theorem.
  const T a = 1, b = 2, c = 3;  // sides along x, y, z; unit surface density
  MeshMassOptions<T> options;
  options.distribution = MassDistribution::shell;
  const auto p = mesh_mass_properties(tessellate::box(Vec3<T>(a, b, c)), options);
  const T mx = b * c, my = a * c, mz = a * b;  // mass of one face normal to x, y, z
  const T Ixx = 2 * (mx * (b * b + c * c) / 12) + 2 * (my * c * c / 12 + my * b * b / 4) +
                2 * (mz * b * b / 12 + mz * c * c / 4);
  const T Iyy = 2 * (my * (a * a + c * c) / 12) + 2 * (mx * c * c / 12 + mx * a * a / 4) +
                2 * (mz * a * a / 12 + mz * c * c / 4);
  const T Izz = 2 * (mz * (a * a + b * b) / 12) + 2 * (mx * b * b / 12 + mx * a * a / 4) +
                2 * (my * a * a / 12 + my * b * b / 4);
  CHECK(std::abs(p.mass - 2 * (mx + my + mz)) <= 64 * eps<T>() * p.mass);
  CHECK(std::abs(p.volume - a * b * c) <= 64 * eps<T>() * a * b * c);
  CHECK(p.com.norm() <= 64 * eps<T>());
  CHECK(rel_err<T>(p.inertia, Mat3<T>(Vec3<T>(Ixx, Iyy, Izz).asDiagonal())) <= 64 * eps<T>());
}

TEMPLATE_TEST_CASE("tetrahedra: corner and regular tetrahedron match closed forms to round-off",
                   "[mesh][mass]", float, double, long double) {
  using T = TestType;
  // Corner tetrahedron 0, a e1, b e2, c e3 by iterated integration over x/a + y/b + z/c <= 1:
  // V = abc/6, int x = a^2 bc/24, int x^2 = a^3 bc/60, int xy = a^2 b^2 c/120.
  const T a = 1, b = 2, c = 3;
  const auto corner = tetrahedron<T>(Vec3<T>::Zero(), Vec3<T>(a, 0, 0), Vec3<T>(0, b, 0), Vec3<T>(0, 0, c));
  const auto p = mesh_mass_properties(corner);
  const T V = a * b * c / 6;
  const Vec3<T> com(a / 4, b / 4, c / 4);
  const T abc = a * b * c;
  Mat3<T> S;
  S << abc * a * a / 60, abc * a * b / 120, abc * a * c / 120,  //
      abc * a * b / 120, abc * b * b / 60, abc * b * c / 120,    //
      abc * a * c / 120, abc * b * c / 120, abc * c * c / 60;
  CHECK(std::abs(p.volume - V) <= 64 * eps<T>() * V);
  CHECK((p.com - com).norm() <= 64 * eps<T>() * com.norm());
  CHECK(rel_err<T>(p.inertia, inertia_from_second_moment<T>(S, V, com)) <= 64 * eps<T>());

  // Regular tetrahedron of edge L: I = m L^2 / 20 about any axis through its centre.
  const T s = T(0.75);
  const auto regular = tetrahedron<T>(Vec3<T>(s, s, s), Vec3<T>(-s, s, -s), Vec3<T>(s, -s, -s),
                                      Vec3<T>(-s, -s, s));
  const T L = s * std::sqrt(T(8));
  const T Vr = L * L * L / (6 * std::sqrt(T(2)));
  const auto r = mesh_mass_properties(regular);
  CHECK(std::abs(r.volume - Vr) <= 64 * eps<T>() * Vr);
  CHECK(r.com.norm() <= 64 * eps<T>() * s);
  CHECK(rel_err<T>(r.inertia, Mat3<T>(Mat3<T>::Identity() * (Vr * L * L / 20))) <= 64 * eps<T>());
}

TEMPLATE_TEST_CASE("regular prism: exact polygon closed form, converging to the cylinder at order 2",
                   "[mesh][mass][convergence]", double, long double) {
  using T = TestType;
  const T pi = std::numbers::pi_v<T>;
  const T r = T(0.8), h = T(2.5);
  std::vector<T> errV, errI;
  for (int n : {8, 16, 32, 64, 128, 256}) {
    const auto p = mesh_mass_properties(tessellate::cylinder(r, h, n));
    // Regular n-gon of circumradius r: area n r^2 sin(alpha)/2 and polar moment
    // J = A (6 r^2 - a^2) / 12 with side a = 2 r sin(alpha/2) (standard section tables);
    // about a diameter it is J / 2 (n >= 3 gives an isotropic section).
    const T alpha = 2 * pi / T(n);
    const T A = T(n) * r * r * std::sin(alpha) / 2;
    const T side = 2 * r * std::sin(alpha / 2);
    const T J_over_A = (6 * r * r - side * side) / 12;
    const T V = A * h;
    const Mat3<T> I = Vec3<T>(V * (J_over_A / 2 + h * h / 12), V * (J_over_A / 2 + h * h / 12), V * J_over_A).asDiagonal();
    // 4n <= 1024 triangles: the blocked sums carry at most (8 + 4n) eps; twice that bounds the
    // vertex rounding and the parallel-axis step.
    const T tol = 2 * (8 + 4 * T(n)) * eps<T>();
    CHECK(std::abs(p.volume - V) <= tol * V);
    CHECK(rel_err<T>(p.inertia, I) <= tol);
    // Against the circular cylinder of the same density.
    const T Vc = pi * r * r * h;
    const auto exact = MassProperties<T>::solid_cylinder(Vc, r, h);
    errV.push_back(std::abs(p.volume - Vc) / Vc);
    errI.push_back(rel_err<T>(p.inertia, exact.I_body()));
  }
  // Volume error 1 - sin(alpha)/alpha = alpha^2/6 (1 - alpha^2/20 + ...): halving alpha
  // divides it by 4. An error c alpha^2 (1 - d alpha^2) shows the order 2 - 1.08 d alpha^2
  // (alpha of the coarser mesh): d = 1/20 for the volume, and for the largest inertia entry
  // (transverse) d = 6 (1/120 + w/24) / (1 + w) = 0.088 with w = (r^2/4) / (r^2/4 + h^2/12).
  // 0.15 alpha^2 bounds both with room for the alpha^6 terms.
  for (std::size_t k = 0; k + 1 < errV.size(); ++k) {
    const T alpha = 2 * pi / T(8 << k);
    const T order_V = std::log2(errV[k] / errV[k + 1]);
    const T order_I = std::log2(errI[k] / errI[k + 1]);
    CAPTURE(k, alpha, order_V, order_I);
    CHECK(std::abs(order_V - 2) <= T(0.15) * alpha * alpha);
    CHECK(std::abs(order_I - 2) <= T(0.15) * alpha * alpha);
  }
  CHECK(errV.back() <= std::pow(2 * pi / 256, 2) / 6);  // inscribed: below the leading term
}

namespace {
// Observed order of convergence between successive refinements, checked against 2: the
// leading error of an inscribed tessellation is O(alpha^2) in the segment angle alpha, and the
// next term O(alpha^4) moves the observed order by c alpha^2. The coefficients c were measured
// (sphere: 0.18 volume, 0.39 inertia; torus: 0.08, 0.12), so 0.5 alpha^2 checks that the
// deviation shrinks at that rate; the finest pair must be within 0.01 of 2.
template <typename T>
void check_second_order(const std::vector<int>& n, const std::vector<T>& err) {
  const T pi = std::numbers::pi_v<T>;
  for (std::size_t k = 0; k + 1 < err.size(); ++k) {
    const T alpha = 2 * pi / T(n[k]);
    const T order = std::log2(err[k] / err[k + 1]);
    CAPTURE(n[k], order);
    CHECK(std::abs(order - 2) <= T(0.5) * alpha * alpha);
    CHECK(err[k + 1] < err[k]);
  }
  CHECK(std::abs(std::log2(err[err.size() - 2] / err.back()) - 2) <= T(0.01));
}
}  // namespace

TEMPLATE_TEST_CASE("tessellated sphere converges to the solid sphere at order 2",
                   "[mesh][mass][convergence]", double, long double) {
  using T = TestType;
  const T pi = std::numbers::pi_v<T>, r = T(1.3);
  const T V = 4 * pi * r * r * r / 3;
  const auto exact = MassProperties<T>::solid_sphere(V, r);  // unit density
  std::vector<int> n{8, 16, 32, 64, 128, 256};
  std::vector<T> eV, eI, eCom;
  for (int slices : n) {
    const auto p = mesh_mass_properties(tessellate::uv_sphere(r, slices, slices / 2));
    eV.push_back(std::abs(p.volume - V) / V);
    eI.push_back(rel_err<T>(p.inertia, exact.I_body()));
    // Symmetric under z -> -z and rotation by 2 pi / slices: the centre is exact to round-off.
    CHECK(p.com.norm() <= 1e3 * eps<T>() * r);
    CHECK(p.volume < V);  // inscribed
  }
  check_second_order(n, eV);
  check_second_order(n, eI);
}

TEMPLATE_TEST_CASE("tessellated torus converges to the solid torus at order 2",
                   "[mesh][mass][convergence]", double, long double) {
  using T = TestType;
  const T pi = std::numbers::pi_v<T>, R = 2, r = T(0.5);
  // Pappus: V = 2 pi^2 R r^2; I_axis = m (R^2 + 3 r^2 / 4), I_diameter = m (R^2 / 2 + 5 r^2 / 8).
  const T V = 2 * pi * pi * R * r * r;
  const Mat3<T> I = Vec3<T>(V * (R * R / 2 + 5 * r * r / 8), V * (R * R / 2 + 5 * r * r / 8),
                            V * (R * R + 3 * r * r / 4)).asDiagonal();
  std::vector<int> n{8, 16, 32, 64, 128};  // minor segments; major = 2 n keeps the angles equal
  std::vector<T> eV, eI;
  for (int m : n) {
    const auto p = mesh_mass_properties(tessellate::torus(R, r, 2 * m, m));
    eV.push_back(std::abs(p.volume - V) / V);
    eI.push_back(rel_err<T>(p.inertia, I));
  }
  check_second_order(n, eV);
  check_second_order(n, eI);
}

TEMPLATE_TEST_CASE("primitive mass properties and their tessellated meshes agree as the mesh refines",
                   "[mesh][mass][convergence]", float, double, long double) {
  using T = TestType;
  const T pi = std::numbers::pi_v<T>;
  // Same mass for both: compare inertia per unit mass, so only the shape differs. The
  // leading error of the sphere (measured: 29.6 / n^2 at n slices, see above) and of the
  // cylinder (alpha^2/6 (1 + w) < alpha^2 / 3) bound the agreement at each level; float adds
  // its round-off of about 1e3 eps at these sizes.
  const T roundoff = 1e3 * eps<T>();
  for (int n : {16, 64, 256}) {
    const T r = T(0.7), h = T(1.9);
    const auto sphere = mesh_mass_properties(tessellate::uv_sphere(r, n, n / 2)).mass_properties();
    const auto sphere_exact = MassProperties<T>::solid_sphere(sphere.mass(), r);
    CHECK(rel_err<T>(sphere.I_body(), sphere_exact.I_body()) <= T(30) / T(n * n) + roundoff);

    const auto cyl = mesh_mass_properties(tessellate::cylinder(r, h, n)).mass_properties();
    const auto cyl_exact = MassProperties<T>::solid_cylinder(cyl.mass(), r, h);
    const T alpha = 2 * pi / T(n);
    CHECK(rel_err<T>(cyl.I_body(), cyl_exact.I_body()) <= alpha * alpha / 3 + roundoff);
  }
}
