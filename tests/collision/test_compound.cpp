// Compound shapes: mass properties against closed forms, the OBJ pieces of a decomposition,
// and the narrow phase, ray cast, separation and drawing mesh of a compound.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "rigid/collision.hpp"
#include "rigid/debug/shape_mesh.hpp"
#include "rigid/io/obj_reader.hpp"
#include "rigid/mesh/mass_properties.hpp"
#include "l_prism.hpp"
#include "test_helpers.hpp"

using namespace rigid;
using T = double;

namespace {

Pose<T> at(const Vec3<T>& p, const Mat3<T>& R = Mat3<T>::Identity()) { return Pose<T>{p, R}; }

CompoundChild<T> child(Shape<T> s, const Vec3<T>& p, const Mat3<T>& R = Mat3<T>::Identity()) {
  return CompoundChild<T>{std::move(s), at(p, R), ""};
}

// Two unit cubes side by side along x: together the box [-1, 1] x [-0.5, 0.5]^2.
Compound<T> two_cubes() {
  return make_compound<T>({child(Box<T>(1, 1, 1), {-0.5, 0, 0}), child(Box<T>(1, 1, 1), {0.5, 0, 0})});
}

// The same 2x1x1 box as an OBJ of two `o` objects that share the face x = 0.
const std::string two_cube_obj = R"(o left
v -1 -0.5 -0.5
v  0 -0.5 -0.5
v -1  0.5 -0.5
v  0  0.5 -0.5
v -1 -0.5  0.5
v  0 -0.5  0.5
v -1  0.5  0.5
v  0  0.5  0.5
f 1 5 7 3
f 2 4 8 6
f 1 2 6 5
f 3 7 8 4
f 1 3 4 2
f 5 6 8 7
o right
v 1 -0.5 -0.5
v 1  0.5 -0.5
v 1 -0.5  0.5
v 1  0.5  0.5
f 2 6 8 4
f 9 10 12 11
f 2 9 11 6
f 4 8 12 10
f 2 4 10 9
f 6 11 12 8
)";

}  // namespace

TEST_CASE("two unit cubes side by side have the inertia of a 2x1x1 box") {
  // Expected: the solid box closed form m/12 (b^2 + c^2, a^2 + c^2, a^2 + b^2) with m = 2,
  // sides (2, 1, 1): (1/3, 5/6, 5/6); volume 2, centre of mass at the origin.
  const ShapeMassProperties<T> p = mass_properties(Shape<T>(two_cubes()), Density<T>{1.0});
  const MassProperties<T> box = MassProperties<T>::solid_box(2.0, Vec3<T>(2, 1, 1));
  CHECK(p.volume == Approx(2.0).epsilon(1e-15));
  CHECK(p.properties.mass() == Approx(2.0).epsilon(1e-15));
  CHECK(p.centre_of_mass.norm() <= 1e-15);
  CHECK((p.properties.I_body() - box.I_body()).cwiseAbs().maxCoeff() <= 1e-15);
}

TEST_CASE("an L of three cubes matches its single polyhedron and the hand sums") {
  // Unit cubes centred at (0,0,0), (1,0,0), (0,1,0), density 1. By hand: com (1/3, 1/3, 0);
  // I = sum of 1/6 E + m (|d|^2 E - d d^T) over the offsets d from the com:
  // Ixx = Iyy = 1/2 + 2/3 = 7/6, Izz = 1/2 + 4/3 = 11/6, Ixy = -sum dx dy = 1/3.
  const Compound<T> l = make_compound<T>(
      {child(Box<T>(1, 1, 1), {0, 0, 0}), child(Box<T>(1, 1, 1), {1, 0, 0}), child(Box<T>(1, 1, 1), {0, 1, 0})});
  const ShapeMassProperties<T> p = mass_properties(Shape<T>(l), Density<T>{1.0});
  Mat3<T> hand;
  hand << 7.0 / 6, 1.0 / 3, 0, 1.0 / 3, 7.0 / 6, 0, 0, 0, 11.0 / 6;
  CHECK((p.centre_of_mass - Vec3<T>(1.0 / 3, 1.0 / 3, 0)).norm() <= 1e-15);
  CHECK((p.properties.I_body() - hand).cwiseAbs().maxCoeff() <= 1e-14);

  // Independently: the L-shaped prism as one closed mesh through the polyhedral integrals.
  const TriangleMesh<T> prism = testing::l_prism<T>();
  const MeshMassProperties<T> m = mesh_mass_properties(prism);
  CHECK(m.volume == Approx(3.0).epsilon(1e-14));
  CHECK((m.com - p.centre_of_mass).norm() <= 1e-14);
  CHECK((m.inertia - p.properties.I_body()).cwiseAbs().maxCoeff() <= 1e-13);

  // Principal frame: the xy block [[7/6, 1/3], [1/3, 7/6]] has moments 7/6 -+ 1/3 about
  // (1, -1)/sqrt2 and (1, 1)/sqrt2; with Izz = 11/6 the ascending moments are 5/6, 3/2, 11/6.
  const PrincipalCompound<T> pc = make_principal_compound(l, Density<T>{1.0});
  CHECK((pc.mass_properties.I_body().diagonal() - Vec3<T>(5.0 / 6, 1.5, 11.0 / 6)).cwiseAbs().maxCoeff() <= 1e-14);
  CHECK(std::abs(std::abs(pc.R_shape_body.col(1).dot(Vec3<T>(1, 1, 0).normalized())) - 1) <= 1e-14);
  // The body frame's compound has its centre of mass at the origin and the same inertia, now diagonal.
  const ShapeMassProperties<T> body = mass_properties(Shape<T>(pc.compound), Density<T>{1.0});
  CHECK(body.centre_of_mass.norm() <= 1e-14);
  CHECK((body.properties.I_body() - pc.mass_properties.I_body()).cwiseAbs().maxCoeff() <= 1e-14);
  // Back at the shape pose every child is where it was given.
  const MatrixState<T> s = pc.state_at_shape_pose();
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec3<T> back = s.orientation * pc.compound.data->children[i].pose.position + s.x_world;
    CHECK((back - l.data->children[i].pose.position).norm() <= 1e-14);
  }
}

TEST_CASE("a dumbbell of two spheres and a cylinder matches the hand formula") {
  // Spheres of radius r at z = +-L/2, a rod of radius a and height h = L - 2r between them
  // (its caps lie outside the spheres, so nothing overlaps). By hand, density rho:
  // m_s = rho 4/3 pi r^3, m_c = rho pi a^2 h; Izz = 2 (2/5 m_s r^2) + m_c a^2 / 2,
  // Ixx = 2 (2/5 m_s r^2 + m_s (L/2)^2) + m_c (3 a^2 + h^2) / 12.
  const T r = 0.1, L = 1.0, a = 0.02, h = L - 2 * r, rho = 7800;
  constexpr T pi = std::numbers::pi;
  const Compound<T> d = make_compound<T>({child(Sphere<T>(r), {0, 0, L / 2}), child(Sphere<T>(r), {0, 0, -L / 2}),
                                           child(Cylinder<T>(a, h), {0, 0, 0})});
  const ShapeMassProperties<T> p = mass_properties(Shape<T>(d), Density<T>{rho});
  const T ms = rho * 4.0 / 3 * pi * r * r * r, mc = rho * pi * a * a * h;
  const T Izz = 2 * (0.4 * ms * r * r) + mc * a * a / 2;
  const T Ixx = 2 * (0.4 * ms * r * r + ms * L * L / 4) + mc * (3 * a * a + h * h) / 12;
  CHECK(p.properties.mass() == Approx(2 * ms + mc).epsilon(1e-14));
  CHECK(p.properties.I_body()(0, 0) == Approx(Ixx).epsilon(1e-14));
  CHECK(p.properties.I_body()(1, 1) == Approx(Ixx).epsilon(1e-14));
  CHECK(p.properties.I_body()(2, 2) == Approx(Izz).epsilon(1e-14));
  CHECK(p.centre_of_mass.norm() <= 1e-15);
  // A total mass spreads over the children by volume: the same tensor scaled by M / m.
  const ShapeMassProperties<T> q = mass_properties(Shape<T>(d), TotalMass<T>{1.0});
  CHECK(q.properties.I_body()(0, 0) == Approx(Ixx / (2 * ms + mc)).epsilon(1e-13));
}

TEST_CASE("a rotated child contributes its rotated inertia") {
  // A 1x2x4 box turned 90 degrees about z is a 2x1x4 box: closed form m/12 (1 + 16, 4 + 16, 4 + 1).
  Mat3<T> Rz;
  Rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Compound<T> c = make_compound<T>({child(Box<T>(1, 2, 4), {3, -2, 1}, Rz)});
  const ShapeMassProperties<T> p = mass_properties(Shape<T>(c), TotalMass<T>{12.0});
  CHECK((p.properties.I_body().diagonal() - Vec3<T>(17, 20, 5)).cwiseAbs().maxCoeff() <= 1e-13);
  CHECK((p.centre_of_mass - Vec3<T>(3, -2, 1)).norm() <= 1e-15);
  // recentred() moves the children so that the centre of mass is the origin.
  const Shape<T> moved = recentred(Shape<T>(c), p.centre_of_mass);
  CHECK(mass_properties(moved, TotalMass<T>{12.0}).centre_of_mass.norm() <= 1e-15);
}

TEST_CASE("a compound rejects a half-space child, a nested compound and no children") {
  CHECK_THROWS_WITH(make_compound<T>({child(HalfSpace<T>(), {0, 0, 0})}), Catch::Contains("child 0") && Catch::Contains("half-space"));
  CHECK_THROWS_WITH(make_compound<T>({child(Box<T>(1, 1, 1), {0, 0, 0}), child(two_cubes(), {0, 0, 0})}),
                    Catch::Contains("child 1") && Catch::Contains("nest"));
  CHECK_THROWS_WITH(make_compound<T>({}), Catch::Contains("at least one child"));
  Mat3<T> shear = Mat3<T>::Identity();
  shear(0, 1) = 0.5;
  CHECK_THROWS_WITH(make_compound<T>({child(Box<T>(1, 1, 1), {0, 0, 0}, shear)}), Catch::Contains("not in SO(3)"));
}

TEST_CASE("support, bounding radius and inner radius of a compound are those of the union") {
  const Shape<T> s(two_cubes());
  // The 2x1x1 box's corner along (1, 1, 1) is (1, 0.5, 0.5); its farthest point from the origin is that far.
  CHECK((support(s, Vec3<T>(1, 1, 1)) - Vec3<T>(1, 0.5, 0.5)).norm() == 0);
  CHECK(bounding_radius(s) >= std::sqrt(1.5) - 1e-15);
  CHECK(inner_radius(s) == 0.5);  // each cube's half side
  CHECK(kind(s) == ShapeKind::compound);
  CHECK(std::string(name(ShapeKind::compound)) == "compound");
}

TEST_CASE("OBJ pieces that share a face read as a compound with the 2x1x1 box's properties") {
  const std::vector<MeshPiece<T>> pieces = io::parse_obj_pieces<T>(two_cube_obj);
  REQUIRE(pieces.size() == 2);
  CHECK(pieces[0].name == "left");
  CHECK(pieces[1].mesh.vertices.size() == 8);  // its own 4 and the 4 of the shared face
  const Compound<T> c = compound_from_pieces(pieces);
  CHECK(std::holds_alternative<ConvexHull<T>>(c.data->children[0].shape));  // convex pieces become hulls
  const ShapeMassProperties<T> p = mass_properties(Shape<T>(c), Density<T>{1.0});
  const MassProperties<T> box = MassProperties<T>::solid_box(2.0, Vec3<T>(2, 1, 1));  // closed form
  CHECK(p.volume == Approx(2.0).epsilon(1e-14));
  CHECK((p.properties.I_body() - box.I_body()).cwiseAbs().maxCoeff() <= 1e-14);
  // Read as one mesh, the same file is refused: the shared face's edges have four triangles.
  try {
    (void)mesh_mass_properties(io::parse_obj<T>(two_cube_obj));
    FAIL("the single-mesh read was accepted");
  } catch (const InvalidMesh& e) {
    CHECK(e.defect() == MeshDefect::non_manifold_edge);
  }
}

TEST_CASE("a bad OBJ piece is named with its number and name") {
  // The right cube without its +x face: open.
  std::string open = two_cube_obj;
  open.erase(open.find("f 9 10 12 11\n"), std::string("f 9 10 12 11\n").size());
  const auto pieces = io::parse_obj_pieces<T>(open);
  try {
    (void)compound_from_pieces(pieces);
    FAIL("an open piece was accepted");
  } catch (const InvalidMesh& e) {
    CHECK(e.defect() == MeshDefect::open_edge);
    CHECK_THAT(e.what(), Catch::Contains("piece 2 of 2 ('right')"));
  }
}

TEST_CASE("a compound on a half-space gets every child's corners, keyed per child") {
  // Two cubes 1 mm into the ground z = 0: 8 corners below it, of which the two pairs on the
  // shared face coincide and merge, so 6 contacts of depth 1e-3.
  const Collider<T> c(two_cubes()), ground(HalfSpace<T>{});
  const auto k = contacts(c, at({0, 0, 0.5 - 1e-3}), ground, at({0, 0, 0}));
  REQUIRE(k.size() == 6);
  std::set<std::uint32_t> keys;
  for (const auto& x : k) {
    CHECK(x.depth == Approx(1e-3).epsilon(1e-12));
    CHECK(x.normal_world.z() == 1.0);
    CHECK(x.feature != 0);
    keys.insert(x.feature);
  }
  CHECK(keys.size() == 6);  // unique within the pair although both cubes number their corners alike
}

TEST_CASE("compound pairs skip far children and match the single-shape contacts") {
  // A unit cube over x in [0.1, 1.1], 1 mm into the right cube of the pair from above, is 0.1
  // from the left cube: only the right child is tested.
  const Collider<T> pair(two_cubes()), cube(Box<T>(1, 1, 1));
  const auto k = contacts(cube, at({0.6, 0, 1 - 1e-3}), pair, at({0, 0, 0}));
  REQUIRE(k.size() == 4);  // the corners of the overlap of the two faces
  for (const auto& x : k) {
    CHECK(x.point_world.x() >= 0.1 - 1e-12);
    CHECK(x.depth == Approx(1e-3).epsilon(1e-9));
    CHECK(x.normal_world.z() == Approx(1.0).epsilon(1e-12));  // from B (the compound) to A
  }
  // Compound against compound: two stacked pairs, 1 mm overlap, give the contacts of two cube faces.
  // Each child on the one below it gives its 4 face corners, 1e-3 deep (the two pairs on the
  // shared edge merge: 6); the crossed child pairs meet only in the line x = 0, which is touching
  // (depth 0) and nothing deeper.
  const auto kk = contacts(pair, at({0, 0, 1 - 1e-3}), pair, at({0, 0, 0}));
  std::size_t deep = 0;
  for (const auto& x : kk) {
    if (x.depth > 0) {
      ++deep;
      CHECK(x.depth == Approx(1e-3).epsilon(1e-9));
    } else {
      CHECK(std::abs(x.point_world.x()) <= 1e-12);
    }
  }
  CHECK(deep == 6);
  // Far apart: nothing.
  CHECK(contacts(pair, at({0, 0, 3}), pair, at({0, 0, 0})).empty());
}

TEST_CASE("ray cast, separation and distance of a compound are those of its nearest child") {
  // Two unit spheres at x = -2 and x = 2; a sphere of radius 0.5 at (5, 0, 0): 0.5 from the
  // right one (centre distance 3 - radii 1.5), 6.5 - 1.5 = 5.5 from the left.
  const Compound<T> c = make_compound<T>({child(Sphere<T>(1), {-2, 0, 0}), child(Sphere<T>(1), {2, 0, 0})});
  const Collider<T> cc(c), ball(Sphere<T>(0.5));
  CHECK(detail::separation(cc, at({0, 0, 0}), ball, at({5, 0, 0})) == Approx(1.5).epsilon(1e-12));
  CHECK(detail::separation(ball, at({5, 0, 0}), cc, at({0, 0, 0})) == Approx(1.5).epsilon(1e-12));
  CHECK(detail::fcl_distance(cc, at({0, 0, 0}), ball, at({5, 0, 0})) == Approx(1.5).epsilon(1e-6));
  // A ray from x = 10 towards -x enters the right sphere at x = 3: distance 7, normal +x.
  const auto hit = ray_cast(Shape<T>(c), at({0, 0, 0}), Vec3<T>(10, 0, 0), Vec3<T>(-1, 0, 0), 100.0);
  REQUIRE(hit);
  CHECK(hit->distance == Approx(7.0).epsilon(1e-14));
  CHECK(hit->normal_world.x() == Approx(1.0).epsilon(1e-14));
  CHECK_FALSE(ray_cast(Shape<T>(c), at({0, 0, 0}), Vec3<T>(10, 0, 0), Vec3<T>(-1, 0, 0), 6.0));
  // A ball moving along -x from x = 5 reaches the right sphere after 1.5 of its 3 m: s = 0.5.
  const auto toi = conservative_advancement(ball, at({5, 0, 0}), at({2, 0, 0}), cc, at({0, 0, 0}), at({0, 0, 0}));
  CHECK(toi.hit);
  CHECK(toi.time == Approx(0.5).margin(1e-6));
}

TEST_CASE("closest point and shape cast of a compound are those of its nearest child") {
  // two_cubes() is the box [-1, 1] x [-0.5, 0.5]^2. From (3, 0, 0) its face x = 1 is 2 away;
  // (0.5, 0.2, 0) is inside the right cube, 0.3 below its face y = 0.5 (its nearest face).
  const Shape<T> cubes(two_cubes());
  const PointProjection<T> out = closest_point(cubes, at({0, 0, 0}), Vec3<T>(3, 0, 0));
  CHECK(out.signed_distance == Approx(2.0).epsilon(1e-14));
  CHECK(out.point_world.x() == Approx(1.0).epsilon(1e-14));
  CHECK(out.normal_world.x() == Approx(1.0).epsilon(1e-14));
  const PointProjection<T> in = closest_point(cubes, at({0, 0, 0}), Vec3<T>(0.5, 0.2, 0));
  CHECK(in.signed_distance == Approx(-0.3).epsilon(1e-14));
  CHECK(in.normal_world.y() == Approx(1.0).epsilon(1e-14));
  // Turned a quarter about z and moved to (10, 0, 0): the long axis is y, so (10, 4, 0) is 3
  // from the end face y = 1.
  Mat3<T> Rz;
  Rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  CHECK(closest_point(cubes, at({10, 0, 0}, Rz), Vec3<T>(10, 4, 0)).signed_distance == Approx(3.0).epsilon(1e-14));
  // A sphere of radius 0.5 swept along +x from the origin passes 1.5 beside a unit sphere child
  // at (0, 3, 0) (the nearest child at the start) and meets the unit box child at x = 6 on its
  // face x = 5.5: after 5 m. The nearest child's plane says the sweep never closes in on it;
  // the compound's answer must come from the child ahead.
  const Compound<T> c = make_compound<T>({child(Sphere<T>(1), {0, 3, 0}), child(Box<T>(1, 1, 1), {6, 0, 0})});
  const Collider<T> ball(Sphere<T>(0.5));
  const auto hit = shape_cast(ball, at({0, 0, 0}), Vec3<T>(1, 0, 0), 100.0, Shape<T>(c), at({0, 0, 0}));
  REQUIRE(hit);
  CHECK(hit->distance == Approx(5.0).epsilon(1e-9));
  CHECK(hit->normal_world.x() == Approx(-1.0).epsilon(1e-9));
  CHECK_FALSE(shape_cast(ball, at({0, 0, 0}), Vec3<T>(1, 0, 0), 4.0, Shape<T>(c), at({0, 0, 0})));
  // The compound as the query: the two cubes swept along -x from x = 10 onto a unit sphere at
  // the origin meet it when their face x = -1 (moved) reaches x = 1: after 8 m.
  const Collider<T> cubes_collider(two_cubes());
  const auto back = shape_cast(cubes_collider, at({10, 0, 0}), Vec3<T>(-1, 0, 0), 100.0, Shape<T>(Sphere<T>(1)), at({0, 0, 0}));
  REQUIRE(back);
  CHECK(back->distance == Approx(8.0).margin(2e-6));
  CHECK(shape_gap(cubes_collider, at({10, 0, 0}), Shape<T>(Sphere<T>(1)), at({0, 0, 0})).separation ==
        Approx(8.0).margin(1e-6));
}

TEST_CASE("the drawing mesh of a compound is its children's meshes moved to their poses") {
  const TriangleMesh<T> m = shape_mesh(Shape<T>(two_cubes()));
  CHECK(m.triangles.size() == 24);  // 12 per box
  T lo = 0, hi = 0;
  for (const auto& v : m.vertices) lo = std::min(lo, v.x()), hi = std::max(hi, v.x());
  CHECK(lo == -1.0);
  CHECK(hi == 1.0);
}
