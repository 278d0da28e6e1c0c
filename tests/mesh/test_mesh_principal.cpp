// Principal axes and the principal-frame body; invariance under a rigid motion far from the
// origin.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "rigid/mesh/all.hpp"

using namespace rigid;

namespace {

template <typename T>
T eps() {
  return std::numeric_limits<T>::epsilon();
}

// A fixed "random" rotation: a normalised quaternion from a seeded normal distribution.
template <typename T>
Mat3<T> random_rotation(unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal;
  const double w = normal(gen), x = normal(gen), y = normal(gen), z = normal(gen);
  // Normalised in T, so the matrix is orthogonal to T's precision.
  return Quat<T>(T(w), T(x), T(y), T(z)).normalized().toRotationMatrix();
}

// An ellipsoid with semi-axes 1, 1.5, 2.5, centred off the origin: three distinct moments.
template <typename T>
TriangleMesh<T> ellipsoid() {
  auto m = tessellate::uv_sphere(T(1), 48, 24);
  for (auto& v : m.vertices) v = Vec3<T>(v.x(), T(1.5) * v.y(), T(2.5) * v.z()) + Vec3<T>(T(0.2), T(-0.1), T(0.3));
  return m;
}

}  // namespace

TEMPLATE_TEST_CASE("rotated and moved 1e6 m away: moments agree to 1e-9, com and tensor transform exactly",
                   "[mesh][mass][principal]", double, long double) {
  using T = TestType;
  const auto mesh = ellipsoid<T>();
  const Mat3<T> R = random_rotation<T>(20260613);
  const Vec3<T> t = Vec3<T>(T(0.6), T(-0.48), T(0.64)) * T(1e6);  // |t| = 1e6
  const auto far = transformed(mesh, R, t);

  const auto near_props = mesh_mass_properties(mesh);
  const auto far_props = mesh_mass_properties(far);
  // Rounding the moved coordinates to T costs up to ulp(1e6)/2 per coordinate (5.8e-11 m in
  // double on a body of size ~1): the data itself is perturbed by ~1e-10 relative. 1e-9 (the
  // issue's figure for double) is ten times that; long double scales it by its smaller eps.
  const T rel = T(1e-9) * eps<T>() / std::numeric_limits<double>::epsilon();
  const T ulp_far = eps<T>() * T(1e6);

  const auto p_near = principal_axes(near_props.inertia), p_far = principal_axes(far_props.inertia);
  CHECK(((p_far.moments - p_near.moments).cwiseAbs().array() <= rel * p_near.moments.array()).all());
  CHECK(std::abs(far_props.volume - near_props.volume) <= rel * near_props.volume);
  CHECK((far_props.com - (R * near_props.com + t)).norm() <= 16 * ulp_far);
  const Mat3<T> expected = R * near_props.inertia * R.transpose();
  CHECK((far_props.inertia - expected).cwiseAbs().maxCoeff() <= rel * expected.cwiseAbs().maxCoeff());

  // Why the shift matters: the same integrals about the origin lose about 18 of 16 digits.
  const MeshIntegrals<T> raw = solid_integrals(far, Vec3<T>::Zero());
  const Vec3<T> c = raw.first / raw.measure;
  const Mat3<T> C = raw.second - raw.measure * c * c.transpose();
  const Mat3<T> naive = C.trace() * Mat3<T>::Identity() - C;
  CHECK((naive - expected).cwiseAbs().maxCoeff() > 1e3 * rel * expected.cwiseAbs().maxCoeff());
}

TEMPLATE_TEST_CASE("principal axes: ascending moments, a rotation, and the eigenvectors of a box",
                   "[mesh][principal]", float, double, long double) {
  using T = TestType;
  const Mat3<T> R = random_rotation<T>(7);
  const Vec3<T> sides(T(3), T(1), T(2));
  const auto p = mesh_mass_properties(transformed(tessellate::box(sides), R, Vec3<T>(T(1), T(2), T(3))));
  const auto pa = principal_axes(p.inertia);
  // Closed form m/12 (b^2 + c^2) etc. for the box of volume 6 and sides 3, 1, 2 along its
  // x, y, z: 2.5 about x, 6.5 about y, 5 about z; ascending, the axes are box x, z, y.
  const T m = 6;
  const Vec3<T> sorted(m / 12 * (1 + 4), m / 12 * (9 + 1), m / 12 * (9 + 4));
  const int box_axis[3] = {0, 2, 1};
  // The eigen-solver's iterations add a few tens of eps to the mesh's own round-off.
  const T tol = 256 * eps<T>();
  CHECK(((pa.moments - sorted).cwiseAbs().array() <= tol * sorted.maxCoeff()).all());
  CHECK(pa.moments[0] <= pa.moments[1]);
  CHECK(pa.moments[1] <= pa.moments[2]);
  CHECK(std::abs(pa.axes.determinant() - 1) <= tol);
  CHECK((pa.axes.transpose() * pa.axes - Mat3<T>::Identity()).norm() <= tol);
  // Each principal axis is the rotated box axis, up to sign (the gaps are >= 1.5 / 6.5 of the
  // largest moment, so the eigenvectors are well conditioned).
  for (int k = 0; k < 3; ++k) CHECK(std::abs(std::abs(pa.axes.col(k).dot(R.col(box_axis[k]))) - 1) <= tol);
  CHECK((pa.axes * pa.moments.asDiagonal() * pa.axes.transpose() - p.inertia).cwiseAbs().maxCoeff() <=
        tol * sorted.maxCoeff());
}

TEMPLATE_TEST_CASE("principal axes are deterministic for repeated moments", "[mesh][principal]", float,
                   double, long double) {
  using T = TestType;
  // Cube: all moments equal -> the mesh's own axes, whatever the rotation of the cube.
  const Mat3<T> R = random_rotation<T>(11);
  const auto cube = mesh_mass_properties(transformed(tessellate::box(Vec3<T>(1, 1, 1)), R, Vec3<T>::Zero()));
  CHECK(principal_axes(cube.inertia).axes == Mat3<T>::Identity());

  // Prism: two equal transverse moments -> axis 2 along the prism axis (sign: largest
  // component positive) and axis 0 from the mesh axis least aligned with it, for the mesh
  // and for the same mesh with its triangles in reverse order (different round-off).
  auto prism = transformed(tessellate::cylinder(T(1), T(4), 32), R, Vec3<T>::Zero());
  const auto pa = principal_axes(mesh_mass_properties(prism).inertia);
  std::reverse(prism.triangles.begin(), prism.triangles.end());
  const auto pb = principal_axes(mesh_mass_properties(prism).inertia);
  const T tol = 64 * std::sqrt(eps<T>());  // the solver's axis is good to eps |I| / gap
  CHECK((pa.axes - pb.axes).cwiseAbs().maxCoeff() <= tol);
  Vec3<T> axis = R.col(2);
  int k = 0;
  for (int i = 1; i < 3; ++i) if (std::abs(axis[i]) > std::abs(axis[k])) k = i;
  if (axis[k] < 0) axis = -axis;
  // Slender prism: the axial moment is the smallest, so the distinct axis is axis 0.
  CHECK((pa.axes.col(0) - axis).norm() <= tol);
  int least = 0;
  for (int i = 1; i < 3; ++i) if (std::abs(axis[i]) < std::abs(axis[least])) least = i;
  const Vec3<T> e = Vec3<T>::Unit(least);
  CHECK((pa.axes.col(1) - (e - e.dot(axis) * axis).normalized()).norm() <= tol);
  CHECK(std::abs(pa.axes.determinant() - 1) <= 64 * eps<T>());
}

TEMPLATE_TEST_CASE("principal body: diagonal inertia, mesh in the principal frame, pose restores the file",
                   "[mesh][principal]", float, double, long double) {
  using T = TestType;
  const Mat3<T> R = random_rotation<T>(3);
  const auto file_mesh = transformed(ellipsoid<T>(), R, Vec3<T>(T(5), T(-3), T(2)));
  MeshMassOptions<T> options;
  options.density = T(1200);
  const auto body = make_principal_body(file_mesh, options);

  const T tol = 1e3 * eps<T>();  // 4.5e3 triangles: blocked-sum bound (8 + 1024 + 4) eps
  const Mat3<T>& I = body.mass_properties.I_body();
  CHECK((I - Mat3<T>(I.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == T(0));
  // Re-integrating the body-frame mesh gives the centre at the origin and the diagonal tensor.
  const auto again = mesh_mass_properties(body.mesh, options);
  CHECK(again.com.norm() <= tol * T(2.5));
  CHECK((again.inertia - I).cwiseAbs().maxCoeff() <= tol * I.maxCoeff());
  CHECK(std::abs(again.mass - body.mass_properties.mass()) <= tol * again.mass);
  // The state at the file pose maps body points back onto the file's vertices.
  const auto s = body.state_at_file_pose();
  T worst = 0;
  for (std::size_t i = 0; i < file_mesh.vertices.size(); ++i)
    worst = std::max(worst, (s.R_wb() * body.mesh.vertices[i] + s.x_world - file_mesh.vertices[i]).norm());
  CHECK(worst <= 64 * eps<T>() * T(8));  // coordinates up to ~8 m
  CHECK((body.com_file - body.file_frame.com).norm() == T(0));
  CHECK(body.mass_properties.I_body()(0, 0) <= body.mass_properties.I_body()(1, 1));
}
