// Ray queries against a World (world/queries.hpp) against a brute-force loop over every body
// calling the shape's ray cast (collision/ray_cast.hpp): seeded scenes of every shape, the
// closest hit, every hit and any hit, filters, the skip callback, sleeping, moved and removed
// bodies, and bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/world/queries.hpp"
#include "query_scene.hpp"
#include "run_size.hpp"
#include "scenes/scenes.hpp"

using namespace rigid;
using Catch::Matchers::Contains;

namespace {

using W = CollisionWorld<double>;
using rigid::testing::no_gravity;
using rigid::testing::populate;
using rigid::testing::random_rotation;

struct Ray {
  Vec3<double> origin, direction;  // direction unit
  double max_distance;
};

// Rays from the scene's shell (radius 15) and from inside it, towards random points.
std::vector<Ray> random_rays(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i) {
    const Vec3<double> o = i % 2 == 0 ? Vec3<double>(Vec3<double>(u(rng), u(rng), u(rng)).normalized() * 15.0)
                                      : Vec3<double>(10.0 * Vec3<double>(u(rng), u(rng), u(rng)));
    const Vec3<double> target = 10.0 * Vec3<double>(u(rng), u(rng), u(rng));
    rays.push_back({o, (target - o).normalized(), 5.0 + 30.0 * (0.5 + 0.5 * u(rng))});
  }
  return rays;
}

// Every hit of the ray on every body the options admit, nearest first: the answer without a
// broad phase.
std::vector<RayHit<double>> brute_force_all(const W& w, const Ray& r, const RayQuery& options = {}) {
  std::vector<RayHit<double>> hits;
  // The unit direction the query casts (it divides by the length even a unit vector, which can
  // move it by an ulp, and a grazing hit by far more).
  const Vec3<double> d = r.direction / r.direction.norm();
  w.for_each_body([&](BodyId id) {
    if (!w.shape(id) || !filters_accept(options.filter, w.filter(id)) || (options.skip && options.skip(id))) return;
    const auto hit = ray_cast(*w.shape(id), w.pose(id), r.origin, d, r.max_distance);
    if (hit) hits.push_back({id, hit->distance, hit->distance / r.max_distance, hit->point_world, hit->normal_world});
  });
  std::sort(hits.begin(), hits.end(), [](const auto& x, const auto& y) {
    return x.distance != y.distance ? x.distance < y.distance : x.body < y.body;
  });
  return hits;
}

std::optional<RayHit<double>> brute_force_closest(const W& w, const Ray& r, const RayQuery& options = {}) {
  const auto all = brute_force_all(w, r, options);
  if (all.empty()) return std::nullopt;
  return all.front();
}

// Agreement of a query with brute force: both cast the same numbers through the same shape
// code, so they agree to the last bit; the tolerances only leave room for a future change of
// the order of operations (~1e-15 of the scene's ~10 m).
constexpr double distance_tol = 1e-12, normal_tol = 1e-9;

// The query's closest hit is brute force's: the same body (or one at the same distance, a tie)
// with the same figures.
void check_closest(const W& w, const Ray& r, const RayQuery& options = {}) {
  const auto expected = brute_force_closest(w, r, options);
  const auto got = cast_ray(w, r.origin, r.direction, r.max_distance, options);
  REQUIRE(got.has_value() == expected.has_value());
  if (!got) return;
  CHECK(std::abs(got->distance - expected->distance) <= distance_tol);
  if (got->body != expected->body) return;  // a tie: two bodies at the same distance
  CHECK((got->point_world - expected->point_world).norm() <= distance_tol);
  CHECK((got->normal_world - expected->normal_world).norm() <= normal_tol);
  CHECK(std::abs(got->fraction - got->distance / r.max_distance) <= 1e-15);
}

}  // namespace

TEST_CASE("cast_ray: the closest hit is brute force's over 300 bodies of every shape", "[world][query]") {
  W w(no_gravity());
  populate(w, 300, 1);
  // A quarter of the rays under the sanitizers (testing::scaled), the same criterion per ray.
  const int rays = testing::scaled(2000, 500);
  int hits = 0;
  for (const Ray& r : random_rays(rays, 2)) {
    check_closest(w, r);
    hits += cast_ray(w, r.origin, r.direction, r.max_distance).has_value();
  }
  // The rays are aimed into a cube of 8000 m^3 holding ~300 bodies of ~0.3 m^3: most meet one
  // within 5..35 m, some pass through gaps or stop short; the figure guards against a scene
  // where nothing is hit (which would test nothing).
  CHECK(hits > 3 * rays / 10);
  CHECK(hits < rays);
}

TEST_CASE("cast_ray_all: every hit, nearest first, exactly brute force's", "[world][query]") {
  W w(no_gravity());
  populate(w, 300, 3);
  std::size_t total = 0;
  for (const Ray& r : random_rays(500, 4)) {
    const auto expected = brute_force_all(w, r);
    const auto got = cast_ray_all(w, r.origin, r.direction, r.max_distance);
    REQUIRE(got.size() == expected.size());
    for (std::size_t k = 0; k < got.size(); ++k) {
      CHECK(std::abs(got[k].distance - expected[k].distance) <= distance_tol);
      // Bodies hit within round-off of each other may swap places.
      if (got[k].body != expected[k].body) {
        CHECK(std::abs(got[k].distance - expected[k == 0 ? 1 : k - 1].distance) <= distance_tol + 1e-9);
        continue;
      }
      CHECK((got[k].normal_world - expected[k].normal_world).norm() <= normal_tol);
      if (k > 0) CHECK(got[k - 1].distance <= got[k].distance);
    }
    total += got.size();
  }
  // About 0.4 hits per ray on this seed (210 of 500 measured): enough rays with two or more
  // hits that the order is tested.
  CHECK(total > 150);
}

TEST_CASE("cast_ray_any: a hit exactly when brute force has one, and a true one", "[world][query]") {
  W w(no_gravity());
  populate(w, 300, 5);
  for (const Ray& r : random_rays(1000, 6)) {
    const auto all = brute_force_all(w, r);
    const auto any = cast_ray_any(w, r.origin, r.direction, r.max_distance);
    REQUIRE(any.has_value() == !all.empty());
    if (!any) continue;
    const auto same = std::find_if(all.begin(), all.end(), [&](const auto& h) { return h.body == any->body; });
    REQUIRE(same != all.end());
    CHECK(std::abs(same->distance - any->distance) <= distance_tol);
  }
}

TEST_CASE("cast_ray: groups and masks exclude bodies both ways, as for contacts", "[world][query]") {
  W w(no_gravity());
  populate(w, 0, 7);
  // Three boxes in a row along +x at x = 2, 4, 6, in groups 1, 2 and 4.
  std::vector<BodyId> boxes;
  for (int k = 0; k < 3; ++k)
    boxes.push_back(w.add_body(fixed_body(Box<double>(1, 1, 1))
                                   .at({2.0 * (k + 1), 0, 0})
                                   .filtered({std::uint32_t(1) << k, 0xffffffffu})));
  const Vec3<double> o = Vec3<double>::Zero(), x = Vec3<double>::UnitX();
  // Everything: the first box's face x = 1.5.
  auto hit = cast_ray(w, o, x, 20.0);
  REQUIRE(hit);
  CHECK(hit->body == boxes[0]);
  CHECK(hit->distance == 1.5);
  // A query whose mask has group 2 and 4 only: box 1 is passed, box 2 is hit at 3.5.
  RayQuery only;
  only.filter = {0xffffffffu, 2u | 4u};
  hit = cast_ray(w, o, x, 20.0, only);
  REQUIRE(hit);
  CHECK(hit->body == boxes[1]);
  CHECK(hit->distance == 3.5);
  // The other way: a body whose mask lacks the query's group is not hit either.
  w.add_body(fixed_body(Box<double>(1, 1, 1)).at({1, 0, 0}).filtered({1u, 2u}));  // face at 0.5, mask 2
  RayQuery group1;
  group1.filter = {1u, 0xffffffffu};
  hit = cast_ray(w, o, x, 20.0, group1);
  REQUIRE(hit);
  CHECK(hit->body == boxes[0]);
  // The box at x = 1 accepts group 2 only, so a group-1 query passes it: the three boxes remain.
  const auto all = cast_ray_all(w, o, x, 20.0, group1);
  REQUIRE(all.size() == 3);
  CHECK(all[0].distance == 1.5);
  // Without the filter it is the first hit, at its face x = 0.5.
  CHECK(cast_ray(w, o, x, 20.0)->distance == 0.5);
}

TEST_CASE("cast_ray: the filter on a random scene equals brute force with the same filter", "[world][query]") {
  W w(no_gravity());
  populate(w, 0, 8);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 300; ++i) {
    const std::uint32_t group = 1u << (i % 3), mask = i % 5 == 0 ? 1u : 0xffffffffu;
    w.add_body(fixed_body(Sphere<double>(0.5)).at({u(rng), u(rng), u(rng)}).filtered({group, mask}));
  }
  RayQuery query;
  query.filter = {2u, 1u | 2u};  // group 2, meets groups 1 and 2: the group-4 spheres and the mask-1 ones are passed
  int hits = 0;
  for (const Ray& r : random_rays(1000, 10)) {
    check_closest(w, r, query);
    const auto all = cast_ray_all(w, r.origin, r.direction, r.max_distance, query);
    for (const auto& h : all) {
      const CollisionFilter f = w.filter(h.body);
      CHECK((f.group & query.filter.mask) != 0);
      CHECK((f.mask & query.filter.group) != 0);
    }
    hits += int(all.size());
  }
  CHECK(hits > 100);
}

TEST_CASE("cast_ray: the skip callback passes through bodies, never sees a stale id", "[world][query]") {
  W w(no_gravity());
  populate(w, 300, 11);
  // Skip every third slot: the closest hit is brute force's with the same callback.
  std::vector<BodyId> asked;
  RayQuery query;
  query.skip = [&](BodyId id) {
    asked.push_back(id);
    return id.index % 3 == 0;
  };
  for (const Ray& r : random_rays(500, 12)) check_closest(w, r, query);
  for (const BodyId id : asked) CHECK(w.contains(id));
  // A ray along +x from the far side of a row: skipping the first body finds the second.
  W row(no_gravity());
  populate(row, 0, 13);
  const BodyId near = row.add_body(fixed_body(Sphere<double>(0.5)).at({3, 0, 0}));
  const BodyId far = row.add_body(fixed_body(Sphere<double>(0.5)).at({6, 0, 0}));
  RayQuery skip_near;
  skip_near.skip = [&](BodyId id) { return id == near; };
  const auto hit = cast_ray(row, Vec3<double>::Zero(), Vec3<double>::UnitX(), 10.0, skip_near);
  REQUIRE(hit);
  CHECK(hit->body == far);
  CHECK(hit->distance == 5.5);  // 6 - 0.5
}

TEST_CASE("cast_ray: sleeping bodies are hit", "[world][query]") {
  // A box resting on the ground falls asleep; a ray down onto it hits its top face.
  W w;
  w.add_body(fixed_body(HalfSpace<double>(Vec3<double>::UnitZ(), 0.0)));
  const BodyId box = w.add_body(dynamic_body(Box<double>(1, 1, 1), TotalMass<double>{1.0}).at({0, 0, 0.5}));
  for (int i = 0; i < 600 && !w.sleeping(box); ++i) w.step(1.0 / 60);
  REQUIRE(w.sleeping(box));
  const auto hit = cast_ray(w, Vec3<double>(0.1, 0.2, 5), Vec3<double>(0, 0, -1), 10.0);
  REQUIRE(hit);
  CHECK(hit->body == box);
  // The top face is at z = 1 to within the resting penetration (the solver's slop, < 1 cm).
  CHECK(hit->distance == Approx(4.0).margin(0.01));
  CHECK((hit->normal_world - Vec3<double>::UnitZ()).norm() <= 1e-6);
  // The ground beyond the box: the second of the two hits, at z = 0 exactly (distance 5).
  const auto all = cast_ray_all(w, Vec3<double>(0.1, 0.2, 5), Vec3<double>(0, 0, -1), 10.0);
  REQUIRE(all.size() == 2);
  CHECK(all[1].distance == 5.0);
}

TEST_CASE("cast_ray: removed bodies are never hit, and a reused slot answers with its new id", "[world][query]") {
  W w(no_gravity());
  populate(w, 200, 14);
  const std::vector<BodyId> ids = w.body_ids();
  std::vector<BodyId> removed;
  for (std::size_t k = 0; k < ids.size(); k += 4) {
    w.remove_body(ids[k]);
    removed.push_back(ids[k]);
  }
  for (const Ray& r : random_rays(500, 15)) {
    check_closest(w, r);
    for (const auto& h : cast_ray_all(w, r.origin, r.direction, r.max_distance)) {
      CHECK(w.contains(h.body));
      CHECK(std::find(removed.begin(), removed.end(), h.body) == removed.end());
    }
  }
  // A new body takes the last removed slot, with a new generation: the query returns the new id.
  const BodyId fresh = w.add_body(fixed_body(Sphere<double>(0.5)).at({0, 0, 30}));
  CHECK(fresh.index == removed.back().index);
  const auto hit = cast_ray(w, Vec3<double>(0, 0, 40), Vec3<double>(0, 0, -1), 20.0);
  REQUIRE(hit);
  CHECK(hit->body == fresh);
  CHECK(hit->body != removed.back());
  CHECK(hit->distance == 9.5);
}

TEST_CASE("cast_ray: bodies moved by steps and by set_pose are found where they are now", "[world][query]") {
  // Fast bodies (up to 40 m/s) leave their broad-phase boxes within a step; no contacts slow
  // them (they are sparse and the steps few). After each step, and after set_pose with no step,
  // the queries equal brute force over the current poses.
  W w(no_gravity());
  populate(w, 120, 16);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (const BodyId id : w.body_ids())
    if (w.type(id) == BodyType::dynamic) w.set_velocity(id, Vec3<double>(u(rng), u(rng), u(rng)), Vec3<double>(1, 2, 3));
  const auto rays = random_rays(300, 18);
  for (int step = 0; step < 5; ++step) {
    w.step(1.0 / 30);
    for (const Ray& r : rays) check_closest(w, r);
  }
  for (const BodyId id : w.body_ids())
    if (w.type(id) == BodyType::dynamic) w.set_pose(id, Vec3<double>(0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng)), random_rotation(rng));
  for (const Ray& r : rays) check_closest(w, r);
}

TEST_CASE("cast_ray: the ground, a zero-length ray and a hit at the far end", "[world][query]") {
  W w;
  const BodyId ground = w.add_body(fixed_body(HalfSpace<double>(Vec3<double>::UnitZ(), 0.0)));
  // The direction need not be unit: (3, 0, -4) is 5 long; from z = 8 the plane is 8 / (4/5) = 10 along it.
  auto hit = cast_ray(w, Vec3<double>(0, 0, 8), Vec3<double>(3, 0, -4), 20.0);
  REQUIRE(hit);
  CHECK(hit->body == ground);
  CHECK(hit->distance == Approx(10.0).epsilon(1e-15));
  CHECK(hit->fraction == Approx(0.5).epsilon(1e-15));
  CHECK((hit->point_world - Vec3<double>(6, 0, 0)).norm() <= 1e-14);
  CHECK(hit->normal_world == Vec3<double>::UnitZ());
  // Exactly at max distance: hit, fraction 1; just short: none.
  CHECK(cast_ray(w, Vec3<double>(0, 0, 8), Vec3<double>(0, 0, -1), 8.0));
  CHECK_FALSE(cast_ray(w, Vec3<double>(0, 0, 8), Vec3<double>(0, 0, -1), 7.999));
  // max_distance 0 on the surface: the hit at 0, fraction 0.
  hit = cast_ray(w, Vec3<double>::Zero(), Vec3<double>(0, 0, -1), 0.0);
  REQUIRE(hit);
  CHECK(hit->distance == 0.0);
  CHECK(hit->fraction == 0.0);
  // An empty world hits nothing.
  const W empty;
  CHECK_FALSE(cast_ray(empty, Vec3<double>::Zero(), Vec3<double>::UnitX(), 1.0));
  CHECK(cast_ray_all(empty, Vec3<double>::Zero(), Vec3<double>::UnitX(), 1.0).empty());
}

TEST_CASE("ray queries: bad input is refused, naming the value", "[world][query]") {
  W w(no_gravity());
  populate(w, 10, 19);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Vec3<double> o = Vec3<double>::Zero(), x = Vec3<double>::UnitX();
  CHECK_THROWS_WITH(cast_ray(w, Vec3<double>(nan, 0, 0), x, 1.0), Contains("origin") && Contains("nan"));
  CHECK_THROWS_WITH(cast_ray(w, o, Vec3<double>::Zero(), 1.0), Contains("direction") && Contains("0 0 0"));
  CHECK_THROWS_WITH(cast_ray_all(w, o, Vec3<double>(inf, 0, 0), 1.0), Contains("direction") && Contains("inf"));
  CHECK_THROWS_WITH(cast_ray_any(w, o, x, -2.0), Contains("max distance") && Contains("-2"));
  CHECK_THROWS_WITH(cast_ray(w, o, x, nan), Contains("max distance") && Contains("nan"));
  CHECK_THROWS_WITH(cast_ray(w, o, x, inf), Contains("max distance") && Contains("inf"));
  // 1e300 * (1, 1, 1) has an overflowing length: refused as not finite rather than turned to 0.
  CHECK_THROWS_AS(cast_ray(w, o, Vec3<double>(1e300, 1e300, 1e300), 1.0), InvalidArgument);
}
