// The broad phase finds exactly the pairs that brute force finds (all pairs, the same filter
// rule, the narrow phase on each), on random seeded scenes, before and after incremental
// moves; and it never lets through the pairs that cannot matter.
#include <catch2/catch.hpp>

#include <set>

#include "test_helpers.hpp"

using namespace rigid;

namespace {

using T = double;

struct Scene {
  std::vector<Collider<T>> colliders;
  std::vector<Pose<T>> poses;
  std::vector<BroadPhaseBody> props;
};

std::vector<Collider<T>> palette() {
  std::vector<Vec3<T>> cloud;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < 20; ++i) cloud.push_back(Vec3<T>(g(rng), g(rng), g(rng)).normalized() * 0.4);
  return {Collider<T>(Sphere<T>(0.3)),          Collider<T>(Box<T>(0.6, 0.4, 0.8)),
          Collider<T>(Capsule<T>(0.2, 0.5)),    Collider<T>(Cylinder<T>(0.3, 0.6)),
          Collider<T>(make_convex_hull(cloud)), Collider<T>(Mesh<T>(test::cube_mesh<T>(Vec3<T>(0.3, 0.2, 0.25)))),
          Collider<T>(Mesh<T>(test::l_prism_mesh<T>(0.3)))};
}

Scene random_scene(std::uint64_t seed, int n, double extent) {
  std::mt19937_64 rng(seed);
  const auto kinds = palette();
  std::uniform_int_distribution<std::size_t> pick(0, kinds.size() - 1);
  std::uniform_real_distribution<double> u(0, 1);
  Scene s;
  for (int i = 0; i < n; ++i) {
    s.colliders.push_back(kinds[pick(rng)]);
    s.poses.push_back(test::random_pose<T>(rng, extent));
    BroadPhaseBody p;
    const double m = u(rng);
    p.motion = m < 0.7 ? Motion::dynamic : m < 0.85 ? Motion::fixed : Motion::kinematic;
    p.sleeping = p.motion != Motion::fixed && u(rng) < 0.2;
    p.filter.group = 1u << (rng() % 3);
    p.filter.mask = u(rng) < 0.8 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(rng() % 8);
    s.props.push_back(p);
  }
  // The ground, static, below the scene's middle.
  s.colliders.push_back(Collider<T>(HalfSpace<T>(Vec3<T>::UnitZ(), -0.5 * extent)));
  s.poses.push_back(Pose<T>{});
  s.props.push_back({Motion::fixed, false, {}});
  return s;
}

std::set<BodyPair> brute_force(const Scene& s) {
  std::set<BodyPair> pairs;
  std::vector<Contact<T>> out;
  for (BodyIndex i = 0; i < s.colliders.size(); ++i)
    for (BodyIndex j = i + 1; j < s.colliders.size(); ++j) {
      if (!may_collide(s.props[i], s.props[j])) continue;
      out.clear();
      if (append_contacts(s.colliders[i], s.poses[i], i, s.colliders[j], s.poses[j], j, out) > 0) pairs.insert({i, j});
    }
  return pairs;
}

std::set<BodyPair> from_broad_phase(BroadPhase<T>& bp, std::size_t* candidates = nullptr) {
  std::vector<Contact<T>> out;
  bp.contacts(out);
  std::set<BodyPair> pairs;
  for (const auto& c : out) {
    CHECK(c.body_a < c.body_b);
    pairs.insert({c.body_a, c.body_b});
  }
  if (candidates) *candidates = bp.last_pairs().size();
  return pairs;
}

}  // namespace

TEST_CASE("broad phase + narrow phase finds exactly the brute-force pairs", "[collision][broad]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    DYNAMIC_SECTION("seed " << seed) {
      Scene s = random_scene(seed, 150, 3.0);
      BroadPhase<T> bp;
      for (BodyIndex i = 0; i < s.colliders.size(); ++i) bp.add(i, s.colliders[i], s.poses[i], s.props[i]);
      std::size_t candidates = 0;
      const auto expected = brute_force(s);
      CHECK(expected.size() > 20);  // a scene dense enough to mean something
      CHECK(from_broad_phase(bp, &candidates) == expected);
      CHECK(candidates < s.colliders.size() * (s.colliders.size() - 1) / 2 / 10);  // the tree prunes

      // Move a third of the bodies, wake some and put others to sleep: incremental update.
      std::mt19937_64 rng(seed + 100);
      for (BodyIndex i = 0; i + 1 < s.colliders.size(); i += 3) {
        s.poses[i] = test::random_pose<T>(rng, 3.0);
        bp.set_pose(i, s.poses[i]);
      }
      for (BodyIndex i = 1; i + 1 < s.colliders.size(); i += 7) {
        if (s.props[i].motion == Motion::fixed) continue;
        s.props[i].sleeping = !s.props[i].sleeping;
        bp.set_sleeping(i, s.props[i].sleeping);
      }
      CHECK(from_broad_phase(bp) == brute_force(s));
    }
  }
}

TEST_CASE("pairs that cannot matter are never tested", "[collision][broad]") {
  const Collider<T> box(Box<T>(1, 1, 1));
  const Pose<T> p0{}, p1{Vec3<T>(0.5, 0, 0), Mat3<T>::Identity()};
  auto pairs_of = [&](BroadPhaseBody a, BroadPhaseBody b) {
    BroadPhase<T> bp;
    bp.add(10, box, p0, a);
    bp.add(20, box, p1, b);
    std::vector<BodyPair> out;
    bp.candidate_pairs(out);
    return out.size();
  };
  const BroadPhaseBody dyn{}, fixed{Motion::fixed, false, {}}, kin{Motion::kinematic, false, {}},
      asleep{Motion::dynamic, true, {}};
  CHECK(pairs_of(dyn, dyn) == 1);
  CHECK(pairs_of(dyn, fixed) == 1);
  CHECK(pairs_of(dyn, kin) == 1);
  CHECK(pairs_of(asleep, dyn) == 1);      // an awake body can wake a sleeping one
  CHECK(pairs_of(asleep, kin) == 1);      // so can a moving kinematic one
  CHECK(pairs_of(fixed, fixed) == 0);     // static-static
  CHECK(pairs_of(kin, fixed) == 0);       // no dynamic body: no response possible
  CHECK(pairs_of(kin, kin) == 0);
  CHECK(pairs_of(asleep, asleep) == 0);   // sleeping-sleeping
  CHECK(pairs_of(asleep, fixed) == 0);    // sleeping-static
  BroadPhaseBody g1 = dyn, g2 = dyn;
  g1.filter = {0b01, 0b01};
  g2.filter = {0b10, 0b11};
  CHECK(pairs_of(g1, g2) == 0);           // g1 does not collide with group 2
  g1.filter.mask = 0b11;
  CHECK(pairs_of(g1, g2) == 1);
}

TEST_CASE("broad phase bookkeeping", "[collision][broad]") {
  const Collider<T> s(Sphere<T>(0.5)), ground(HalfSpace<T>{});
  BroadPhase<T> bp;
  bp.add(1, s, Pose<T>{Vec3<T>(0, 0, 0.45), Mat3<T>::Identity()});
  bp.add(2, s, Pose<T>{Vec3<T>(0.9, 0, 0.45), Mat3<T>::Identity()});
  bp.add(3, ground, Pose<T>{}, {Motion::fixed, false, {}});
  CHECK_THROWS_AS(bp.add(1, s, Pose<T>{}), InvalidArgument);
  CHECK_THROWS_AS(bp.add(4, ground, Pose<T>{}), InvalidArgument);  // a dynamic half-space
  Pose<T> nan{};
  nan.position.z() = std::numeric_limits<T>::infinity();
  CHECK_THROWS_AS(bp.set_pose(1, nan), InvalidArgument);
  std::vector<BodyPair> pairs;
  bp.candidate_pairs(pairs);
  CHECK(pairs == std::vector<BodyPair>{{1, 2}, {1, 3}, {2, 3}});
  bp.remove(2);
  bp.candidate_pairs(pairs);
  CHECK(pairs == std::vector<BodyPair>{{1, 3}});
  CHECK_THROWS_AS(bp.remove(2), InvalidArgument);
  // Lifted clear of the ground: no pair; the slot of body 2 is reused by body 5.
  bp.set_pose(1, Pose<T>{Vec3<T>(0, 0, 2), Mat3<T>::Identity()});
  bp.add(5, s, Pose<T>{Vec3<T>(0, 0, 2.9), Mat3<T>::Identity()});
  std::vector<Contact<T>> out;
  bp.contacts(out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].body_a == 1);
  CHECK(out[0].body_b == 5);
  CHECK(out[0].normal_world.z() == Approx(-1));  // from 5 (above) towards 1
  CHECK(bp.size() == 3);
}
