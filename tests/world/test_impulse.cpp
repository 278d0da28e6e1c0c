// The collision impulse (docs/conventions.md, "The collision impulse") and the material
// combine rule, against their defining
// properties (not against the code's own formula); then the world's exact-time impacts against
// fixed bodies (WorldSettings::exact_toi), against flight times, restitution and energy.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/integrate/runge_kutta.hpp"
#include "rigid/response/impulse.hpp"
#include "rigid/response/material.hpp"
#include "rigid/body/mass_properties.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/mesh/primitives/tessellation.hpp"
#include "scenes/scenes.hpp"

using namespace rigid;

TEMPLATE_TEST_CASE("the collision impulse gives v_rel+ = -e v_rel- at the contact point", "[response]", float, double,
                   long double) {
  using T = TestType;
  // A tumbling box hits a fixed plane with a corner: the normal relative velocity of the
  // material point after the impulse must be -e times the one before. Round-off tolerance.
  const auto m = MassProperties<T>::solid_box(T(2), Vec3<T>(T(1), T(2), T(0.5)));
  const Mat3<T> R = so3_exp(Vec3<T>(T(0.3), T(-0.2), T(0.7)));
  ImpulseBody<T> a, ground;
  a.inv_mass = m.inverse_mass();
  a.inv_inertia = R * m.I_body_inverse() * R.transpose();
  a.v = Vec3<T>(T(1), T(0.5), T(-3));
  a.w = Vec3<T>(T(2), T(-1), T(0.5));
  const Vec3<T> ra = R * Vec3<T>(T(-0.5), T(1), T(-0.25));
  const Vec3<T> rb = Vec3<T>::Zero(), n = Vec3<T>::UnitZ();
  const T e = T(0.6);
  const T before = n.dot(relative_velocity(a, ra, ground, rb));
  REQUIRE(before < T(0));
  const Vec3<T> p0 = a.v / a.inv_mass;
  const T j = collision_impulse(a, ra, ground, rb, n, e);
  apply_impulse(a, ra, ground, rb, Vec3<T>(j * n));
  const T after = n.dot(relative_velocity(a, ra, ground, rb));
  const T tol = T(100) * std::numeric_limits<T>::epsilon() * std::abs(before);
  CHECK(std::abs(after + e * before) < tol);
  CHECK(j > T(0));
  // The impulse is j n: momentum changes by exactly that.
  CHECK((a.v / a.inv_mass - p0 - j * n).norm() < tol * T(10));
  // Separating or resting contacts get nothing.
  CHECK(collision_impulse(a, ra, ground, rb, n, e) == T(0));
}

TEST_CASE("friction in an impact stays within the Coulomb cone and never adds energy", "[response]") {
  const auto m = MassProperties<double>::solid_sphere(1.0, 0.5);
  ImpulseBody<double> a, b;
  a.inv_mass = 1.0;
  a.inv_inertia = Mat3<double>::Identity() * m.I_body_inverse()(0, 0);
  a.v = Vec3<double>(5, 0, -1);  // grazing: the slip cannot be stopped by mu j
  const Vec3<double> ra(0, 0, -0.5), rb = Vec3<double>::Zero(), n = Vec3<double>::UnitZ();
  auto energy = [&] { return 0.5 * a.v.squaredNorm() + 0.5 * a.w.dot(a.w / a.inv_inertia(0, 0)); };
  const double e0 = energy();
  const Vec3<double> v0 = a.v;
  const double j = resolve_impact(a, ra, b, rb, n, 0.5, 0.2);
  const Vec3<double> dp = a.v - v0;  // m = 1
  CHECK(j == Approx(1.5));           // (1 + e) * 1
  CHECK(std::hypot(dp.x(), dp.y()) <= 0.2 * j * (1 + 1e-12));
  CHECK(energy() <= e0);
}

TEST_CASE("materials combine symmetrically: sqrt(mu_a mu_b), max(e_a, e_b)", "[response]") {
  const Material<double> a{0.2, 0.5}, b{0.8, 0.0};
  CHECK(combine_friction(a, b) == 0.0);
  CHECK(combine_friction(a, a) == Approx(0.5));
  CHECK(combine_restitution(a, b) == 0.8);
  CHECK(combine_restitution(b, a) == 0.8);
  CHECK_THROWS_AS(require_valid(Material<double>{1.5, 0.5}), InvalidArgument);
  CHECK_THROWS_AS(require_valid(Material<double>{0.5, -1.0}), InvalidArgument);
}

// ---- exact collision times against any fixed body (WorldSettings::exact_toi) -------------
//
// The world's exact impacts (world.hpp, first_impact) against answers that do not come from
// the code: the ballistic flight time sqrt(2H/g), the restitution law (apex e^(2k) H after the
// k-th bounce), the energy an e = 1 impulse keeps. RK4 is exact for the ballistic quadratic
// (constant force, no spin), so the only error left in the bounce figures is where the impact
// is placed, which is what these tests measure.

namespace {

constexpr double g = 9.81;

struct Drop {
  std::vector<double> impact_times, apex_heights;  // apex: of the lowest point above the surface
  double max_spin = 0;                             // |w| over the run
  std::size_t impacts = 0;
};

enum class Ground { half_space, box };

// A fixed ground whose top is z = 0: the half-space z <= 0, or a 4 x 4 x 1 m box below it.
template <typename W>
BodyId add_ground(W& w, Ground kind, double restitution) {
  BodyDesc<double> d;
  d.type = BodyType::fixed;
  d.material = {restitution, 0};
  if (kind == Ground::half_space) {
    d.shape.emplace(HalfSpace<double>{Vec3<double>::UnitZ(), 0});
  } else {
    d.shape.emplace(Box<double>(4, 4, 1));
    d.position = Vec3<double>(0, 0, -0.5);
  }
  return w.add_body(d);
}

// Drops `shape` (mass 1) with its lowest point H above the ground at rest, steps `seconds` at
// dt, and records impacts and apexes as the bounce example does: the apex of the arc through
// the last rising step-end state.
Drop drop_on(Ground kind, const Shape<double>& shape, const MassProperties<double>& mass, double half_height, double H,
             double e, double dt, double seconds) {
  WorldSettings<double> s;
  s.exact_toi = true;
  World<double, RungeKutta4, FclDetector<double>> w(s);
  add_ground(w, kind, e);
  BodyDesc<double> d;
  d.shape = shape;
  d.mass = mass;
  d.material = {e, 0};
  d.position = Vec3<double>(0, 0, half_height + H);
  const BodyId body = w.add_body(d);
  Drop out;
  double prev_vz = 0, prev_z = H;
  bool rising = false;
  for (int i = 0; i < int(std::lround(seconds / dt)) && !w.sleeping(body); ++i) {
    const double t_start = w.time();
    w.step(dt);
    double t_impact = t_start;
    for (const auto& im : w.impacts())
      if (im.normal_speed > s.solver.restitution_threshold) t_impact = im.time;
    out.impacts += w.impacts().size();
    out.max_spin = std::max(out.max_spin, w.angular_velocity(body).norm());
    const double vz = w.velocity(body).z(), z = w.state(body).x_world.z() - half_height;
    if (!rising && vz > 0 && prev_vz <= 0) {
      rising = true;
      out.impact_times.push_back(t_impact);
    } else if (rising && vz <= 0) {
      rising = false;
      out.apex_heights.push_back(prev_z + prev_vz * prev_vz / (2 * g));
    }
    prev_vz = vz;
    prev_z = z;
  }
  return out;
}

double relative_error(double value, double exact) { return std::abs(value - exact) / std::abs(exact); }

}  // namespace

TEST_CASE("exact_toi: a sphere dropped on a fixed box bounces as on a half-space, apexes e^(2k) H",
          "[world][exact_toi]") {
  // H = 1 m, e = 0.5, dt = 1/240 (the bounce example's scene). On the half-space the impact is
  // the analytic root (measured 1e-15 relative, tests/world/test_scenes.cpp); on the box it is
  // conservative advancement refined by a secant to |d| <= 1e-13 m. An impact delta off the
  // surface moves the k-th apex by at most delta (1 - e^2)(1 + e^2 + ...) <= delta, so at most
  // 1e-13 / 0.0156 = 6e-12 relative for k = 3. Bound: the 1e-9 (measured 2e-14).
  const double H = 1, e = 0.5, dt = 1.0 / 240.0;
  const Shape<double> ball{Sphere<double>(0.1)};
  const auto mass = MassProperties<double>::solid_sphere(1, 0.1);
  const Drop plane = drop_on(Ground::half_space, ball, mass, 0.1, H, e, dt, 5);
  const Drop box = drop_on(Ground::box, ball, mass, 0.1, H, e, dt, 5);
  for (const Drop* d : {&plane, &box}) {
    REQUIRE(d->impact_times.size() >= 4);
    REQUIRE(d->apex_heights.size() >= 3);
    CHECK(relative_error(d->impact_times[0], std::sqrt(2 * H / g)) <= 1e-12);
    for (int k = 1; k <= 3; ++k) CHECK(relative_error(d->apex_heights[std::size_t(k - 1)], std::pow(e, 2 * k) * H) <= 1e-9);
  }
  // The two grounds give the same bounces (each within the bound above of the same answer).
  for (int k = 1; k <= 3; ++k)
    CHECK(std::abs(box.apex_heights[std::size_t(k - 1)] - plane.apex_heights[std::size_t(k - 1)]) <=
          2e-9 * std::pow(e, 2 * k) * H);
}

TEST_CASE("exact_toi: a cube dropped flat bounces without spin, on a half-space and on a fixed box",
          "[world][exact_toi]") {
  // A 0.2 m cube, lowest face 1 m up, e = 0.5, no friction, RK4 at dt = 1/240. The four corners
  // meet the surface together: the sequential impulses over the four points must leave it with
  // v_z = -e v_z- and no spin (the symmetric solution; one corner at a time would tip it). Its
  // flight is as the sphere's, so the figures and bounds are the sphere's (1e-12 on the first
  // impact time, 1e-9 on the apexes); spin: the impulses are met to 64 ulps of the approach
  // speed (world.hpp), so |w| stays at round-off, bound 1e-9 rad/s.
  const double H = 1, e = 0.5, dt = 1.0 / 240.0, side = 0.2;
  const Shape<double> cube{Box<double>(side, side, side)};
  const auto mass = MassProperties<double>::solid_box(1, Vec3<double>::Constant(side));
  for (const Ground kind : {Ground::half_space, Ground::box}) {
    INFO((kind == Ground::box ? "fixed box" : "half-space"));
    const Drop d = drop_on(kind, cube, mass, side / 2, H, e, dt, 3);
    REQUIRE(d.impact_times.size() >= 3);
    REQUIRE(d.apex_heights.size() >= 2);
    CHECK(relative_error(d.impact_times[0], std::sqrt(2 * H / g)) <= 1e-12);
    for (int k = 1; k <= 2; ++k) CHECK(relative_error(d.apex_heights[std::size_t(k - 1)], std::pow(e, 2 * k) * H) <= 1e-9);
    CHECK(d.max_spin <= 1e-9);
  }
}

namespace {

// The stress suite's fast case (tests/stress/test_world_stress.cpp): `shape` at 100 m/s along
// +x from x = -1 towards a 1 cm fixed wall at x = 0 (near face x = -0.005), no gravity,
// e = 0.5, h = 1/60: one step moves it 1.67 m, so both ends of the step are clear of the wall.
struct Fast {
  double furthest = -1e300;  // the largest centre x over the step ends
  Vec3<double> v = Vec3<double>::Zero(), w = Vec3<double>::Zero();
  std::size_t impacts = 0;
};

Fast fast_at_wall(const Shape<double>& shape, const MassProperties<double>& mass, bool exact_toi) {
  WorldSettings<double> s;
  s.gravity.setZero();
  s.exact_toi = exact_toi;
  CollisionWorld<double> w(s);
  scenes::thin_wall(w);
  BodyDesc<double> d;
  d.shape = shape;
  d.mass = mass;
  d.material = {0.5, 0};
  d.position = Vec3<double>(-1, 0, 1);
  d.velocity = Vec3<double>(100, 0, 0);
  const BodyId id = w.add_body(d);
  Fast out;
  for (int i = 0; i < 30; ++i) {
    w.step(1.0 / 60.0);
    out.furthest = std::max(out.furthest, w.state(id).x_world.x());
    out.impacts += w.impacts().size();
  }
  out.v = w.velocity(id);
  out.w = w.angular_velocity(id);
  return out;
}

}  // namespace

TEST_CASE("exact_toi: a 5 cm sphere and a 5 cm cube at 100 m/s stop at a 1 cm fixed wall and leave at e v",
          "[world][exact_toi][high-speed]") {
  // The body's front (2.5 cm from its centre) reaches the near face x = -0.005 at the impact, so
  // the centre never passes x = -0.03; with no gravity the motion is a straight line and the
  // advancement lands on the face to ~1e-13 m: bound 1e-9 m. After the impact v_x = -e 100 =
  // -50 m/s (the collision impulse, fixed wall), to round-off of the impulse: bound 1e-9 relative.
  const Fast ball = fast_at_wall(Shape<double>{Sphere<double>(0.025)}, MassProperties<double>::solid_sphere(0.1, 0.025),
                                 true);
  CHECK(ball.furthest <= -0.03 + 1e-9);
  CHECK(std::abs(ball.v.x() + 50) <= 1e-9 * 50);
  CHECK(ball.impacts == 1);
  // The cube meets the wall face-on with four corners: no spin, no sideways velocity.
  const Fast cube = fast_at_wall(Shape<double>{Box<double>(0.05, 0.05, 0.05)},
                                 MassProperties<double>::solid_box(0.1, Vec3<double>::Constant(0.05)), true);
  CHECK(cube.furthest <= -0.03 + 1e-9);
  CHECK(std::abs(cube.v.x() + 50) <= 1e-9 * 50);
  CHECK(cube.v.tail<2>().norm() <= 1e-9 * 50);
  CHECK(cube.w.norm() <= 1e-9);
  CHECK(cube.impacts == 1);
}

TEST_CASE("exact_toi off: the 100 m/s sphere passes through the 1 cm fixed wall", "[world][exact_toi][high-speed]") {
  // Why the option exists: without it the sphere is tested against the wall only at the step
  // ends, 1.67 m apart, and both are clear of it (an elastic pair gets no speculative contact).
  const Fast ball = fast_at_wall(Shape<double>{Sphere<double>(0.025)}, MassProperties<double>::solid_sphere(0.1, 0.025),
                                 false);
  CHECK(ball.furthest > 1);
  CHECK(ball.v.x() == 100);
  CHECK(ball.impacts == 0);
}

TEST_CASE("exact_toi: a tilted cube lands on a corner, e = 1 without friction keeps the energy",
          "[world][exact_toi]") {
  // A 0.2 m cube turned so that one corner is lowest (about x by 0.3 rad, then about y by
  // 0.4 rad), no spin, that corner 0.3 m above a fixed ground, e = 1, no friction. RK4 keeps
  // the ballistic flight's energy to round-off (constant force, no spin), and an e = 1 impulse
  // at one point keeps the kinetic energy exactly (the relative normal speed reverses: Baraff
  // 1997; docs/conventions.md), so the total energy over the step with the impact must not
  // change but by round-off: bound 1e-12 relative. The cube must also leave spinning (the impulse is off
  // the centre) and rising.
  for (const Ground kind : {Ground::half_space, Ground::box}) {
    INFO((kind == Ground::box ? "fixed box" : "half-space"));
    WorldSettings<double> s;
    s.exact_toi = true;
    World<double, RungeKutta4, FclDetector<double>> w(s);
    add_ground(w, kind, 1);
    BodyDesc<double> d;
    const double side = 0.2;
    d.shape.emplace(Box<double>(side, side, side));
    d.mass = MassProperties<double>::solid_box(1, Vec3<double>::Constant(side));
    d.material = {1, 0};
    d.orientation = so3_exp(Vec3<double>(0, 0.4, 0)) * so3_exp(Vec3<double>(0.3, 0, 0));
    const double lowest = side / 2 * d.orientation.row(2).cwiseAbs().sum();  // the support along -z
    d.position = Vec3<double>(0, 0, 0.3 + lowest);
    const BodyId cube = w.add_body(d);
    double before = 0, after = 0;
    bool hit = false;
    for (int i = 0; i < 240 && !hit; ++i) {
      before = w.kinetic_energy() + w.potential_energy();
      w.step(1.0 / 240.0);
      if (!w.impacts().empty()) {
        hit = true;
        after = w.kinetic_energy() + w.potential_energy();
        CHECK(w.impacts().size() == 1);
      }
    }
    REQUIRE(hit);
    CHECK(std::abs(after - before) <= 1e-12 * std::abs(before));
    CHECK(w.angular_velocity(cube).norm() > 1);
    CHECK(w.velocity(cube).z() > 0);
    // The impact time is that of the corner's free fall, sqrt(2 * 0.3 / g), to the root's
    // precision (1e-12 relative as above).
    CHECK(relative_error(w.impacts().front().time, std::sqrt(2 * 0.3 / g)) <= 1e-12);
  }
}

TEST_CASE("exact_toi: a mesh cube dropped flat on a fixed box is caught by sampling, apexes e^(2k) H",
          "[world][exact_toi][mesh]") {
  // A body or fixed body that is a mesh has no distance from the detector (a non-convex mesh
  // reports crossing triangles only), so the world samples the step at the thicker body's inner
  // radius and bisects on overlap to 1e-9 of the step: the impact lands at most
  // 1e-9 / 240 s = 4.2e-12 s after the surfaces meet (bound 1e-10 relative of 0.45 s), with
  // them overlapping by at most 4.5 m/s times that, 1.9e-11 m. An impact delta above or below
  // the surface moves the k-th apex by at most delta (1 - e^2)(1 + e^2 + ...) <= delta: at most
  // 1.9e-11 / 0.0625 = 3e-10 relative for k = 2, bound the 1e-9. The four corners share
  // the impulse: no spin, bound 1e-9 rad/s as for the box.
  const double H = 1, e = 0.5, side = 0.2;
  const Shape<double> cube{Mesh<double>(tessellate::box(Vec3<double>(side, side, side)))};
  const auto mass = MassProperties<double>::solid_box(1, Vec3<double>::Constant(side));
  const Drop d = drop_on(Ground::box, cube, mass, side / 2, H, e, 1.0 / 240.0, 2);
  REQUIRE(d.impact_times.size() >= 3);
  REQUIRE(d.apex_heights.size() >= 2);
  CHECK(relative_error(d.impact_times[0], std::sqrt(2 * H / g)) <= 1e-10);
  for (int k = 1; k <= 2; ++k) CHECK(relative_error(d.apex_heights[std::size_t(k - 1)], std::pow(e, 2 * k) * H) <= 1e-9);
  CHECK(d.max_spin <= 1e-9);
}
