// Validation: every defect rejected with its own message naming where it is; orientation
// reported and flipped on request; welding.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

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
InvalidMesh rejection(const TriangleMesh<T>& mesh, const MeshCheckOptions& options = {}) {
  try {
    (void)validate_solid(mesh, options);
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
  SECTION("degenerate: collinear corners, rejected on request") {
    auto m = unit_box<T>();
    m.vertices.emplace_back((m.vertices[0] + m.vertices[1]) / 2);  // midpoint of edge (0, 1)
    m.triangles.push_back({0, 8, 1});
    MeshCheckOptions reject;
    reject.degenerate = DegeneratePolicy::reject;
    const auto e = rejection(m, reject);
    CHECK(e.defect() == MeshDefect::degenerate_triangle);
    CHECK(e.triangle() == 12);
    CHECK_THAT(e.what(), Contains("triangle 12 (vertices 0, 8, 1) is degenerate") && Contains("collinear"));
  }
  SECTION("degenerate: repeated index, rejected on request") {
    auto m = unit_box<T>();
    m.triangles[3] = {2, 2, 7};
    MeshCheckOptions reject;
    reject.degenerate = DegeneratePolicy::reject;
    const auto e = rejection(m, reject);
    CHECK(e.defect() == MeshDefect::degenerate_triangle);
    CHECK(e.triangle() == 3);
    CHECK_THAT(e.what(), Contains("the same vertex 2"));
  }
  SECTION("degenerate in place of a real triangle: the hole is named, and the drop") {
    // Triangle 3 = (1, 7, 5) replaced by a sliver: dropping the sliver is not what opens the
    // mesh (its edge (2, 7) is still paired), triangle 3's absence is. The hole's edges are
    // (1, 7), (5, 7), (1, 5); (1, 7) is met first, in triangle 2 = (1, 3, 7).
    auto m = unit_box<T>();
    m.triangles[3] = {2, 2, 7};
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::open_edge);
    CHECK_THAT(e.what(), Contains("edge (1, 7) of triangle 2") && Contains("1 zero-area triangle left out: triangle 3"));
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

TEMPLATE_TEST_CASE("zero-area triangles are dropped only when the mesh stays closed without them",
                   "[mesh][validation]", float, double, long double) {
  using T = TestType;
  const auto box = unit_box<T>();
  // The box's own figures: the tests below compare bit for bit, since a kept mesh sums the
  // box's 12 triangles in the box's order.
  const auto reference = validate_solid(box);
  REQUIRE(reference.dropped.empty());
  MeshCheckOptions reject;
  reject.degenerate = DegeneratePolicy::reject;

  SECTION("a needle hanging on an edge") {
    auto m = box;
    m.vertices.emplace_back((m.vertices[0] + m.vertices[1]) / 2);
    m.triangles.push_back({0, 8, 1});
    const auto v = validate_solid(m);
    CHECK(v.dropped == std::vector<std::size_t>{12});
    CHECK(v.signed_volume == reference.signed_volume);
  }
  SECTION("two needles a fan triangulation leaves on both sides of an edge with a vertex on it") {
    // (0, 8, 1) and (1, 8, 0) pair each other's edges: without both, the box.
    auto m = box;
    m.vertices.emplace_back((m.vertices[0] + m.vertices[1]) / 2);
    m.triangles.push_back({0, 8, 1});
    m.triangles.insert(m.triangles.begin() + 4, {1, 8, 0});
    const auto v = validate_solid(m);
    CHECK(v.dropped == std::vector<std::size_t>{4, 13});
    CHECK(v.signed_volume == reference.signed_volume);
    CHECK(rejection(m, reject).triangle() == 4);
  }
  SECTION("a sliver with a repeated corner") {
    auto m = box;
    m.triangles.insert(m.triangles.begin(), {0, 0, 1});
    const auto v = validate_solid(m);
    CHECK(v.dropped == std::vector<std::size_t>{0});
    CHECK(v.signed_volume == reference.signed_volume);
    const auto p = mesh_mass_properties(m);
    CHECK(p.dropped == std::vector<std::size_t>{0});
    CHECK(p.area == mesh_mass_properties(box).area);  // 2 (1*2 + 2*3 + 1*3) = 22, summed alike
  }
  SECTION("a needle filling a T-junction cannot be dropped") {
    // The +z triangle (4, 5, 7) split at the midpoint 8 of its edge 4-5, while the -y face
    // still uses the whole edge 5 -> 4: the needle (4, 5, 8) is all that joins them.
    auto m = box;
    m.vertices.emplace_back((m.vertices[4] + m.vertices[5]) / 2);
    m.triangles[10] = {4, 8, 7};
    m.triangles.push_back({8, 5, 7});
    m.triangles.push_back({4, 5, 8});
    REQUIRE(rejection(m, reject).triangle() == 13);  // closed with it: only its area is wrong
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::degenerate_triangle);
    CHECK(e.triangle() == 13);
    CHECK_THAT(e.what(), Contains("triangle 13 (vertices 4, 5, 8) is degenerate") && Contains("collinear") &&
                             Contains("cannot be dropped") && Contains("T-junction"));
  }
  SECTION("a mesh of zero-area triangles only") {
    const TriangleMesh<T> m{{Vec3<T>(0, 0, 0), Vec3<T>(1, 0, 0), Vec3<T>(2, 0, 0)}, {{{0, 1, 2}}, {{0, 2, 1}}}};
    const auto e = rejection(m);
    CHECK(e.defect() == MeshDefect::degenerate_triangle);
    CHECK_THAT(e.what(), Contains("every triangle"));
  }
  SECTION("a sliver one float ulp thin is not degenerate") {
    // The tetrahedron (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1) with its corner (1, 0, 0)
    // split into (1, 0, 0) and (1, u, 0), u = 2^-23 (one float ulp at 1). The triangle
    // (P, Q, Z) has the u-short edge; its doubled area u sqrt 2 is exact in float, yet below
    // 4 eps times the longest edge squared (the criterion that called it degenerate). The
    // solid is a pyramid of apex Z over the quadrilateral O P Q Y of area (1 + u) / 2:
    // volume (1 + u) / 6.
    const T u = T(std::ldexp(1.0, -23));
    const TriangleMesh<T> m{{Vec3<T>(0, 0, 0), Vec3<T>(1, 0, 0), Vec3<T>(1, u, 0), Vec3<T>(0, 1, 0), Vec3<T>(0, 0, 1)},
                            {{{0, 3, 2}}, {{0, 2, 1}}, {{0, 1, 4}}, {{0, 4, 3}}, {{1, 2, 4}}, {{2, 3, 4}}}};
    const auto v = validate_solid(m, reject);
    const T exact = (T(1) + u) / T(6);
    CHECK(std::abs(v.signed_volume - exact) <= T(8) * std::numeric_limits<T>::epsilon() * exact);
  }
}

TEMPLATE_TEST_CASE("messages name triangles and vertices by the numbering given", "[mesh][validation]", float,
                   double) {
  using T = TestType;
  auto m = unit_box<T>();
  std::swap(m.triangles[7][1], m.triangles[7][2]);
  MeshNumbering numbering;  // as if the file listed the box backwards, from 101
  numbering.triangle_noun = "facet";
  for (std::uint32_t t = 0; t < 12; ++t) numbering.triangle.push_back(112 - t);
  for (std::uint32_t v = 0; v < 8; ++v) numbering.vertex.push_back(208 - v);
  MeshCheckOptions options;
  options.numbering = &numbering;
  const auto e = rejection(m, options);
  CHECK(e.defect() == MeshDefect::inconsistent_winding);
  CHECK(e.triangle() == 7);  // the mesh index, for programs
  // box() triangle 2 = (1, 3, 7) and the flipped 7 = (2, 3, 7) both run 3 -> 7: mesh triangles
  // 2 and 7 are facets 110 and 105, vertices 1, 2, 3, 7 are 207, 206, 205, 201.
  CHECK_THAT(e.what(), Contains("facet 110 (vertices 207, 205, 201)") && Contains("facet 105 (vertices 206, 205, 201)") &&
                           Contains("edge (205, 201)"));
  numbering.vertex.pop_back();
  CHECK_THROWS_WITH(validate_solid(m, options), Contains("numbering has 12 triangles and 7 vertices"));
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

  std::vector<std::uint32_t> first;
  const auto exact = weld_vertices(soup, T(0), &first);
  CHECK(exact.vertices.size() == 8);
  // Each kept vertex is the first copy of its corner in the soup.
  REQUIRE(first.size() == 8);
  for (std::size_t k = 0; k < 8; ++k) {
    CHECK(soup.vertices[first[k]] == exact.vertices[k]);
    for (std::uint32_t i = 0; i < first[k]; ++i) CHECK(soup.vertices[i] != exact.vertices[k]);
  }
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
  MeshCheckOptions reject;
  reject.degenerate = DegeneratePolicy::reject;
  CHECK(rejection(collapsed, reject).defect() == MeshDefect::degenerate_triangle);
}
