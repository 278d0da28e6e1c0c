// OBJ and STL reading: files written here, read back, compared with the mesh they came from.
#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "rigid/io/mesh_reader.hpp"
#include "rigid/mesh/all.hpp"

using namespace rigid;
using Catch::Matchers::Contains;

namespace {

namespace fs = std::filesystem;

// A fresh directory per test run, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("rigid_mesh_io_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path p = path / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
};

template <typename T>
std::string binary_stl(const TriangleMesh<T>& m, const std::string& header80) {
  std::string out = header80;
  out.resize(80, ' ');
  const auto put32 = [&out](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(char((v >> (8 * k)) & 0xff));
  };
  put32(std::uint32_t(m.triangles.size()));
  for (const auto& t : m.triangles) {
    for (int c = 0; c < 3; ++c) put32(0);  // normal: ignored by the reader
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) put32(std::bit_cast<std::uint32_t>(float(m.vertices[t[k]][c])));
    out.push_back(0);
    out.push_back(0);
  }
  return out;
}

template <typename T>
std::string ascii_stl(const TriangleMesh<T>& m) {
  std::string out = "solid test\n";
  char buf[200];
  for (const auto& t : m.triangles) {
    out += "  facet normal 0 0 0\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto& v = m.vertices[t[k]];
      std::snprintf(buf, sizeof buf, "      vertex %.17g %.17g %+.17g\n", double(v.x()), double(v.y()), double(v.z()));
      out += buf;
    }
    out += "    endloop\n  endfacet\n";
  }
  return out + "endsolid test\n";
}

// Box of sides 1, 2, 4 (float-exact) centred at (0.5, -1, 2), unit density.
template <typename T>
void check_box(const TriangleMesh<T>& m) {
  const T eps = std::numeric_limits<T>::epsilon();
  REQUIRE(m.vertices.size() == 8);
  REQUIRE(m.triangles.size() == 12);
  const auto p = mesh_mass_properties(m);
  const T V = 8;
  CHECK(std::abs(p.volume - V) <= 64 * eps * V);
  CHECK((p.com - Vec3<T>(T(0.5), T(-1), T(2))).norm() <= 64 * eps * 4);
  const Mat3<T> I = Vec3<T>(V / 12 * 20, V / 12 * 17, V / 12 * 5).asDiagonal();
  CHECK((p.inertia - I).cwiseAbs().maxCoeff() <= 64 * eps * I.maxCoeff());
}

template <typename T>
TriangleMesh<T> offset_box() {
  return transformed(tessellate::box(Vec3<T>(1, 2, 4)), Mat3<T>::Identity(), Vec3<T>(T(0.5), T(-1), T(2)));
}

}  // namespace

TEMPLATE_TEST_CASE("OBJ: quads are triangulated, coordinates keep double precision", "[mesh][io]", float,
                   double, long double) {
  using T = TestType;
  TempDir dir;
  // Box corners 0..1, 0..2, 0..4 moved by (0, -2, 0), as quads, 1-based and partly negative
  // (relative) indices, in two groups.
  const std::string obj =
      "# box\n"
      "v 0 -2 0\nv 1 -2 0\nv 0 0 0\nv 1 0 0\nv 0 -2 4\nv 1 -2 4\nv 0 0 4\nv 1 0 4\n"
      "g first\n"
      "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\n"
      "g second\n"
      "f 3 7 8 4\nf -8 -6 -5 -7\nf 5 6 8 7\n";
  const auto m = io::read_obj<T>(dir.write("box.obj", obj));
  check_box(m);
  CHECK(io::read_mesh<T>(dir.write("BOX.OBJ", obj)).triangles.size() == 12);

  // 0.1 + 1e-12 is lost entirely in float (ulp 7e-9). tinyobjloader's own decimal parser is
  // not correctly rounded (measured: up to 1 ulp off), so the double build keeps the value to
  // 2 ulps of double: the 1e-12 survives with 4 digits to spare.
  const auto fine = io::parse_obj<double>("v 0.100000000001 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  CHECK(std::abs(fine.vertices[0].x() - 0.100000000001) <= 2 * std::numeric_limits<double>::epsilon() * 0.1);
  CHECK(fine.vertices[0].x() - 0.1 > 0.99e-12);
}

TEMPLATE_TEST_CASE("binary STL: corners welded into the box they came from", "[mesh][io]", float, double,
                   long double) {
  using T = TestType;
  TempDir dir;
  const auto box = offset_box<T>();
  const auto m = io::read_stl<T>(dir.write("box.stl", binary_stl(box, "binary box")));
  check_box(m);
  // A binary file whose header starts with "solid" is still binary (the size decides).
  check_box(io::read_mesh<T>(dir.write("solid.STL", binary_stl(box, "solid but binary"))));
}

TEMPLATE_TEST_CASE("ASCII STL: sphere read back with its topology and volume", "[mesh][io]", double,
                   long double) {
  using T = TestType;
  TempDir dir;
  const auto box = offset_box<T>();
  check_box(io::read_stl<T>(dir.write("box.stl", ascii_stl(box))));

  const auto sphere = tessellate::uv_sphere(T(1.7), 24, 12);
  const auto m = io::read_stl<T>(dir.write("sphere.stl", ascii_stl(sphere)));
  CHECK(m.vertices.size() == sphere.vertices.size());
  CHECK(m.triangles.size() == sphere.triangles.size());
  // Printed with 17 digits: the double coordinates round-trip exactly; long double loses the
  // digits beyond double, ~1e-16 relative, so the volume agrees to that.
  const T tol = 64 * std::numeric_limits<double>::epsilon();
  CHECK(std::abs(mesh_mass_properties(m).volume - mesh_mass_properties(sphere).volume) <=
        tol * mesh_mass_properties(sphere).volume);
}

TEST_CASE("reader errors name the file and the place", "[mesh][io]") {
  using T = double;
  TempDir dir;
  const auto missing = dir.path / "nope.stl";
  CHECK_THROWS_WITH(io::read_stl<T>(missing), Contains("cannot open") && Contains("nope.stl"));
  CHECK_THROWS_WITH(io::read_obj<T>(dir.path / "nope.obj"), Contains("cannot open") && Contains("nope.obj"));
  CHECK_THROWS_AS(io::read_mesh<T>(dir.path / "nope.obj"), io::ReadError);
  CHECK_THROWS_AS(io::read_mesh<T>(dir.path / "nope.obj"), InvalidArgument);

  std::string truncated = binary_stl(offset_box<T>(), "truncated");
  truncated.resize(truncated.size() - 7);
  CHECK_THROWS_WITH(io::read_stl<T>(dir.write("cut.stl", truncated)),
                    Contains("cut.stl") && Contains("is not STL") && Contains("12 triangles"));

  const std::string bad = "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 zero\n";
  CHECK_THROWS_WITH(io::read_stl<T>(dir.write("bad.stl", bad)),
                    Contains("bad.stl") && Contains("line 5") && Contains("'zero'"));
  const std::string unterminated = "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n";
  CHECK_THROWS_WITH(io::read_stl<T>(dir.write("open.stl", unterminated)), Contains("missing 'endsolid'"));

  CHECK_THROWS_WITH(io::read_mesh<T>(dir.write("mesh.ply", "ply\n")), Contains("unknown extension '.ply'"));
  CHECK_THROWS_WITH(io::parse_obj<T>("v 0 0 0\nv 1 0 0\n"), Contains("no faces"));
  // A mesh that reads fine but is not closed is then rejected by validation.
  const auto one = io::parse_obj<T>("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  CHECK_THROWS_WITH(mesh_mass_properties(one), Contains("open boundary"));
}

namespace {

fs::path data(const std::string& name) { return fs::path(RIGID_MESH_DATA_DIR) / name; }

template <typename T>
MeshMassProperties<T> numbered_properties(const io::NumberedMesh<T>& in, MeshMassOptions<T> options = {}) {
  options.numbering = &in.numbering;
  return mesh_mass_properties(in.mesh, options);
}

template <typename T>
std::string rejection_text(const io::NumberedMesh<T>& in, MeshMassOptions<T> options = {}) {
  try {
    (void)numbered_properties(in, options);
  } catch (const InvalidMesh& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEMPLATE_TEST_CASE("binary STL: corners one float32 ulp apart are two vertices by default", "[mesh][io]", float,
                   double, long double) {
  using T = TestType;
  // data/one_ulp_corners.stl: the tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) with its
  // corner (1,0,0) split into (1,0,0) and (1,u,0), u = 2^-23 (one float ulp at 1), as six
  // facets. Volume: the pyramid of apex (0,0,1) over the quadrilateral of area (1 + u) / 2,
  // (1 + u) / 6; merging the two corners loses u / 6 = 2e-8 of it.
  const auto in = io::read_stl_numbered<T>(data("one_ulp_corners.stl"));
  CHECK(in.mesh.vertices.size() == 5);
  CHECK(in.numbering.triangle_noun == "facet");
  const auto p = numbered_properties(in);
  CHECK(p.dropped.empty());
  const T u = T(std::ldexp(1.0, -23));
  const T exact = (T(1) + u) / T(6);
  CHECK(std::abs(p.volume - exact) <= T(8) * std::numeric_limits<T>::epsilon() * exact);

  // The old default, 1e-7 of the diagonal (1.7e-7 here), merges them; the facets 2 and 5
  // between them collapse, and the message names them by the file: facet 2 was (O, Q, P),
  // the welded vertex is corner 3 (Q, the first copy of the pair).
  io::ReadOptions<T> relative;
  relative.weld_relative_tolerance = T(1e-7);
  const auto merged = io::read_stl_numbered<T>(data("one_ulp_corners.stl"), relative);
  CHECK(merged.mesh.vertices.size() == 4);
  MeshMassOptions<T> reject;
  reject.degenerate = DegeneratePolicy::reject;
  CHECK_THAT(rejection_text(merged, reject), Contains("facet 2 (vertices 1, 3, 3) is degenerate") &&
                                                 Contains("the same vertex 3"));
  // The same tolerance, absolute.
  io::ReadOptions<T> absolute;
  absolute.weld_tolerance = T(1e-6);
  CHECK(io::read_stl<T>(data("one_ulp_corners.stl"), absolute).vertices.size() == 4);
  absolute.weld_tolerance = T(-1);
  CHECK_THROWS_WITH(io::read_stl<T>(data("one_ulp_corners.stl"), absolute), Contains("weld_tolerance") && Contains("-1"));
}

TEMPLATE_TEST_CASE("STL: zero-area triangles left out when safe, named by facet when not", "[mesh][io]", double,
                   long double) {
  using T = TestType;
  const T eps = std::numeric_limits<T>::epsilon();
  // data/cube_fan_zero_area.stl: the unit cube [0,1]^3 with a vertex M = (0.5, 0, 1) on its
  // edge from (0,0,1) to (1,0,1); the -y and +z faces, as polygons through M, fanned from a
  // corner: facets 5 and 12 are the two needles along that edge. They pair each other's
  // edges, so without them the cube is closed: volume 1, inertia 1/6 about its centre.
  const auto fan = io::read_stl_numbered<T>(data("cube_fan_zero_area.stl"));
  const auto p = numbered_properties(fan);
  REQUIRE(p.dropped.size() == 2);
  CHECK(fan.numbering.triangle[p.dropped[0]] == 5);
  CHECK(fan.numbering.triangle[p.dropped[1]] == 12);
  CHECK(std::abs(p.volume - T(1)) <= 16 * eps);
  CHECK(std::abs(p.area - T(6)) <= 16 * eps);
  CHECK((p.inertia - Mat3<T>(Mat3<T>::Identity() / T(6))).cwiseAbs().maxCoeff() <= 16 * eps);
  MeshMassOptions<T> reject;
  reject.degenerate = DegeneratePolicy::reject;
  CHECK_THAT(rejection_text(fan, reject), Contains("facet 5 (") && Contains("collinear"));

  // data/cube_t_junction_needle.stl: the +z face split at M but the -y face not, and facet 14,
  // the needle (0,0,1), (1,0,1), M, closing the T-junction; without it the edge from (0,0,1)
  // to (1,0,1) of facet 6 is open.
  const auto t_junction = io::read_stl_numbered<T>(data("cube_t_junction_needle.stl"));
  CHECK_THAT(rejection_text(t_junction),
             Contains("facet 14 (") && Contains("cannot be dropped") && Contains("of facet 6 (") &&
                 Contains("would be left open"));

  // data/cube_inside_out.stl: the unit cube with every facet reversed.
  const auto inside_out = io::read_stl_numbered<T>(data("cube_inside_out.stl"));
  CHECK_THAT(rejection_text(inside_out), Contains("oriented inward") && Contains("signed volume -1"));
  MeshMassOptions<T> flip;
  flip.inward = InwardPolicy::flip;
  const auto flipped_cube = numbered_properties(inside_out, flip);
  CHECK(flipped_cube.flipped);
  CHECK(std::abs(flipped_cube.volume - T(1)) <= 16 * eps);
}

TEST_CASE("OBJ: quads split on the shorter diagonal, n-gons ear-clipped, faces numbered from 1", "[mesh][io]") {
  using T = double;
  // tinyobjloader 2.0.0rc10: a quad v0 v1 v2 v3 becomes (v0, v1, v2), (v0, v2, v3) when
  // |v2 - v0| < |v3 - v1|, else (v0, v1, v3), (v1, v2, v3). A rhombus with diagonals 4 (v0-v2)
  // and 2 (v1-v3), then the same rhombus listed from v1 (diagonals 2 and 4).
  const auto wide = io::parse_obj_numbered<T>("v -2 0 0\nv 0 -1 0\nv 2 0 0\nv 0 1 0\nf 1 2 3 4\n");
  CHECK(wide.mesh.triangles == std::vector<std::array<std::uint32_t, 3>>{{0, 1, 3}, {1, 2, 3}});
  const auto narrow = io::parse_obj_numbered<T>("v -2 0 0\nv 0 -1 0\nv 2 0 0\nv 0 1 0\nf 2 3 4 1\n");
  CHECK(narrow.mesh.triangles == std::vector<std::array<std::uint32_t, 3>>{{1, 2, 3}, {1, 3, 0}});

  // A pentagon whose fan from v1 would fold over: v4 = (0.5, 0.2) is reflex, so (v1, v3, v4)
  // winds backwards. Ear clipping gives three triangles all wound as the polygon (area 0.6 by
  // the shoelace formula: 0.25 + 0.25 + 0.1).
  const auto pentagon = io::parse_obj_numbered<T>("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 0.2 0\nv 0 1 0\nf 1 2 3 4 5\n");
  REQUIRE(pentagon.mesh.triangles.size() == 3);
  T area = 0;
  for (const auto& t : pentagon.mesh.triangles) {
    const Vec3<T>& a = pentagon.mesh.vertices[t[0]];
    const T z = (pentagon.mesh.vertices[t[1]] - a).cross(pentagon.mesh.vertices[t[2]] - a).z() / 2;
    CHECK(z > 0);
    area += z;
  }
  CHECK(std::abs(area - 0.6) <= 4 * std::numeric_limits<T>::epsilon());
  CHECK(pentagon.numbering.triangle == std::vector<std::uint32_t>{1, 1, 1});

  // Face numbers count 'f' lines across groups; vertices are 'v' lines. The box with its
  // fourth face (a quad, two triangles) reversed: the message names face 4.
  const std::string box =
      "v 0 -2 0\nv 1 -2 0\nv 0 0 0\nv 1 0 0\nv 0 -2 4\nv 1 -2 4\nv 0 0 4\nv 1 0 4\n"
      "g first\nf 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\ng second\nf 4 8 7 3\nf 1 3 4 2\nf 5 6 8 7\n";
  const auto in = io::parse_obj_numbered<T>(box);
  CHECK(in.numbering.triangle_noun == "face");
  CHECK(in.numbering.triangle == std::vector<std::uint32_t>{1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6});
  CHECK_THAT(rejection_text(in), Contains("inconsistent winding") && Contains("face 4 (vertices"));
}
