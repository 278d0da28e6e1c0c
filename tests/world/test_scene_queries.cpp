// Point, overlap and shape-cast queries (collision/point_query.hpp, collision/shape_cast.hpp,
// world/queries/): each shape's closest point against its closed form, sweeps against the
// contact distance of two spheres, a sphere and a plane, two boxes; the world queries against a
// loop over every body on seeded scenes of every shape; filters, the skip callback, bodies that
// start overlapping, and bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "l_prism.hpp"
#include "query_scene.hpp"
#include "run_size.hpp"
#include "rigid/world/queries.hpp"

using namespace rigid;
using Catch::Matchers::Contains;

namespace {

using W = CollisionWorld<double>;
using rigid::testing::no_gravity;
using rigid::testing::populate;
using rigid::testing::random_rotation;
using rigid::testing::random_shape;
using V = Vec3<double>;

const Pose<double> origin_pose{};

Pose<double> at(const V& x, const Mat3<double>& R = Mat3<double>::Identity()) { return {x, R}; }

// The unit cube [-0.5, 0.5]^3 as a hull (from its 8 corners) and as a closed mesh.
Shape<double> cube_hull() {
  std::vector<V> corners;
  for (int k = 0; k < 8; ++k) corners.emplace_back(k & 1 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5, k & 4 ? 0.5 : -0.5);
  return make_convex_hull(corners);
}

// Checks one closest-point answer against expected figures (a closed form worked out by hand
// beside each call).
void check_point(const Shape<double>& s, const Pose<double>& pose, const V& p, const V& point, const V& normal,
                 double distance, double tol = 1e-12) {
  const PointProjection<double> r = closest_point(s, pose, p);
  CHECK(std::abs(r.signed_distance - distance) <= tol);
  CHECK((r.point_world - point).norm() <= tol);
  CHECK((r.normal_world - normal).norm() <= tol);
}

// Every body the options admit that the shape at the pose touches: the answer without a broad
// phase (the same exact test per body).
std::vector<BodyId> brute_overlap(const W& w, const Shape<double>& shape, const Pose<double>& pose,
                                  const QueryFilter& options = {}) {
  const Collider<double> query(shape);
  std::vector<BodyId> found;
  w.for_each_body([&](BodyId id) {
    if (!filters_accept(options.filter, w.filter(id)) || (options.skip && options.skip(id))) return;
    if (shape_gap(query, pose, *w.shape(id), w.pose(id)).separation <= 0.0) found.push_back(id);
  });
  return found;
}

// The nearest sweep hit over every body the options admit.
std::optional<ShapeHit<double>> brute_cast(const W& w, const Shape<double>& shape, const Pose<double>& pose,
                                           const V& u, double max_distance, const QueryFilter& options = {}) {
  const Collider<double> query(shape);
  // The unit direction the query sweeps along (it divides even a unit vector by its length,
  // which can move it by an ulp, and GJK's iterations by more).
  const V d = u / u.norm();
  std::optional<ShapeHit<double>> best;
  w.for_each_body([&](BodyId id) {
    if (!filters_accept(options.filter, w.filter(id)) || (options.skip && options.skip(id))) return;
    const auto c = shape_cast(query, pose, d, max_distance, *w.shape(id), w.pose(id));
    if (c && (!best || c->distance < best->distance))
      best = ShapeHit<double>{id, c->distance, c->distance / max_distance, c->point_world, c->normal_world};
  });
  return best;
}

}  // namespace

TEST_CASE("closest_point: every primitive against its closed form", "[query]") {
  const Mat3<double> R = Eigen::AngleAxisd(0.7, V(1, 2, 3).normalized()).toRotationMatrix();
  const V x(1, -2, 3);
  // Sphere r = 1 at x: a point 3 m out along a unit u is 2 m away, its foot at x + u; 0.25 m
  // from the centre it is 0.75 m deep, the normal still along u.
  const V u = V(2, -1, 2) / 3.0;
  check_point(Sphere<double>(1.0), at(x, R), x + 3.0 * u, x + u, u, 2.0);
  check_point(Sphere<double>(1.0), at(x, R), x + 0.25 * u, x + u, u, -0.75);
  // Box 2 x 4 x 6 (half 1, 2, 3) turned by R: body point (1.5, 0.5, 0) is 0.5 off the +x face;
  // (3, 4, 0) is off the edge (1, 2, z): distance |(2, 2)| = 2 sqrt 2; (0.5, 1.5, -2.9) is
  // inside, nearest the -z face 0.1 away.
  const Pose<double> bp = at(x, R);
  const Box<double> box(2, 4, 6);
  check_point(box, bp, bp.to_world(V(1.5, 0.5, 0)), bp.to_world(V(1, 0.5, 0)), R * V::UnitX(), 0.5);
  check_point(box, bp, bp.to_world(V(3, 4, 0)), bp.to_world(V(1, 2, 0)), R * V(1, 1, 0).normalized(),
              2.0 * std::sqrt(2.0));
  check_point(box, bp, bp.to_world(V(0.5, 1.5, -2.9)), bp.to_world(V(0.5, 1.5, -3)), R * -V::UnitZ(), -0.1);
  // Capsule r = 0.5, segment z in [-1, 1]: (2, 0, 0.3) is 1.5 from the side; (0, 0, 3) is 2
  // from the top end's centre, 1.5 from its cap; (0.2, 0, -0.4) is 0.3 deep in the side.
  const Capsule<double> cap(0.5, 2.0);
  check_point(cap, bp, bp.to_world(V(2, 0, 0.3)), bp.to_world(V(0.5, 0, 0.3)), R * V::UnitX(), 1.5);
  check_point(cap, bp, bp.to_world(V(0, 0, 3)), bp.to_world(V(0, 0, 1.5)), R * V::UnitZ(), 1.5);
  check_point(cap, bp, bp.to_world(V(0.2, 0, -0.4)), bp.to_world(V(0.5, 0, -0.4)), R * V::UnitX(), -0.3);
  // Cylinder r = 1, height 2: (0, 3, 0.5) is 2 off the side; (0.3, 0.4, 1.7) 0.7 above the top
  // cap; (4, 0, 5) off the rim (1, 0, 1) by |(3, 4)| = 5; (0.9, 0, 0.2) 0.1 inside the side;
  // (0, 0.1, -0.95) 0.05 inside the bottom cap.
  const Cylinder<double> cyl(1.0, 2.0);
  check_point(cyl, bp, bp.to_world(V(0, 3, 0.5)), bp.to_world(V(0, 1, 0.5)), R * V::UnitY(), 2.0);
  check_point(cyl, bp, bp.to_world(V(0.3, 0.4, 1.7)), bp.to_world(V(0.3, 0.4, 1)), R * V::UnitZ(), 0.7);
  check_point(cyl, bp, bp.to_world(V(4, 0, 5)), bp.to_world(V(1, 0, 1)), R * V(0.6, 0, 0.8), 5.0);
  check_point(cyl, bp, bp.to_world(V(0.9, 0, 0.2)), bp.to_world(V(1, 0, 0.2)), R * V::UnitX(), -0.1);
  check_point(cyl, bp, bp.to_world(V(0, 0.1, -0.95)), bp.to_world(V(0, 0.1, -1)), R * -V::UnitZ(), -0.05);
  // Half-space z <= 1 (body), at x: a body point at height 4 is 3 above its plane, at -1 is 2 below.
  const HalfSpace<double> ground(V::UnitZ(), 1.0);
  check_point(ground, bp, bp.to_world(V(0.5, 0.5, 4)), bp.to_world(V(0.5, 0.5, 1)), R * V::UnitZ(), 3.0);
  check_point(ground, bp, bp.to_world(V(0.5, 0.5, -1)), bp.to_world(V(0.5, 0.5, 1)), R * V::UnitZ(), -2.0);
}

TEST_CASE("closest_point: a cube as a hull and as a mesh answers as the box", "[query]") {
  // The box's answer is the closed form checked above; hull (face planes inside, triangles
  // outside) and mesh (triangles, winding-number sign) are other code that must agree with it
  // on the same solid, at random points inside and around it.
  const Box<double> box(1, 1, 1);
  const Shape<double> hull = cube_hull();
  const Shape<double> mesh = Mesh<double>(tessellate::box<double>(V(1, 1, 1)));
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Pose<double> pose = at(V(u(rng), u(rng), u(rng)), random_rotation(rng));
    const V p = pose.to_world(V(u(rng), u(rng), u(rng)));
    const auto expected = closest_point(Shape<double>(box), pose, p);
    inside += expected.signed_distance < 0;
    for (const Shape<double>* s : {&hull, &mesh}) {
      const auto got = closest_point(*s, pose, p);
      CHECK(std::abs(got.signed_distance - expected.signed_distance) <= 1e-12);
      CHECK((got.point_world - expected.point_world).norm() <= 1e-12);
      // The normal differs only where two faces are equally near (a tie of the box's choice).
      if (std::abs(std::abs(expected.signed_distance) - 0.0) > 1e-9)
        CHECK((got.normal_world - expected.normal_world).norm() <= 1e-9);
    }
  }
  // A point uniform in [-1.5, 1.5]^3 is in the unit cube with probability 1/27: ~74 of 2000.
  CHECK(inside > 30);
}

TEST_CASE("closest_point: a non-convex mesh is signed by its winding number", "[query]") {
  // Torus, major radius 2, minor 0.5 (tessellated: its facets lie within the sagitta of the
  // circles, ~2 cm for 32 x 16 segments). The tube's centre circle is inside (distance about
  // -0.5), the torus's centre (the hole) outside at about 2 - 0.5 = 1.5, a point above the tube
  // outside at about 1.
  const Shape<double> torus = Mesh<double>(tessellate::torus<double>(2.0, 0.5, 32, 16));
  const auto tube = closest_point(torus, origin_pose, V(2, 0, 0));
  CHECK(tube.signed_distance == Approx(-0.5).margin(0.03));
  const auto hole = closest_point(torus, origin_pose, V(0, 0, 0));
  CHECK(hole.signed_distance == Approx(1.5).margin(0.03));
  const auto above = closest_point(torus, origin_pose, V(0, 2, 1.5));
  CHECK(above.signed_distance == Approx(1.0).margin(0.03));
  CHECK(above.normal_world.z() > 0.99);  // from the tube's top up to the point
}

TEST_CASE("closest_point: no ray from the point enters the shape before the distance", "[query]") {
  // An independent check on every bounded shape with the rays of ray_cast.hpp: from an outside
  // point p at distance d, no ray enters the shape before d (d is a lower bound), and the ray
  // down the normal enters it at d, at the foot (d is attained), unless the foot is a vertex or
  // an edge, which that ray only grazes (then round-off decides whether it counts).
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::normal_distribution<double> g(0.0, 1.0);
  int outside = 0, attained = 0;
  for (int i = 0; i < 1200; ++i) {
    const Shape<double> s = random_shape(i % 6, rng);
    const Pose<double> pose = at(V(u(rng), u(rng), u(rng)), random_rotation(rng));
    const V p(u(rng), u(rng), u(rng));
    const auto c = closest_point(s, pose, p);
    INFO("shape " << name(kind(s)) << ", point " << p.transpose() << ", distance " << c.signed_distance);
    CHECK(std::abs((p - c.point_world).norm() - std::abs(c.signed_distance)) <= 1e-12);
    if (c.signed_distance < 1e-6) continue;
    ++outside;
    for (int k = 0; k < 20; ++k) {
      const V towards = (c.point_world - p).normalized() + 0.3 * V(g(rng), g(rng), g(rng));
      const auto hit = ray_cast(s, pose, p, V(towards.normalized()), 20.0);
      if (hit) CHECK(hit->distance >= c.signed_distance - 1e-9);
    }
    const auto down = ray_cast(s, pose, p, V(-c.normal_world), c.signed_distance + 1e-6);
    if (!down) continue;
    ++attained;
    CHECK(std::abs(down->distance - c.signed_distance) <= 1e-9);
    CHECK((down->point_world - c.point_world).norm() <= 1e-6);
  }
  // Most random points lie outside a shape under 1 m across, and most feet are on a face.
  CHECK(outside > 600);
  CHECK(attained > outside / 2);
}

TEST_CASE("closest_point in a world and nearest_body equal brute force", "[query]") {
  W w(no_gravity());
  populate(w, 300, 23);
  const std::vector<BodyId> ids = w.body_ids();
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> u(-11.0, 11.0);
  int found = 0;
  const int points = testing::scaled(200, 60);  // fewer under the sanitizers
  for (int i = 0; i < points; ++i) {
    const V p(u(rng), u(rng), u(rng));
    const double reach = 0.5 + 2.0 * (i % 4);
    std::optional<PointHit<double>> expected;
    for (const BodyId id : ids) {
      const auto c = closest_point(w, id, p);
      CHECK(c.signed_distance == closest_point(*w.shape(id), w.pose(id), p).signed_distance);
      if (c.signed_distance <= reach && (!expected || c.signed_distance < expected->signed_distance)) expected = c;
    }
    const auto got = nearest_body(w, p, reach);
    REQUIRE(got.has_value() == expected.has_value());
    if (!got) continue;
    ++found;
    CHECK(got->body == expected->body);
    CHECK(got->signed_distance == expected->signed_distance);
  }
  // With reaches of 0.5 to 6.5 m among bodies ~2 m apart, most points find one, not all.
  CHECK(found > 2 * points / 5);
  CHECK(found < points);
}

TEST_CASE("overlap: spheres and boxes at their touching distance", "[query]") {
  W w(no_gravity());
  const BodyId ball = w.add_body(fixed_body(Sphere<double>(1.0)).at({0, 0, 0}));
  const BodyId box = w.add_body(fixed_body(Box<double>(2, 2, 2)).at({10, 0, 0}));
  // A 0.5 m sphere touches the 1 m one when the centres are 1.5 apart.
  CHECK(overlap(w, Sphere<double>(0.5), at({1.5 - 1e-9, 0, 0})) == std::vector<BodyId>{ball});
  CHECK(overlap(w, Sphere<double>(0.5), at({1.5 + 1e-9, 0, 0})).empty());
  // ... or within a tolerance of 1 mm.
  CHECK(overlap(w, Sphere<double>(0.5), at({1.5009, 0, 0}), {}, 1e-3) == std::vector<BodyId>{ball});
  // A unit cube turned 45 degrees about z reaches sqrt(1/2) along x: it touches the box face
  // x = 9 from 9 - sqrt(1/2) (FCL's GJK decides these, to ~1e-6).
  const Mat3<double> turn = Eigen::AngleAxisd(M_PI / 4, V::UnitZ()).toRotationMatrix();
  const double reach = std::sqrt(0.5);
  CHECK(overlap(w, Box<double>(1, 1, 1), at({9 - reach + 1e-4, 0, 0}, turn)) == std::vector<BodyId>{box});
  CHECK(overlap(w, Box<double>(1, 1, 1), at({9 - reach - 1e-4, 0, 0}, turn)).empty());
  // A long capsule across both: both, sorted by id.
  const Mat3<double> along_x = Eigen::AngleAxisd(M_PI / 2, V::UnitY()).toRotationMatrix();
  CHECK(overlap(w, Capsule<double>(0.2, 10.0), at({5, 0, 0}, along_x)) == std::vector<BodyId>{ball, box});
}

TEST_CASE("overlap: the tree's answer is brute force's for every query shape", "[query]") {
  W w(no_gravity());
  populate(w, 300, 25);
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> u(-11.0, 11.0);
  std::size_t total = 0;
  const int shapes = testing::scaled(200, 60);  // fewer under the sanitizers, as below
  for (int i = 0; i < shapes; ++i) {
    const Shape<double> s = random_shape(i % 5, rng);  // sphere, box, capsule, cylinder, hull
    const Pose<double> pose = at(V(u(rng), u(rng), u(rng)), random_rotation(rng));
    const auto got = overlap(w, s, pose);
    CHECK(got == brute_overlap(w, s, pose));
    CHECK(std::is_sorted(got.begin(), got.end()));
    total += got.size();
  }
  // 200 shapes of ~0.3 m^3 among 300 bodies in 8000 m^3: a few dozen overlaps, enough to test
  // (one in twenty shapes at least).
  CHECK(total > std::size_t(shapes / 20));
}

TEST_CASE("overlap_point: the bodies a point is in, the tree's answer brute force's", "[query]") {
  // Closed forms first: the box 2 x 2 x 2 at the origin holds (0.9, 0, 0) and its face point
  // (1, 0, 0), not (1 + 1e-9, 0, 0); the ground z <= 0 holds every point below it.
  W w(no_gravity());
  const BodyId ground = w.add_body(fixed_body(HalfSpace<double>(V::UnitZ(), 0.0)));
  const BodyId box = w.add_body(fixed_body(Box<double>(2, 2, 2)).at({0, 0, 0}));
  CHECK(overlap_point(w, V(0.9, 0, 0.5)) == std::vector<BodyId>{box});
  CHECK(overlap_point(w, V(1, 0, 0.5)) == std::vector<BodyId>{box});
  CHECK(overlap_point(w, V(1 + 1e-9, 0, 0.5)).empty());
  CHECK(overlap_point(w, V(0, 0, -0.5)) == std::vector<BodyId>{ground, box});
  CHECK(overlap_point(w, V(5, 0, -0.5)) == std::vector<BodyId>{ground});
  // A seeded scene: the same set as every body's signed distance says. Every other point is
  // drawn within 0.6 m of a body's centre, so that many points are inside one (a uniform draw
  // puts ~1 % there) and a few hundred points test both answers.
  W many(no_gravity());
  populate(many, 300, 30);
  const std::vector<BodyId> ids = many.body_ids();
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-11.0, 11.0), near(-0.6, 0.6);
  std::uniform_int_distribution<std::size_t> pick(0, ids.size() - 2);  // the last body is the ground
  std::size_t inside = 0;
  const int points = testing::scaled(600, 150);  // fewer under the sanitizers, as below
  for (int i = 0; i < points; ++i) {
    const V p = i % 2 == 0 ? V(u(rng), u(rng), u(rng)) : V(many.pose(ids[pick(rng)]).position + V(near(rng), near(rng), near(rng)));
    std::vector<BodyId> expected;
    many.for_each_body([&](BodyId id) {
      if (closest_point(many, id, p).signed_distance <= 0.0) expected.push_back(id);
    });
    const auto got = overlap_point(many, p);
    CHECK(got == expected);
    inside += got.size();
  }
  // Of the 300 points near a centre, those within that body of ~0.3 m^3 or a neighbour (about
  // a fifth: 61 measured); of the 300 uniform ones ~1 %.
  CHECK(inside > std::size_t(points / 15));
  CHECK_THROWS_WITH(overlap_point(w, V(0, 0, std::numeric_limits<double>::infinity())),
                    Contains("point") && Contains("inf"));
}

TEST_CASE("overlap and cast_shape: groups, masks and the skip callback", "[query]") {
  W w(no_gravity());
  const BodyId a = w.add_body(fixed_body(Sphere<double>(1.0)).at({3, 0, 0}).filtered({1u, 0xffffffffu}));
  const BodyId b = w.add_body(fixed_body(Sphere<double>(1.0)).at({3, 0, 0.5}).filtered({2u, 0xffffffffu}));
  const BodyId c = w.add_body(fixed_body(Sphere<double>(1.0)).at({6, 0, 0}).filtered({4u, 1u}));
  const Sphere<double> probe(0.5);
  // At (3, 0, 0) the probe is inside a and b; c, 3 m away, is not touched.
  CHECK(overlap(w, probe, at({3, 0, 0})) == std::vector<BodyId>{a, b});
  QueryFilter only2;
  only2.filter = {0xffffffffu, 2u};
  CHECK(overlap(w, probe, at({3, 0, 0}), only2) == std::vector<BodyId>{b});
  QueryFilter skip_a;
  skip_a.skip = [&](BodyId id) { return id == a; };
  CHECK(overlap(w, probe, at({3, 0, 0}), skip_a) == std::vector<BodyId>{b});
  // Swept along +x from the origin: a first (its surface at x = 2, reached by the probe after
  // 1.5); skipping a and b, c at 6 - 1 - 0.5 = 4.5. A group-2 query is refused by c's mask 1.
  const auto first = cast_shape(w, probe, origin_pose, V::UnitX(), 10.0);
  REQUIRE(first);
  CHECK(first->body == a);
  CHECK(std::abs(first->distance - 1.5) <= 1e-9);
  QueryFilter skip_ab;
  skip_ab.skip = [&](BodyId id) { return id == a || id == b; };
  const auto third = cast_shape(w, probe, origin_pose, V::UnitX(), 10.0, skip_ab);
  REQUIRE(third);
  CHECK(third->body == c);
  CHECK(std::abs(third->distance - 4.5) <= 1e-9);
  QueryFilter group2;
  group2.filter = {2u, 0xffffffffu};
  const auto all = cast_shape_all(w, probe, origin_pose, V::UnitX(), 10.0, group2);
  REQUIRE(all.size() == 2);
  CHECK(all[0].body == a);
  CHECK(all[1].body == b);
}

TEST_CASE("cast_shape: a sphere onto a sphere hits at the contact distance of the line", "[query]") {
  // Spheres r1 = 0.5 (swept) and r2 = 1 at c2 = (8, b, 0): along +x from the origin the centres
  // are r1 + r2 = 1.5 apart when x = 8 - sqrt(1.5^2 - b^2); head on (b = 0) that is
  // |c2 - c1| - r1 - r2 = 6.5. The contact point is c2 + r2 n, n from c2 to the swept centre.
  W w(no_gravity());
  for (const double b : {0.0, 0.6, 1.2, 1.49}) {
    const BodyId target = w.add_body(fixed_body(Sphere<double>(1.0)).at({8, b, 0}));
    const auto hit = cast_shape(w, Sphere<double>(0.5), origin_pose, V(2, 0, 0), 20.0);
    REQUIRE(hit);
    CHECK(hit->body == target);
    const double expected = 8.0 - std::sqrt(1.5 * 1.5 - b * b);
    CHECK(std::abs(hit->distance - expected) <= 1e-9);
    CHECK(hit->fraction == hit->distance / 20.0);
    const V n = (V(expected, 0, 0) - V(8, b, 0)).normalized();
    CHECK((hit->normal_world - n).norm() <= 1e-6);
    CHECK((hit->point_world - (V(8, b, 0) + n)).norm() <= 1e-6);
    w.remove_body(target);
  }
  // Beside the target by more than r1 + r2: a miss.
  w.add_body(fixed_body(Sphere<double>(1.0)).at({8, 1.51, 0}));
  CHECK_FALSE(cast_shape(w, Sphere<double>(0.5), origin_pose, V::UnitX(), 20.0));
}

TEST_CASE("cast_shape: onto the ground and onto a box face, every query shape", "[query]") {
  W w(no_gravity());
  const BodyId ground = w.add_body(fixed_body(HalfSpace<double>(V::UnitZ(), 0.0)));
  // A sphere r = 0.5 at height 3 falling at 60 degrees from the vertical: it touches z = 0 when
  // its centre is at 0.5, after (3 - 0.5) / cos 60 = 5 m.
  const V slant(std::sin(M_PI / 3), 0, -std::cos(M_PI / 3));
  auto hit = cast_shape(w, Sphere<double>(0.5), at({0, 0, 3}), slant, 10.0);
  REQUIRE(hit);
  CHECK(hit->body == ground);
  CHECK(std::abs(hit->distance - 5.0) <= 1e-9);
  CHECK((hit->normal_world - V::UnitZ()).norm() <= 1e-12);
  CHECK((hit->point_world - V(5 * slant.x(), 0, 0)).norm() <= 1e-9);
  // A unit cube turned 45 degrees about x hangs sqrt(1/2) below its centre: from height 3 it
  // touches after 3 - sqrt(1/2) straight down.
  const Mat3<double> turn = Eigen::AngleAxisd(M_PI / 4, V::UnitX()).toRotationMatrix();
  hit = cast_shape(w, Box<double>(1, 1, 1), at({0, 0, 3}, turn), V(0, 0, -1), 10.0);
  REQUIRE(hit);
  CHECK(std::abs(hit->distance - (3 - std::sqrt(0.5))) <= 1e-9);
  w.remove_body(ground);
  // A box 2 x 2 x 2 at (10, 0, 0): its face x = 9. Swept along +x from the origin, each shape
  // touches it when its extent along +x reaches 9: sphere r 0.5 -> 8.5; capsule r 0.3 lying
  // along x, segment 1 -> 9 - 0.8 = 8.2; the cube hull -> 8.5; cylinder r 0.4 along z -> 8.6.
  // These go through FCL's GJK distance (all but the sphere): its nearest points are good to
  // ~1e-7 m here, the tolerance of these checks.
  const BodyId target = w.add_body(fixed_body(Box<double>(2, 2, 2)).at({10, 0, 0}));
  const Mat3<double> along_x = Eigen::AngleAxisd(M_PI / 2, V::UnitY()).toRotationMatrix();
  struct Case {
    Shape<double> shape;
    Mat3<double> R;
    double distance, tol;
  };
  const std::vector<Case> cases{{Sphere<double>(0.5), Mat3<double>::Identity(), 8.5, 1e-9},
                                {Capsule<double>(0.3, 1.0), along_x, 8.2, 1e-6},
                                {cube_hull(), Mat3<double>::Identity(), 8.5, 1e-6},
                                {Cylinder<double>(0.4, 1.0), Mat3<double>::Identity(), 8.6, 1e-6}};
  for (const Case& c : cases) {
    hit = cast_shape(w, c.shape, at({0, 0.2, 0.1}, c.R), V::UnitX(), 20.0);
    REQUIRE(hit);
    CHECK(hit->body == target);
    CHECK(std::abs(hit->distance - c.distance) <= c.tol);
    CHECK((hit->normal_world - -V::UnitX()).norm() <= 1e-6);  // out of the box's -x face
    CHECK(std::abs(hit->point_world.x() - 9.0) <= c.tol);
  }
}

TEST_CASE("cast_shape: a shape that starts overlapping hits at 0 with the penetration normal", "[query]") {
  W w(no_gravity());
  const BodyId box = w.add_body(fixed_body(Box<double>(2, 2, 2)).at({0, 0, 0}));
  // A sphere r 0.5 centred 0.2 below the top face z = 1 is 0.7 deep; its normal out of the top.
  const auto hit = cast_shape(w, Sphere<double>(0.5), at({0.1, 0.3, 0.8}), V::UnitX(), 5.0);
  REQUIRE(hit);
  CHECK(hit->body == box);
  CHECK(hit->distance == 0.0);
  CHECK((hit->normal_world - V::UnitZ()).norm() <= 1e-12);
  // A box 0.5 deep through the same face (centre z = 1, half 0.5): distance 0, normal +z.
  const auto boxed = cast_shape(w, Box<double>(1, 1, 1), at({0.1, 0.3, 1.0}), V::UnitX(), 5.0);
  REQUIRE(boxed);
  CHECK(boxed->distance == 0.0);
  CHECK((boxed->normal_world - V::UnitZ()).norm() <= 1e-6);
  // Skipping the body it starts in, the sweep finds nothing else.
  QueryFilter skip;
  skip.skip = [&](BodyId id) { return id == box; };
  CHECK_FALSE(cast_shape(w, Sphere<double>(0.5), at({0.1, 0.3, 0.8}), V::UnitX(), 5.0, skip));
}

TEST_CASE("cast_shape and overlap: a non-convex mesh is met by its surface, not its hull", "[query]") {
  // A torus (major radius 2, minor 0.5, in the xy plane) as a fixed mesh. Its hole (radius
  // 1.5) lets a 0.3 m sphere or a 0.6 m cube fall straight through along the axis, where its
  // convex hull would stop them; over the tube (x = 2) the sphere meets the tube's top z = 0.5
  // after 5 - 0.5 - 0.3 = 4.2 m. The facets lie up to ~1.2 cm inside the true surface (the
  // sagitta of 32 and 16 segments), hence the margins.
  W w(no_gravity());
  const BodyId torus = w.add_body(fixed_body(Mesh<double>(tessellate::torus<double>(2.0, 0.5, 32, 16))));
  const V down(0, 0, -1);
  CHECK_FALSE(cast_shape(w, Sphere<double>(0.3), at({0, 0, 5}), down, 10.0));
  CHECK_FALSE(cast_shape(w, Box<double>(0.6, 0.6, 0.6), at({0, 0, 5}), down, 10.0));
  const auto hit = cast_shape(w, Sphere<double>(0.3), at({2, 0, 5}), down, 10.0);
  REQUIRE(hit);
  CHECK(hit->body == torus);
  CHECK(hit->distance == Approx(4.2).margin(0.03));
  CHECK(hit->normal_world.z() > 0.99);
  // Gliding along +x from (-5, 0, z) over the tube's top (the mesh's highest points are the
  // vertices at z = 0.5, e.g. (-2, 0, 0.5) and (2, 0, 0.5)): 1 cm clear (z = 0.81) it meets
  // nothing, however many small steps the gap allows; 1 cm low (z = 0.79) it meets the left
  // tube no later than the vertex (-2, 0, 0.5), whose contact is at x = -2 - sqrt(0.09 - 0.29^2),
  // and not before its front passes the tube's outer edge x = -2.5 (centre at -2.8).
  CHECK_FALSE(cast_shape(w, Sphere<double>(0.3), at({-5, 0, 0.81}), V::UnitX(), 10.0));
  const auto low = cast_shape(w, Sphere<double>(0.3), at({-5, 0, 0.79}), V::UnitX(), 10.0);
  REQUIRE(low);
  CHECK(low->distance <= 3.0 - std::sqrt(0.09 - 0.29 * 0.29) + 1e-9);
  CHECK(low->distance >= 2.2);
  // In the hole nothing is touched; on the tube's centre circle the torus is.
  CHECK(overlap(w, Sphere<double>(0.3), at({0, 0, 0})).empty());
  CHECK(overlap(w, Box<double>(0.6, 0.6, 0.6), at({0, 0, 0})).empty());
  CHECK(overlap(w, Box<double>(0.2, 0.2, 0.2), at({0, -2, 0})) == std::vector<BodyId>{torus});
}

TEST_CASE("cast_shape: a box and a capsule gliding down onto a non-convex mesh meet it at a grazing angle", "[query]") {
  // The L-shaped prism (l_prism.hpp: top face z = 0.5 over the L, not convex), fixed. A shape
  // whose lowest point is 5 cm above that face, moving along (cos 3 deg, 0, -sin 3 deg), meets
  // it after 0.05 / sin 3 deg = 0.9554 m, over the L's arm (its centre then at x = 0.75). Steps
  // of the mesh's gap alone shrink the gap by only sin 3 deg of itself each (64 of them leave
  // 3 % of it): each triangle's separating plane lands on the contact instead.
  W w(no_gravity());
  const BodyId prism = w.add_body(fixed_body(Mesh<double>(testing::l_prism<double>())));
  const double angle = 3.0 * std::numbers::pi / 180.0;
  const V u(std::cos(angle), 0, -std::sin(angle));
  const double expected = 0.05 / std::sin(angle);
  for (const Shape<double>& shape : {Shape<double>(Box<double>(0.2, 0.2, 0.2)), Shape<double>(Capsule<double>(0.1, 0.2))}) {
    const double lowest = std::holds_alternative<Box<double>>(shape) ? 0.1 : 0.2;  // centre to lowest point
    const auto hit = cast_shape(w, shape, at({-0.2, 0, 0.5 + lowest + 0.05}), u, 5.0);
    REQUIRE(hit);
    CHECK(hit->body == prism);
    CHECK(hit->distance == Approx(expected).margin(1e-6));
    CHECK(hit->normal_world.z() == Approx(1.0).margin(1e-6));
    CHECK(hit->point_world.z() == Approx(0.5).margin(1e-6));
    // 1 cm higher and moving level, it glides over the face and past the L without touching.
    CHECK_FALSE(cast_shape(w, shape, at({-0.2, 0, 0.5 + lowest + 0.01}), V::UnitX(), 5.0));
  }
}

TEST_CASE("cast_shape: the tree's first hit and every hit are brute force's", "[query]") {
  W w(no_gravity());
  populate(w, 200, 27);
  std::mt19937 rng(28);
  std::uniform_real_distribution<double> u(-11.0, 11.0);
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const Shape<double> s = random_shape(i % 5, rng);
    const Pose<double> pose = at(V(u(rng), u(rng), u(rng)), random_rotation(rng));
    const V dir = V(u(rng), u(rng), u(rng)).normalized();
    const auto expected = brute_cast(w, s, pose, dir, 8.0);
    const auto got = cast_shape(w, s, pose, dir, 8.0);
    REQUIRE(got.has_value() == expected.has_value());
    if (!got) continue;
    ++hits;
    CHECK(std::abs(got->distance - expected->distance) <= 1e-12);
    // No body is overlapped a millimetre before the hit (the sweep passed none by), and the
    // hit body is touched at the hit (separation within FCL's ~1e-6).
    Pose<double> before = pose, there = pose;
    before.position += std::max(got->distance - 1e-3, 0.0) * dir;
    there.position += got->distance * dir;
    if (got->distance > 1e-3) CHECK(overlap(w, s, before).empty());
    CHECK(shape_gap(Collider<double>(s), there, *w.shape(got->body), w.pose(got->body)).separation <= 1e-6);
    const auto all = cast_shape_all(w, s, pose, dir, 8.0);
    REQUIRE_FALSE(all.empty());
    CHECK(all.front().distance == got->distance);
    for (std::size_t k = 1; k < all.size(); ++k) CHECK(all[k - 1].distance <= all[k].distance);
  }
  // 8 m sweeps of ~0.5 m shapes through ~300 bodies in 8000 m^3 (and the ground): about a third hit.
  CHECK(hits > 20);
}

TEST_CASE("scene queries: bad input is refused before anything is done, naming the value", "[query]") {
  W w(no_gravity());
  populate(w, 10, 29);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Sphere<double> s(0.5);
  int skipped = 0;
  QueryFilter counting;
  counting.skip = [&](BodyId) { return ++skipped, false; };
  CHECK_THROWS_WITH(cast_shape(w, s, at({nan, 0, 0}), V::UnitX(), 1.0, counting), Contains("pose") && Contains("nan"));
  CHECK_THROWS_WITH(cast_shape(w, s, origin_pose, V::Zero(), 1.0, counting), Contains("direction") && Contains("0 0 0"));
  CHECK_THROWS_WITH(cast_shape_all(w, s, origin_pose, V(inf, 0, 0), 1.0, counting), Contains("direction") && Contains("inf"));
  CHECK_THROWS_WITH(cast_shape(w, s, origin_pose, V::UnitX(), -2.0, counting), Contains("max distance") && Contains("-2"));
  CHECK_THROWS_WITH(cast_shape(w, HalfSpace<double>(), origin_pose, V::UnitX(), 1.0), Contains("half-space"));
  CHECK_THROWS_WITH(overlap(w, s, at({0, inf, 0}), counting), Contains("pose") && Contains("inf"));
  CHECK_THROWS_WITH(overlap(w, s, origin_pose, counting, -1.0), Contains("tolerance") && Contains("-1"));
  const Mat3<double> sheared = Mat3<double>::Identity() * 2.0;
  CHECK_THROWS_WITH(overlap(w, s, at({0, 0, 0}, sheared), counting), Contains("SO(3)"));
  CHECK_THROWS_WITH(nearest_body(w, V(nan, 0, 0), 1.0, counting), Contains("point") && Contains("nan"));
  CHECK_THROWS_WITH(nearest_body(w, V::Zero(), -3.0, counting), Contains("max distance") && Contains("-3"));
  CHECK_THROWS_WITH(closest_point(Shape<double>(s), origin_pose, V(0, nan, 0)), Contains("point") && Contains("nan"));
  // A stale id: the body was removed.
  const BodyId gone = w.body_ids().front();
  w.remove_body(gone);
  CHECK_THROWS_WITH(closest_point(w, gone, V::Zero()), Contains("stale"));
  CHECK_THROWS_WITH(closest_point(w, BodyId{9999, 0}, V::Zero()), Contains("9999"));
  CHECK_THROWS_WITH(closest_point(w, w.body_ids().front(), V(inf, 0, 0)), Contains("point") && Contains("inf"));
  // Refused before any body was visited.
  CHECK(skipped == 0);
}

TEST_CASE("closest_point and shape_cast in float and long double", "[query]") {
  // The same closed forms in other scalars: box face distance 0.5 and a sphere swept onto a
  // sphere (|c2 - c1| - r1 - r2 = 6.5), to the precision of the type.
  const auto f = closest_point(Shape<float>(Box<float>(2, 2, 2)), Pose<float>{}, Vec3<float>(1.5f, 0.2f, 0.1f));
  CHECK(std::abs(f.signed_distance - 0.5f) <= 1e-6f);
  const auto l = closest_point(Shape<long double>(Capsule<long double>(0.5L, 2.0L)), Pose<long double>{},
                               Vec3<long double>(0, 0, 3));
  CHECK(std::abs(l.signed_distance - 1.5L) <= 1e-15L);
  const Collider<long double> probe(Sphere<long double>(0.5L));
  const auto c = shape_cast<long double>(probe, Pose<long double>{}, Vec3<long double>::UnitX(), 20.0L,
                            Shape<long double>(Sphere<long double>(1.0L)), Pose<long double>{{8, 0, 0}, Mat3<long double>::Identity()});
  REQUIRE(c);
  CHECK(std::abs(c->distance - 6.5L) <= 1e-9L);
}
