// make_convex_hull: every result is checked by hull_report below, which knows nothing of
// Qhull: a closed surface (every undirected edge in exactly two triangles, once each way,
// V - E + F = 2), convex and outward (every hull vertex behind every triangle's plane),
// complete (every input point behind every plane) and made of input points. Complete plus
// made of input points is conv(input) itself, to the tolerance the header states.
#include <rigid/rigid.hpp>  // first, and whole: the names below must still be free after it

#include <catch2/catch.hpp>

#include <chrono>
#include <map>
#include <numbers>
#include <random>
#include <tuple>

#include "rigid/mesh/principal_body.hpp"
#include "rigid/mesh/primitives/tessellation.hpp"
#include "run_size.hpp"
#include "test_helpers.hpp"

// Names Qhull's headers define as macros or declare globally: after <rigid/rigid.hpp> a user
// can still have all of them (each would fail to compile if Qhull leaked it).
namespace {
int True = 1, False = 0, qh = 2, boolT = 3, realT = 4, coordT = 5, pointT = 6, flagT = 7, REALmax = 8, trace0 = 9;
struct facetT {};
struct vertexT {};
struct setT {};
int FORALLfacets() { return 10; }
int FOREACHvertex_(int x) { return x; }
}  // namespace

TEST_CASE("convex hull: Qhull's names do not leak out of rigid.hpp", "[collision][hull]") {
  CHECK(True + False + qh + boolT + realT + coordT + pointT + flagT + REALmax + trace0 == 45);
  CHECK(FORALLfacets() + FOREACHvertex_(1) == 11);
  CHECK(sizeof(facetT) + sizeof(vertexT) + sizeof(setT) == 3);
}

using namespace rigid;

namespace {

template <Scalar T>
struct HullReport {
  std::size_t V = 0, E = 0, F = 0;
  long double volume = 0;
  long double worst_vertex_height = 0;  // largest distance of a hull vertex in front of a face plane
  long double worst_point_height = 0;   // the same for every input point
};

// The independent check. Planes in long double through the triangle's own vertices; every
// failure is a CHECK, so a broken hull reports all of what is wrong with it.
template <Scalar T>
HullReport<T> hull_report(const ConvexHull<T>& hull, const std::vector<Vec3<T>>& input) {
  using L = long double;
  const auto& v = hull.data->vertices;
  const auto& tris = hull.data->triangles;
  HullReport<T> r;
  r.V = v.size();
  r.F = tris.size();

  // Topology: each directed edge once, its reverse once; no vertex left unused.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> used(v.size(), 0);
  for (const auto& t : tris) {
    CHECK((t[0] != t[1] && t[1] != t[2] && t[0] != t[2]));
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}], ++used[t[k]];
  }
  std::size_t bad_edges = 0;
  for (const auto& [e, count] : directed) {
    const auto twin = directed.find({e.second, e.first});
    if (count != 1 || twin == directed.end() || twin->second != 1) ++bad_edges;
  }
  CHECK(bad_edges == 0);
  r.E = directed.size() / 2;
  CHECK(long(r.V) - long(r.E) + long(r.F) == 2);
  CHECK(std::count(used.begin(), used.end(), 0) == 0);

  // Hull vertices are input points, bit for bit.
  auto key = [](const Vec3<T>& p) { return std::tuple{p.x(), p.y(), p.z()}; };
  std::vector<std::tuple<T, T, T>> sorted;
  for (const auto& p : input) sorted.push_back(key(p));
  std::sort(sorted.begin(), sorted.end());
  std::size_t foreign = 0;
  for (const auto& p : v) foreign += !std::binary_search(sorted.begin(), sorted.end(), key(p));
  CHECK(foreign == 0);

  // Planes, outward by construction of the winding; volume by the divergence theorem.
  // Relative to a vertex, so that a hull far from the origin loses nothing to cancellation.
  std::vector<Vec3<L>> normals;
  std::vector<L> offsets;
  const Vec3<L> o = v.at(0).template cast<L>();
  for (const auto& t : tris) {
    const Vec3<L> a = v[t[0]].template cast<L>(), b = v[t[1]].template cast<L>(), c = v[t[2]].template cast<L>();
    const Vec3<L> n = (b - a).cross(c - a);
    r.volume += (a - o).dot((b - o).cross(c - o)) / L(6);
    CHECK(n.norm() > L(0));
    normals.push_back(n.normalized());
    offsets.push_back(normals.back().dot(a - o));
  }
  // The sweep over every input point and face is the costly part (1e5 x 3000): in double
  // for float and double input, which still resolves 1e-16 of the diagonal next to o.
  using S = std::conditional_t<std::is_same_v<T, long double>, long double, double>;
  std::vector<S> plane;  // nx, ny, nz, offset per face
  for (std::size_t f = 0; f < normals.size(); ++f)
    plane.insert(plane.end(), {S(normals[f].x()), S(normals[f].y()), S(normals[f].z()), S(offsets[f])});
  auto height = [&](const Vec3<T>& p) {
    const Vec3<L> q = p.template cast<L>() - o;
    const S x = S(q.x()), y = S(q.y()), z = S(q.z());
    S worst = -std::numeric_limits<S>::infinity();
    for (std::size_t f = 0; f < plane.size(); f += 4)
      worst = std::max(worst, plane[f] * x + plane[f + 1] * y + plane[f + 2] * z - plane[f + 3]);
    return L(worst);
  };
  for (const auto& p : v) r.worst_vertex_height = std::max(r.worst_vertex_height, height(p));
  for (const auto& p : input) r.worst_point_height = std::max(r.worst_point_height, height(p));
  return r;
}

// The report's criteria at the header's stated tolerance, twice the hull width. Measured
// worst cases over this file: a hull vertex 4e-8 widths in front of a face plane (the
// double torus), an input point 6e-4 widths (the 1e-12 clusters); the width itself is
// 1e-9 of the bounding-box diagonal here, except for float far from the origin.
template <Scalar T>
HullReport<T> check_hull(const ConvexHull<T>& hull, const std::vector<Vec3<T>>& input) {
  const HullReport<T> r = hull_report(hull, input);
  const long double tol = convex_hull_tolerance(input);
  CAPTURE(r.V, r.F, r.worst_vertex_height, r.worst_point_height, tol);
  CHECK(r.worst_vertex_height <= tol);
  CHECK(r.worst_point_height <= tol);
  CHECK(r.volume > 0);
  return r;
}

template <Scalar T>
std::vector<Vec3<T>> ball_cloud(std::size_t n, std::uint64_t seed, const Vec3<double>& centre = Vec3<double>::Zero()) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3<T>> pts;
  while (pts.size() < n) {
    const Vec3<double> p(u(rng), u(rng), u(rng));
    if (p.squaredNorm() <= 1) pts.push_back((centre + p).cast<T>());
  }
  return pts;
}

template <Scalar T>
std::string error_text(const std::vector<Vec3<T>>& pts) {
  try {
    (void)make_convex_hull(pts);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no InvalidArgument)";
}

}  // namespace

TEMPLATE_TEST_CASE("convex hull: a cube missing a corner, with corners moved within face planes",
                   "[collision][hull]", float, double, long double) {
  using T = TestType;
  // The case: 7 corners of [-1, 1]^3, two of them moved by eps inside one of their
  // face planes, so the faces through them are nearly, not exactly, coplanar. All 7 points
  // are corners: V = 7 and a triangulated sphere has F = 2V - 4 = 10 (at most 10 for 7
  // points; the broken hull gave 12). Volume: 8 minus the corner tetrahedron 8/6 = 20/3;
  // moving a vertex by eps changes it by at most eps times the area of the faces around it
  // (<= 12), so 24 eps bounds the change for the two moves.
  const T eps = GENERATE(T(1e-3), T(1e-6), T(1e-9), T(1e-13));
  std::vector<Vec3<T>> pts = test::box_corners<T>(Vec3<T>::Constant(T(1)));
  pts.pop_back();                                 // (+1, +1, +1)
  pts[1] += Vec3<T>(-eps, eps, T(0));             // (+1, -1, -1) inside the plane z = -1
  pts[2] += Vec3<T>(T(0), -eps, eps);             // (-1, +1, -1) inside the plane x = -1
  const ConvexHull<T> hull = make_convex_hull(pts);
  const auto r = check_hull(hull, pts);
  CAPTURE(eps);
  CHECK(r.V == 7);
  CHECK(r.F == 10);
  const long double round = std::numeric_limits<T>::epsilon() * 64;
  CHECK(std::abs(r.volume - 20.0L / 3) <= 24 * eps + round);
}

TEMPLATE_TEST_CASE("convex hull: the 501 vertices of a torus in its principal frame", "[collision][hull]", float,
                   double, long double) {
  using T = TestType;
  // A torus with a triangular tube (3 minor segments) and 167 major ones: 501 vertices on
  // three rings, each ring a regular 167-gon: z = 0 at radius R + r, z = +-h at R - r/2,
  // h = r sqrt(3)/2. Every vertex is a corner of the hull (V = 501, F = 2V - 4 = 998), and
  // the hull is two frustums of a pyramid on similar, aligned 167-gons whose side faces are
  // planar trapezoids, exactly coplanar pairs of triangles that rounding in the principal
  // frame makes near-coplanar (the input that made the old face list grow without end).
  // Volume 2 h/3 (A + B + sqrt(A B)), A and B the areas (N/2) rho^2 sin(2 pi/N).
  const int N = 167;
  const long double R = 1, r = 0.3L, h = r * std::sqrt(3.0L) / 2;
  const PrincipalBody<T> body = make_principal_body(tessellate::torus<T>(T(R), T(r), N, 3));
  const std::vector<Vec3<T>>& pts = body.mesh.vertices;
  REQUIRE(pts.size() == 501);
  const ConvexHull<T> hull = make_convex_hull(pts);
  const auto rep = check_hull(hull, pts);
  CHECK(rep.V == 501);
  CHECK(rep.F == 998);
  auto area = [&](long double rho) { return N / 2.0L * rho * rho * std::sin(2 * std::numbers::pi_v<long double> / N); };
  const long double A = area(R + r), B = area(R - r / 2), exact = 2 * h / 3 * (A + B + std::sqrt(A * B));
  // The vertices carry the tessellation's and the principal transform's rounding: a few
  // hundred eps of T relative.
  CHECK(std::abs(rep.volume - exact) <= 1000 * std::numeric_limits<T>::epsilon() * exact);
}

TEMPLATE_TEST_CASE("convex hull: flat input is refused by name", "[collision][hull]", float, double, long double) {
  using T = TestType;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3<T>> plane, line, point;
  for (int i = 0; i < 50; ++i) {
    const double x = u(rng), y = u(rng);
    plane.push_back(Vec3<double>(x, y, 0.3 * x - 0.2 * y + 5).cast<T>());  // a tilted plane
    line.push_back(Vec3<double>(1, 2, 3).cast<T>() * T(x) + Vec3<T>(T(4), T(5), T(6)));
    point.push_back(Vec3<T>(T(1), T(2), T(3)));
  }
  CHECK_THAT(error_text(plane), Catch::Contains("coplanar"));
  CHECK_THAT(error_text(line), Catch::Contains("collinear"));
  CHECK_THAT(error_text(point), Catch::Contains("coincide"));
  CHECK_THAT(error_text(std::vector<Vec3<T>>(3, Vec3<T>::Zero())), Catch::Contains("at least 4 points, got 3"));
  std::vector<Vec3<T>> bad = ball_cloud<T>(10, 1);
  bad[6].y() = std::numeric_limits<T>::quiet_NaN();
  CHECK_THAT(error_text(bad), Catch::Contains("point 6 is not finite"));
  // A cube's face with off-plane noise far below the hull width (1e-9 of the diagonal) is
  // still flat.
  std::vector<Vec3<T>> thin = test::box_corners<T>(Vec3<T>(T(1), T(1), T(0)));
  thin[0].z() = T(1e-12);
  CHECK_THAT(error_text(thin), Catch::Contains("coplanar"));
}

TEMPLATE_TEST_CASE("convex hull: duplicates and near-coincident clusters give one vertex each", "[collision][hull]",
                   float, double, long double) {
  using T = TestType;
  // Every point of a ball cloud three times: the same hull as the cloud once (vertex and
  // face counts, volume to round-off).
  const std::vector<Vec3<T>> once = ball_cloud<T>(300, 5);
  std::vector<Vec3<T>> thrice;
  for (int k = 0; k < 3; ++k) thrice.insert(thrice.end(), once.begin(), once.end());
  const auto a = check_hull(make_convex_hull(once), once);
  const auto b = check_hull(make_convex_hull(thrice), thrice);
  CHECK(a.V == b.V);
  CHECK(a.F == b.F);
  CHECK(std::abs(a.volume - b.volume) <= 64 * std::numeric_limits<T>::epsilon());

  // 20 points within 1e-12 of each corner of [-1, 1]^3, far below the hull width: the hull
  // is the cube, 8 vertices and 12 triangles, volume 8 to the cluster size.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1e-12, 1e-12);
  std::vector<Vec3<T>> clusters;
  for (const auto& c : test::box_corners<double>(Vec3<double>::Constant(1)))
    for (int i = 0; i < 20; ++i) clusters.push_back((c + Vec3<double>(u(rng), u(rng), u(rng))).cast<T>());
  const auto c = check_hull(make_convex_hull(clusters), clusters);
  CHECK(c.V == 8);
  CHECK(c.F == 12);
  CHECK(std::abs(c.volume - 8) <= 1e-9L + 64 * std::numeric_limits<T>::epsilon());
}

TEMPLATE_TEST_CASE("convex hull: a cloud 1e6 m from the origin", "[collision][hull]", float, double, long double) {
  using T = TestType;
  // The same unit-ball cloud at the origin and shifted by 1e6 m on every axis: both pass the
  // check, and the volumes agree to what moving the surface (area < 4 pi) by the shifted
  // coordinates' spacing and each hull's width can change (float's spacing at 1e6 is 0.06 m).
  const Vec3<double> far(1e6, -1e6, 1e6);
  const std::vector<Vec3<T>> here = ball_cloud<T>(2000, 21), there = ball_cloud<T>(2000, 21, far);
  const auto a = check_hull(make_convex_hull(here), here);
  const auto b = check_hull(make_convex_hull(there), there);
  const long double spacing = 2e6L * std::numeric_limits<T>::epsilon();
  const long double moved = spacing + convex_hull_width(here) + convex_hull_width(there);
  CAPTURE(a.volume, b.volume, moved);
  CHECK(std::abs(a.volume - b.volume) <= 4 * std::numbers::pi * moved);
  if constexpr (!std::is_same_v<T, float>) CHECK(a.V == b.V);  // float's 0.06 m spacing at 1e6 moves points
}

TEST_CASE("convex hull: random clouds of 1e5 points", "[collision][hull]") {
  using T = double;
  // Uniform in the unit ball: the check above (every point inside, every vertex an input
  // point) makes the hull conv(cloud). The ball's volume the hull misses shrinks as
  // c n^(-1/2) for n uniform points in 3-d (Renyi and Sulanke; Wieacker 1987); c = 4.5 was
  // measured here (1.4 % at n = 1e5, 4.6 % at 1e4), and the test asks for 2 < c < 7.
  const std::size_t n = testing::scaled<std::size_t>(100'000, 5'000);
  const double ball = 4.0 / 3.0 * std::numbers::pi;
  for (std::uint64_t seed : {1u, 2u}) {
    const std::vector<Vec3<T>> pts = ball_cloud<T>(n, seed);
    const auto t0 = std::chrono::steady_clock::now();
    const ConvexHull<T> hull = make_convex_hull(pts);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const auto r = check_hull(hull, pts);
    CAPTURE(n, seed, ms, r.V, r.F, r.volume / ball);
    WARN("hull of " << n << " points in a ball: " << ms << " ms, " << r.V << " vertices, " << r.F
                    << " triangles, volume " << double(r.volume / ball) << " of the ball");
    const double missing = double(1 - r.volume / ball) * std::sqrt(double(n));
    CHECK(missing > 2);
    CHECK(missing < 7);
  }
  // Uniform in a cube with its 8 corners added: the hull is the cube (8 vertices, 12
  // triangles, volume 8) however many interior points come close to its faces.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3<T>> cube = test::box_corners<T>(Vec3<T>::Constant(1));
  while (cube.size() < n) cube.emplace_back(u(rng), u(rng), u(rng));
  std::shuffle(cube.begin(), cube.end(), rng);
  const auto c = check_hull(make_convex_hull(cube), cube);
  CHECK(c.V == 8);
  CHECK(c.F == 12);
  CHECK(std::abs(c.volume - 8) <= 1e-12L);
}

TEST_CASE("convex hull: 1e5 points on a sphere, every one a vertex", "[collision][hull]") {
  using T = double;
  // Every point of a sphere is extreme: V = n and F = 2n - 4. The inscribed polytope misses
  // O(1/n) of the ball's volume: below 20/n (2000 points: < 1 %, the shapes test's figure).
  const std::size_t n = testing::scaled<std::size_t>(100'000, 2'000);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3<T>> pts;
  for (std::size_t i = 0; i < n; ++i) pts.push_back(Vec3<T>(g(rng), g(rng), g(rng)).normalized());
  const auto t0 = std::chrono::steady_clock::now();
  const ConvexHull<T> hull = make_convex_hull(pts);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  WARN("hull of " << n << " points on a sphere: " << ms << " ms, " << hull.data->triangles.size() << " triangles");
  CHECK(hull.data->vertices.size() == n);
  CHECK(hull.data->triangles.size() == 2 * n - 4);
  const auto mp = mass_properties<T>(hull, Density<T>{T(1)});
  const double ball = 4.0 / 3.0 * std::numbers::pi;
  CHECK(mp.volume < ball);
  CHECK(mp.volume > (1 - 20.0 / double(n)) * ball);
}
