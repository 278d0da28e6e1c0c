// Validation: every defect rejected with its own message naming where it is; orientation
// reported and flipped on request; welding.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "rigid/mesh/all.hpp"

using namespace rigid;
using Catch::Matchers::Contains;

namespace {

template <typename T>
TriangleMesh<T> unit_box() {
  return tessellate::box(Vec3<T>(T(1), T(2), T(3)));
}

// Runs validate_solid and returns the InvalidMesh it throws (fails the test if none).
template <typename T>
InvalidMesh rejection(const TriangleMesh<T>& mesh) {
  try {
    (void)validate_solid(mesh);
  } catch (const InvalidMesh& e) {
    return e;
  }
  FAIL("mesh was accepted");
  return InvalidMesh(MeshDefect::empty, 0, "");
}

}  // namespace

TEMPLATE_TEST_CASE("each invalid mesh is rejected with its own defect and a message naming it",
                   "[mesh][validation]", float, double, long double) {
  using T = TestType;
  SECTION("empty") {
    const auto e = rejection(TriangleMesh<T>{});
    CHECK(e.defect() == MeshDefect::empty);
    CHECK_THAT(e.what(), Contains("no triangles"));
  }
  SECTION("index out of range") {
    auto m = unit_box<T>();
    m.triangles[5][1] = 99;
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::index_out_of_range);
    CHECK(e.triangle() == 5);
    CHECK_THAT(e.what(), Contains("triangle 5") && Contains("vertex 99") && Contains("only 8 vertices"));
  }
  SECTION("non-finite coordinate") {
    auto m = unit_box<T>();
    m.vertices[6].y() = std::numeric_limits<T>::quiet_NaN();
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::non_finite_vertex);
    CHECK(e.triangle() == 0);  // box(): triangle 0 is (0, 4, 6), the first to use vertex 6
    CHECK_THAT(e.what(), Contains("triangle 0") && Contains("non-finite vertex 6"));
  }
  SECTION("non-finite unused vertex") {
    auto m = unit_box<T>();
    m.vertices.emplace_back(std::numeric_limits<T>::infinity(), T(0), T(0));
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::non_finite_vertex);
    CHECK_THAT(e.what(), Contains("vertex 8 (used by no triangle)"));
  }
  SECTION("degenerate: collinear corners") {
    auto m = unit_box<T>();
    m.vertices.emplace_back((m.vertices[0] + m.vertices[1]) / 2);  // midpoint of edge (0, 1)
    m.triangles.push_back({0, 8, 1});
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::degenerate_triangle);
    CHECK(e.triangle() == 12);
    CHECK_THAT(e.what(), Contains("triangle 12 (vertices 0, 8, 1) is degenerate"));
  }
  SECTION("degenerate: repeated index") {
    auto m = unit_box<T>();
    m.triangles[3] = {2, 2, 7};
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::degenerate_triangle);
    CHECK(e.triangle() == 3);
  }
  SECTION("open boundary") {
    auto m = unit_box<T>();
    m.triangles.erase(m.triangles.begin() + 4);  // (0, 1, 5): leaves a hole in the -y face
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::open_edge);
    // The hole's edges are (0, 1), (1, 5), (0, 5); in triangle order (1, 5) is met first,
    // in triangle 3 = (1, 7, 5) of box().
    CHECK(e.triangle() == 3);
    CHECK_THAT(e.what(), Contains("edge (1, 5) of triangle 3") && Contains("open boundary"));
  }
  SECTION("non-manifold edge") {
    // A second box touching the first along one edge only, sharing its two vertices: four
    // triangles then use the edge (0, 4).
    auto m = unit_box<T>();
    auto other = transformed(unit_box<T>(), Mat3<T>::Identity(), Vec3<T>(T(-1), T(-2), T(0)));
    // other's vertex 3 (+x +y) lands on m's vertex 0 and other's 7 on m's 4.
    std::array<std::uint32_t, 8> map{};
    for (std::uint32_t i = 0; i < 8; ++i) {
      if (i == 3) { map[i] = 0; continue; }
      if (i == 7) { map[i] = 4; continue; }
      map[i] = std::uint32_t(m.vertices.size());
      m.vertices.push_back(other.vertices[i]);
    }
    for (const auto& t : other.triangles) m.triangles.push_back({map[t[0]], map[t[1]], map[t[2]]});
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::non_manifold_edge);
    CHECK_THAT(e.what(), Contains("edge (0, 4) is non-manifold: 4 triangles share it"));
  }
  SECTION("inconsistent winding") {
    auto m = unit_box<T>();
    std::swap(m.triangles[7][1], m.triangles[7][2]);
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::inconsistent_winding);
    CHECK_THAT(e.what(), Contains("inconsistent winding") && Contains("triangle 7"));
  }
  SECTION("zero volume: a closed surface folded flat") {
    // Two copies of a triangle, one per side: closed and consistently wound, encloses nothing.
    const TriangleMesh<T> m{{Vec3<T>(0, 0, 0), Vec3<T>(1, 0, 0), Vec3<T>(0, 1, 0)}, {{{0, 1, 2}}, {{0, 2, 1}}}};
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::zero_volume);
    CHECK_THAT(e.what(), Contains("zero volume"));
  }
  SECTION("inward orientation") {
    const auto e = rejection(flipped(unit_box<T>()));
    CHECK(e.defect() == MeshDefect::inward_orientation);
    CHECK_THAT(e.what(), Contains("oriented inward") && Contains("signed volume -6"));
  }
  SECTION("bad density") {
    MeshMassOptions<T> o;
    o.density = T(-1);
    CHECK_THROWS_AS(mesh_mass_properties(unit_box<T>(), o), InvalidArgument);
  }
}

TEMPLATE_TEST_CASE("flipping every triangle flips the signed volume, is reported, and can be undone",
                   "[mesh][validation]", float, double, long double) {
  using T = TestType;
  const auto mesh = tessellate::torus(T(2), T(0.7), 24, 12);
  const auto inside_out = flipped(mesh);
  // a . (c x b) = -(a . (b x c)) exactly in floating point, so the sums negate exactly.
  CHECK(signed_volume(inside_out) == -signed_volume(mesh));
  CHECK(signed_volume(mesh) > T(0));
  CHECK_THROWS_AS(mesh_mass_properties(inside_out), InvalidMesh);

  MeshMassOptions<T> flip;
  flip.inward = InwardPolicy::flip;
  const auto fixed = mesh_mass_properties(inside_out, flip);
  const auto original = mesh_mass_properties(mesh);
  CHECK(fixed.flipped);
  CHECK_FALSE(original.flipped);
  CHECK(fixed.signed_volume == -original.volume);
  CHECK(fixed.volume == original.volume);
  // Flipping reorders the corner sums a + b + c, so the moments agree to round-off only:
  // each side carries at most (8 + n) eps of the magnitudes (n = 576 triangles < 1024).
  const T tol = 2 * (8 + T(mesh.triangles.size())) * std::numeric_limits<T>::epsilon();
  CHECK((fixed.com - original.com).norm() <= tol * T(2.7));  // 2.7: the torus's outer radius
  CHECK((fixed.inertia - original.inertia).cwiseAbs().maxCoeff() <= tol * original.inertia.cwiseAbs().maxCoeff());

  const auto validation = validate_solid(inside_out, InwardPolicy::flip);
  CHECK(validation.inward);
  // The principal body of an inside-out mesh winds outward.
  const auto body = make_principal_body(inside_out, flip);
  CHECK(signed_volume(body.mesh) > T(0));
}

TEMPLATE_TEST_CASE("welding merges STL-style duplicated corners within the stated tolerance",
                   "[mesh][weld]", float, double, long double) {
  using T = TestType;
  const auto box = unit_box<T>();
  TriangleMesh<T> soup;  // every triangle with its own three corners, as STL stores them
  for (const auto& t : box.triangles) {
    const auto base = std::uint32_t(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(box.vertices[t[k]]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  CHECK_THROWS_AS(validate_solid(soup), InvalidMesh);  // 36 separate corners: all edges open

  const auto exact = weld_vertices(soup, T(0));
  CHECK(exact.vertices.size() == 8);
  CHECK(exact.triangles.size() == 12);
  CHECK(validate_solid(exact).signed_volume == Approx(6).epsilon(1e-5));

  // Perturb each copy by up to 1e-4 of the box: welding at 1e-3 merges them, at 1e-6 it cannot.
  auto noisy = soup;
  for (std::size_t i = 0; i < noisy.vertices.size(); ++i)
    noisy.vertices[i].x() += T(1e-4) * T(int(i % 3) - 1);
  CHECK(weld_vertices(noisy, T(1e-3)).vertices.size() == 8);
  CHECK(weld_vertices(noisy, T(1e-6)).vertices.size() > 8);
  CHECK(relative_weld_tolerance(soup, T(0.5)) == Approx(std::sqrt(T(14)) / 2));
  CHECK_THROWS_AS(weld_vertices(soup, T(-1)), InvalidArgument);
  // A tolerance that merges corners of a triangle leaves it for validation to report.
  const auto collapsed = weld_vertices(soup, T(1.5));
  CHECK(rejection(collapsed).defect() == MeshDefect::degenerate_triangle);
}
