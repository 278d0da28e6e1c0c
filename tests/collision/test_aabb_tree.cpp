// The dynamic AABB tree (collision/aabb_tree.hpp) against brute force: its pair list, box
// queries and ray casts equal an O(n^2) or O(n) loop over the same boxes on seeded random
// scenes, through moves, removes and filter changes; its invariants hold after every operation
// of a random sequence; its height stays logarithmic for sorted inserts; a removed proxy's id
// is refused; nothing is allocated once it has grown.
//
// Tolerances: pairs and query hits compare exact sets (both sides compare the same stored
// floating-point bounds, no arithmetic); the closest ray hit compares the same fraction computed
// by the test's own function, so exactly; the tree's entry fraction into a fat box is compared
// with the test's face-by-face intersection to 1e-9 (double) and 1e-4 (float) of the segment.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "allocation_counter.hpp"
#include "rigid/collision/aabb_tree.hpp"
#include "run_size.hpp"

using namespace rigid;
using rigid::testing::scaled;

namespace {

template <typename T>
using TBox = Aabb<T>;

// Independent of the tree's own tests: intervals intersect when the larger low end is below
// the smaller high end.
template <typename T>
bool boxes_meet(const TBox<T>& a, const TBox<T>& b) {
  for (int k = 0; k < 3; ++k)
    if (std::max(a.lo[k], b.lo[k]) > std::min(a.hi[k], b.hi[k])) return false;
  return true;
}

bool filters_meet(const CollisionFilter& x, const CollisionFilter& y) {
  return (x.mask & y.group) != 0 && (y.mask & x.group) != 0;
}

// Where the segment p + s d, s in [0, 1], first meets the box, face by face (not by slabs):
// 0 if p is inside, else the least s at which it crosses a face within the face's rectangle.
// Returns +infinity for a miss.
template <typename T>
T face_hit(const TBox<T>& b, const Vec3<T>& p, const Vec3<T>& d) {
  if ((p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all()) return T(0);
  T best = std::numeric_limits<T>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (d[k] == T(0)) continue;
    for (const T plane : {b.lo[k], b.hi[k]}) {
      const T s = (plane - p[k]) / d[k];
      if (!(s >= T(0) && s <= T(1)) || s >= best) continue;
      const Vec3<T> x = p + s * d;
      bool inside = true;
      for (int m = 0; m < 3; ++m)
        if (m != k && (x[m] < b.lo[m] || x[m] > b.hi[m])) inside = false;
      if (inside) best = s;
    }
  }
  return best;
}

// A seeded scene: proxies with their tight boxes, bodies and filters, mirrored by the test.
template <typename T>
struct Scene {
  AabbTree<T> tree;
  std::vector<ProxyId> ids;  // ids[k] for body k; ProxyId{} once removed
  std::vector<TBox<T>> tight;
  std::vector<CollisionFilter> filters;
  std::mt19937_64 rng;
  T extent;

  Scene(std::uint64_t seed, T extent_m, AabbTreeSettings<T> s = {}) : tree(s), rng(seed), extent(extent_m) {}

  T uniform(T a, T b) { return std::uniform_real_distribution<T>(a, b)(rng); }
  TBox<T> random_box() {
    const Vec3<T> c(uniform(0, extent), uniform(0, extent), uniform(0, extent));
    const Vec3<T> h(uniform(T(0.05), T(0.6)), uniform(T(0.05), T(0.6)), uniform(T(0.05), T(0.6)));
    return {c - h, c + h};
  }
  CollisionFilter random_filter() {
    // Mostly the default filter, some in other groups with narrower masks.
    if (uniform(0, 1) < T(0.7)) return {};
    const auto bits = [&] { return static_cast<std::uint32_t>(std::uniform_int_distribution<int>(1, 15)(rng)); };
    return {bits(), bits()};
  }
  void add() {
    const auto body = static_cast<BodyIndex>(ids.size());
    tight.push_back(random_box());
    filters.push_back(random_filter());
    ids.push_back(tree.insert(tight.back(), body, filters.back()));
  }
  [[nodiscard]] bool live(std::size_t k) const { return ids[k].index != ProxyId::none; }

  std::vector<CandidatePair> brute_pairs() const {
    std::vector<CandidatePair> out;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!live(i)) continue;
      for (std::size_t j = i + 1; j < ids.size(); ++j)
        if (live(j) && filters_meet(filters[i], filters[j]) &&
            boxes_meet(tree.fat_box(ids[i]), tree.fat_box(ids[j])))
          out.push_back({static_cast<BodyIndex>(i), static_cast<BodyIndex>(j)});
    }
    return out;
  }
};

}  // namespace

TEMPLATE_TEST_CASE("AABB tree: the pair list equals brute force through moves, removes and filter changes",
                   "[aabb_tree]", float, double) {
  using T = TestType;
  const int n = scaled(1500, 250);
  const int rounds = scaled(30, 8);
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed, n);
    // A box of side ~ n^(1/3) * 2.2 m: each box meets a handful of others.
    Scene<T> sc(seed, T(2.2) * std::cbrt(T(n)));
    for (int i = 0; i < n; ++i) sc.add();
    CHECK(sc.tree.update_pairs() == sc.brute_pairs());
    CHECK(sc.tree.moved_pairs() == sc.tree.pairs());  // everything was new
    sc.tree.validate();
    for (int r = 0; r < rounds; ++r) {
      CAPTURE(r);
      std::vector<bool> touched(sc.ids.size(), false);
      for (std::size_t k = 0; k < sc.ids.size(); ++k) {
        if (!sc.live(k)) continue;
        const T u = sc.uniform(0, 1);
        if (u < T(0.3)) {
          // Small moves mostly stay in the fat box; one in ten jumps.
          const T step = sc.uniform(0, 1) < T(0.1) ? T(3) : T(0.03);
          const Vec3<T> d(sc.uniform(-step, step), sc.uniform(-step, step), sc.uniform(-step, step));
          sc.tight[k].lo += d;
          sc.tight[k].hi += d;
          const TBox<T> before = sc.tree.fat_box(sc.ids[k]);
          const bool reinserted = sc.tree.move(sc.ids[k], sc.tight[k], d);
          touched[k] = touched[k] || reinserted;
          const TBox<T> after = sc.tree.fat_box(sc.ids[k]);
          // The fat box holds the tight box; when not re-inserted it is untouched.
          CHECK((after.lo.array() <= sc.tight[k].lo.array()).all());
          CHECK((after.hi.array() >= sc.tight[k].hi.array()).all());
          if (!reinserted) CHECK((before.lo == after.lo && before.hi == after.hi));
        } else if (u < T(0.34)) {
          sc.tree.remove(sc.ids[k]);
          sc.ids[k] = ProxyId{};
          touched[k] = true;
        } else if (u < T(0.36)) {
          sc.filters[k] = sc.random_filter();
          sc.tree.set_filter(sc.ids[k], sc.filters[k]);
          touched[k] = true;
        }
      }
      for (int a = 0; a < n / 25; ++a) {
        sc.add();
        touched.push_back(true);
      }
      const std::vector<CandidatePair> expected = sc.brute_pairs();
      CHECK(sc.tree.update_pairs() == expected);
      // The moved pairs: those of the expected list with a touched (live) body.
      std::vector<CandidatePair> moved;
      for (const CandidatePair& p : expected)
        if (touched[p.a] || touched[p.b]) moved.push_back(p);
      CHECK(sc.tree.moved_pairs() == moved);
      sc.tree.validate();
    }
  }
}

TEST_CASE("AABB tree: the pair list depends on the boxes, not on the order of the insertions", "[aabb_tree]") {
  using T = double;
  const int n = scaled(2000, 300);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<T> u(0, 1.4 * std::cbrt(double(n)));  // about 1.5 n pairs
  std::vector<TBox<T>> boxes;
  for (int i = 0; i < n; ++i) {
    const Vec3<T> c(u(rng), u(rng), u(rng));
    boxes.push_back({c.array() - 0.5, c.array() + 0.5});
  }
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  AabbTree<T> first, second;
  for (const int i : order) first.insert(boxes[i], BodyIndex(i));
  std::shuffle(order.begin(), order.end(), rng);
  for (const int i : order) second.insert(boxes[i], BodyIndex(i));
  const auto& a = first.update_pairs();
  const auto& b = second.update_pairs();
  CHECK(a.size() > std::size_t(n));  // a meaningful scene: more pairs than boxes
  CHECK(a == b);
  // The two trees differ in shape (the shuffled one is another tree) but not in their answer.
  CHECK(first.area_ratio() != second.area_ratio());
}

TEMPLATE_TEST_CASE("AABB tree: box queries equal brute force, with and without a filter", "[aabb_tree]", float,
                   double) {
  using T = TestType;
  const int n = scaled(3000, 400);
  Scene<T> sc(11, T(2.2) * std::cbrt(T(n)));
  for (int i = 0; i < n; ++i) sc.add();
  for (int k = 0; k < n; k += 3) {  // a third removed: the slots and the tree have holes
    sc.tree.remove(sc.ids[k]);
    sc.ids[k] = ProxyId{};
  }
  sc.tree.validate();
  for (int q = 0; q < 200; ++q) {
    TBox<T> box = sc.random_box();
    box.hi.array() += sc.uniform(0, 3);  // some large queries
    const CollisionFilter filter = q % 2 ? CollisionFilter::everything() : sc.random_filter();
    std::vector<BodyIndex> got, expected;
    sc.tree.query(box, [&](ProxyId id, BodyIndex body) {
      CHECK(sc.tree.body(id) == body);
      got.push_back(body);
    }, filter);
    for (std::size_t k = 0; k < sc.ids.size(); ++k)
      if (sc.live(k) && filters_meet(filter, sc.filters[k]) && boxes_meet(sc.tree.fat_box(sc.ids[k]), box))
        expected.push_back(BodyIndex(k));
    std::sort(got.begin(), got.end());
    CHECK(got == expected);
  }
  // A callback returning false stops at the first hit.
  int calls = 0;
  sc.tree.query(TBox<T>{Vec3<T>::Zero(), Vec3<T>::Constant(sc.extent)}, [&](ProxyId, BodyIndex) {
    ++calls;
    return false;
  });
  CHECK(calls == 1);
}

TEMPLATE_TEST_CASE("AABB tree: ray casts (closest, all, any) equal brute force", "[aabb_tree]", float, double) {
  using T = TestType;
  const T tol = std::is_same_v<T, float> ? T(1e-4) : T(1e-9);
  const int n = scaled(3000, 400);
  Scene<T> sc(21, T(2.5) * std::cbrt(T(n)));
  for (int i = 0; i < n; ++i) sc.add();
  int hits = 0;
  for (int q = 0; q < 300; ++q) {
    CAPTURE(q);
    const Vec3<T> p(sc.uniform(-2, sc.extent + 2), sc.uniform(-2, sc.extent + 2), sc.uniform(-2, sc.extent + 2));
    Vec3<T> e(sc.uniform(-2, sc.extent + 2), sc.uniform(-2, sc.extent + 2), sc.uniform(-2, sc.extent + 2));
    if (q % 10 == 0) e = p + Vec3<T>(sc.uniform(-9, 9), 0, 0);  // along an axis: two flat slabs
    const Vec3<T> d = e - p;
    // Closest: the callback clips the ray at its exact hit on the tight box.
    T best = std::numeric_limits<T>::infinity();
    BodyIndex best_body = 0;
    sc.tree.ray_cast(p, e, [&](ProxyId id, BodyIndex body, T enter) {
      const T fat_enter = face_hit(sc.tree.fat_box(id), p, d);
      // tol of the segment, and tol m of position along a short one.
      CHECK(std::abs(enter - fat_enter) <= tol * (T(1) + T(1) / d.norm()));
      const T s = face_hit(sc.tight[body], p, d);
      if (s < best || (s == best && body < best_body)) best = s, best_body = body;
      return s;
    });
    T brute = std::numeric_limits<T>::infinity();
    BodyIndex brute_body = 0;
    std::vector<BodyIndex> brute_all;
    for (std::size_t k = 0; k < sc.ids.size(); ++k) {
      const T s = face_hit(sc.tight[k], p, d);
      if (s < brute) brute = s, brute_body = BodyIndex(k);
      if (s <= T(1)) brute_all.push_back(BodyIndex(k));
    }
    CHECK(best == brute);
    if (brute <= T(1)) {
      ++hits;
      CHECK(best_body == brute_body);
    }
    // All: the callback never clips; every tight box on the segment is offered.
    std::vector<BodyIndex> all;
    sc.tree.ray_cast(p, e, [&](ProxyId, BodyIndex body, T) {
      if (face_hit(sc.tight[body], p, d) <= T(1)) all.push_back(body);
      return std::numeric_limits<T>::infinity();
    });
    std::sort(all.begin(), all.end());
    CHECK(all == brute_all);
    // Any: returning 0 stops at the first fat box met.
    int calls = 0;
    sc.tree.ray_cast(p, e, [&](ProxyId, BodyIndex, T) {
      ++calls;
      return T(0);
    });
    CHECK(calls <= 1);
  }
  CHECK(hits > 50);  // the scene is dense enough that the closest-hit path is exercised
  // A filter that accepts no group finds nothing; a bad ray is refused.
  int none = 0;
  sc.tree.ray_cast(Vec3<T>::Zero(), Vec3<T>::Constant(sc.extent), [&](ProxyId, BodyIndex, T) {
    ++none;
    return T(1);
  }, T(1), CollisionFilter{0u, 0u});
  CHECK(none == 0);
  CHECK_THROWS_AS(sc.tree.ray_cast(Vec3<T>::Zero(), Vec3<T>::Constant(std::numeric_limits<T>::quiet_NaN()),
                                   [](ProxyId, BodyIndex, T) { return T(1); }),
                  InvalidArgument);
}

TEMPLATE_TEST_CASE("AABB tree: box casts offer every fat box the moving box touches", "[aabb_tree]",
                   float, double) {
  // Brute force by another route: a moving box of half extents h touches a box exactly when
  // its centre's segment meets that box grown by h (the Minkowski sum of two boxes), found
  // face by face (face_hit) rather than by the tree's slabs.
  using T = TestType;
  const T tol = std::is_same_v<T, float> ? T(1e-4) : T(1e-9);
  const int n = scaled(3000, 400);
  Scene<T> sc(23, T(2.5) * std::cbrt(T(n)));
  for (int i = 0; i < n; ++i) sc.add();
  std::size_t offered_total = 0;
  for (int q = 0; q < 200; ++q) {
    CAPTURE(q);
    const Vec3<T> c(sc.uniform(-2, sc.extent + 2), sc.uniform(-2, sc.extent + 2), sc.uniform(-2, sc.extent + 2));
    const Vec3<T> h(sc.uniform(T(0.01), T(1)), sc.uniform(T(0.01), T(1)), sc.uniform(T(0.01), T(1)));
    const Vec3<T> d(sc.uniform(-8, 8), sc.uniform(-8, 8), q % 10 == 0 ? T(0) : sc.uniform(-8, 8));
    const auto grown_hit = [&](const TBox<T>& b) { return face_hit(TBox<T>{b.lo - h, b.hi + h}, c, d); };
    std::vector<BodyIndex> offered;
    sc.tree.box_cast(TBox<T>{c - h, c + h}, d, [&](ProxyId id, BodyIndex body, T enter) {
      CHECK(std::abs(enter - grown_hit(sc.tree.fat_box(id))) <= tol * (T(1) + T(1) / d.norm()));
      offered.push_back(body);
      return std::numeric_limits<T>::infinity();
    });
    std::vector<BodyIndex> brute;
    for (std::size_t k = 0; k < sc.ids.size(); ++k)
      if (grown_hit(sc.tree.fat_box(sc.ids[k])) <= T(1)) brute.push_back(BodyIndex(k));
    std::sort(offered.begin(), offered.end());
    CHECK(offered == brute);
    offered_total += offered.size();
  }
  CHECK(offered_total > 200);  // sweeps of up to 14 m through boxes ~2.5 m apart meet several each
  CHECK_THROWS_AS(sc.tree.box_cast(TBox<T>{Vec3<T>::Zero(), Vec3<T>::Ones()}, Vec3<T>::Constant(std::numeric_limits<T>::infinity()),
                                   [](ProxyId, BodyIndex, T) { return T(1); }),
                  InvalidArgument);
}

TEMPLATE_TEST_CASE("AABB tree: invariants hold after every operation of random sequences", "[aabb_tree]", float,
                   double) {
  using T = TestType;
  const int ops = scaled(6000, 1500);
  Scene<T> sc(31, T(12));
  std::vector<std::size_t> live;
  for (int op = 0; op < ops; ++op) {
    CAPTURE(op);
    const T u = sc.uniform(0, 1);
    if (live.empty() || u < T(0.35)) {
      sc.add();
      live.push_back(sc.ids.size() - 1);
    } else if (u < T(0.55)) {
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(sc.rng);
      sc.tree.remove(sc.ids[live[at]]);
      sc.ids[live[at]] = ProxyId{};
      live.erase(live.begin() + std::ptrdiff_t(at));
    } else if (u < T(0.95)) {
      const std::size_t k = live[std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(sc.rng)];
      const Vec3<T> d(sc.uniform(-1, 1), sc.uniform(-1, 1), sc.uniform(-1, 1));
      sc.tight[k].lo += d;
      sc.tight[k].hi += d;
      sc.tree.move(sc.ids[k], sc.tight[k], d);
    } else if (u < T(0.98)) {
      const std::size_t k = live[std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(sc.rng)];
      sc.filters[k] = sc.random_filter();
      sc.tree.set_filter(sc.ids[k], sc.filters[k]);
    } else {
      CHECK(sc.tree.update_pairs() == sc.brute_pairs());
    }
    REQUIRE_NOTHROW(sc.tree.validate());
    REQUIRE(sc.tree.size() == live.size());
  }
}

TEST_CASE("AABB tree: height stays logarithmic for sorted inserts", "[aabb_tree]") {
  using T = double;
  const int n = scaled(10000, 2000);
  // Siblings' heights differ by at most k = max_imbalance, so a tree of height h has at least
  // L(h) = L(h-1) + L(max(h-1-k, 0)) leaves, L(0) = 1: the bound is the largest h with
  // L(h) <= n (31 for 10^4, about 2.5 log2 n). What the tree reaches is checked against
  // 2 ceil(log2 n) as well (28 for 10^4; a perfect tree has 14).
  auto slack_bound = [](std::size_t leaves) {
    std::vector<std::size_t> l{1};
    while (l.back() <= leaves) {
      const std::size_t h = l.size();
      l.push_back(l[h - 1] + l[h > std::size_t(AabbTree<T>::max_imbalance) + 1 ? h - 1 - AabbTree<T>::max_imbalance : 0]);
    }
    return int(l.size()) - 2;
  };
  auto two_log2 = [](std::size_t leaves) { return 2 * int(std::ceil(std::log2(double(leaves)))); };
  CHECK(slack_bound(10000) == 31);
  CHECK(slack_bound(1) == 0);
  CHECK(slack_bound(2) == 1);
  SECTION("along a line") {
    AabbTree<T> tree;
    for (int i = 0; i < n; ++i) {
      tree.insert({Vec3<T>(i, 0, 0), Vec3<T>(i + 0.5, 1, 1)}, BodyIndex(i));
      if (i % 1000 == 999) CHECK(tree.height() <= slack_bound(tree.size()));
    }
    CAPTURE(tree.height());
    CHECK(tree.height() <= slack_bound(n));
    CHECK(tree.height() <= two_log2(n));
    CHECK(tree.height() >= int(std::ceil(std::log2(double(n)))));  // no binary tree is lower
    tree.validate();
    // Boxes 0.5 apart along x never meet: no pair.
    CHECK(tree.update_pairs().empty());
  }
  SECTION("a grid in lexicographic order, then removed in the same order") {
    AabbTree<T> tree;
    std::vector<ProxyId> ids;
    const int side = scaled(22, 12);  // 10648 boxes
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        for (int k = 0; k < side; ++k)
          ids.push_back(tree.insert({Vec3<T>(i, j, k), Vec3<T>(i + 0.9, j + 0.9, k + 0.9)}, BodyIndex(ids.size())));
    CAPTURE(tree.height());
    CHECK(tree.height() <= slack_bound(ids.size()));
    CHECK(tree.height() <= two_log2(ids.size()));
    tree.validate();
    for (std::size_t m = 0; m < ids.size() / 2; ++m) tree.remove(ids[m]);
    CHECK(tree.height() <= slack_bound(tree.size()));
    tree.validate();
  }
}

TEST_CASE("AABB tree: a removed proxy's id is refused, never taken for its slot's new proxy", "[aabb_tree]") {
  using T = double;
  AabbTree<T> tree;
  const TBox<T> box{Vec3<T>::Zero(), Vec3<T>::Ones()};
  const ProxyId a = tree.insert(box, 5);
  tree.remove(a);
  const ProxyId b = tree.insert(box, 6);
  REQUIRE(b.index == a.index);  // the slot is reused ...
  CHECK(b.generation != a.generation);  // ... under another generation
  CHECK_FALSE(tree.contains(a));
  CHECK(tree.contains(b));
  CHECK(tree.body(b) == 6);
  CHECK_THROWS_WITH(tree.remove(a), Catch::Contains("was removed"));
  CHECK_THROWS_AS(tree.move(a, box), InvalidArgument);
  CHECK_THROWS_AS(tree.body(a), InvalidArgument);
  CHECK_THROWS_AS(tree.fat_box(a), InvalidArgument);
  CHECK_THROWS_AS(tree.set_filter(a, {}), InvalidArgument);
  CHECK_THROWS_WITH(tree.remove(ProxyId{}), Catch::Contains("not in the tree"));
  CHECK(tree.body(b) == 6);  // b untouched by the refusals
  tree.validate();
  // Bad boxes and settings.
  CHECK_THROWS_AS(tree.insert({Vec3<T>::Ones(), Vec3<T>::Zero()}, 7), InvalidArgument);
  CHECK_THROWS_AS(tree.insert({Vec3<T>::Zero(), Vec3<T>::Constant(std::numeric_limits<T>::infinity())}, 7),
                  InvalidArgument);
  CHECK_THROWS_AS(tree.move(b, box, Vec3<T>::Constant(std::numeric_limits<T>::quiet_NaN())), InvalidArgument);
  CHECK_THROWS_AS(AabbTree<T>(AabbTreeSettings<T>{-1, 2}), InvalidArgument);
  CHECK(tree.size() == 1);
  tree.validate();
}

TEST_CASE("AABB tree: pairs and queries obey the collision filter", "[aabb_tree]") {
  using T = double;
  AabbTree<T> tree;
  const TBox<T> box{Vec3<T>::Zero(), Vec3<T>::Ones()};  // all three overlap
  const ProxyId a = tree.insert(box, 0, {.group = 1, .mask = 2});
  tree.insert(box, 1, {.group = 2, .mask = 1});
  tree.insert(box, 2, {.group = 4, .mask = 0xffffffffu});  // its mask takes all, but neither of the others takes it
  CHECK(tree.update_pairs() == std::vector<CandidatePair>{{0, 1}});
  std::vector<BodyIndex> hit;
  tree.query(box, [&](ProxyId, BodyIndex body) { hit.push_back(body); }, {.group = 1, .mask = 4});
  CHECK(hit == std::vector<BodyIndex>{2});  // 0 and 1 are not in group 4 (and 0's mask refuses group 1)
  tree.set_filter(a, {.group = 1, .mask = 6});  // a now takes group 4 too, and 2 takes everything
  CHECK(tree.update_pairs() == std::vector<CandidatePair>{{0, 1}, {0, 2}});
  tree.set_filter(a, {.group = 8, .mask = 0xffffffffu});  // only 2's mask takes group 8
  CHECK(tree.update_pairs() == std::vector<CandidatePair>{{0, 2}});
  tree.validate();
}

TEMPLATE_TEST_CASE("AABB tree: no allocation once grown", "[aabb_tree]", float, double) {
  using T = TestType;
  const int n = scaled(2000, 300);
  Scene<T> sc(41, T(2.2) * std::cbrt(T(n)));
  sc.tree.reserve(std::size_t(n), std::size_t(20 * n));
  for (int i = 0; i < n; ++i) sc.add();
  sc.tree.update_pairs();
  std::vector<TBox<T>> home = sc.tight;
  // One step: every fifth body swings out of its fat box and back (so the scene cycles), one
  // body is removed and inserted again, the pairs are updated, a query and a ray are cast.
  auto step = [&](int s) {
    const T swing = (s % 2 ? T(0.5) : T(-0.5));
    for (int k = 0; k < n; k += 5) {
      const Vec3<T> d(swing, 0, 0);
      sc.tight[k].lo = home[k].lo + (s % 2 ? d : Vec3<T>::Zero());
      sc.tight[k].hi = home[k].hi + (s % 2 ? d : Vec3<T>::Zero());
      sc.tree.move(sc.ids[k], sc.tight[k], d);
    }
    const std::size_t r = std::size_t(1 + s % 7);
    sc.tree.remove(sc.ids[r]);
    sc.ids[r] = sc.tree.insert(sc.tight[r], BodyIndex(r), sc.filters[r]);
    sc.tree.update_pairs();
    int found = 0;
    sc.tree.query(sc.tight[3], [&](ProxyId, BodyIndex) { ++found; });
    sc.tree.ray_cast(Vec3<T>::Zero(), Vec3<T>::Constant(sc.extent), [&](ProxyId, BodyIndex, T s0) { return s0; });
    return found;
  };
  for (int s = 0; s < 4; ++s) step(s);  // grown
  const long long before = rigid::testing::heap_allocations();
  int found = 0;
  for (int s = 0; s < 20; ++s) found += step(s);
  CHECK(rigid::testing::heap_allocations() - before == 0);
  CHECK(found >= 20);  // each query finds at least body 3 itself
  sc.tree.validate();
}
