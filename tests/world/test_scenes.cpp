// The scenes (scenes/scenes.hpp) against their analytic answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/integrate/all.hpp"
#include "scenes/scenes.hpp"

using namespace rigid;

namespace {

struct Bounces {
  std::vector<double> impact_times, apex_heights;
  double max_penetration = 0;
};

// As the bounce example: the apex of the arc through the last rising step-end state.
template <typename T, typename I>
Bounces drop(T radius, T height, T e, bool exact, T dt, int steps) {
  WorldSettings<T> s;
  s.exact_toi = exact;
  World<T, I, FclDetector<T>> w(s);
  const BodyId ball = scenes::bounce(w, radius, height, e);
  Bounces out;
  double prev_vz = 0, prev_z = double(height);
  bool rising = false;
  for (int i = 0; i < steps && !w.sleeping(ball); ++i) {
    const double t_start = double(w.time());
    w.step(dt);
    out.max_penetration = std::max(out.max_penetration, double(w.diagnostics().max_penetration));
    double t_impact = t_start;
    for (const auto& im : w.impacts())
      if (im.normal_speed > s.solver.restitution_threshold) t_impact = double(im.time);
    const double vz = double(w.velocity(ball).z()), z = double(w.state(ball).x_world.z() - radius);
    if (!rising && vz > 0 && prev_vz <= 0) {
      rising = true;
      out.impact_times.push_back(t_impact);
    } else if (rising && vz <= 0) {
      rising = false;
      out.apex_heights.push_back(prev_z + prev_vz * prev_vz / (2 * 9.81));
    }
    prev_vz = vz;
    prev_z = z;
  }
  return out;
}

}  // namespace

TEST_CASE("drop with exact collision times: first impact at sqrt(2H/g), apexes e^(2k) H to 1e-9", "[world][bounce]") {
  // RK4 is exact for the ballistic quadratic and the time of impact is its root, so the only
  // error is round-off: 1e-9 relative is the bound and leaves six digits of margin.
  const double H = 1.0, e = 0.5;
  const Bounces b = drop<double, RungeKutta4>(0.1, H, e, true, 1.0 / 240.0, 240 * 5);
  REQUIRE(b.impact_times.size() >= 4);
  CHECK(b.impact_times[0] == Approx(std::sqrt(2 * H / 9.81)).epsilon(1e-12));
  // Later impacts: each flight lasts 2 v_k / g with v_k = e^k sqrt(2 g H).
  double t = std::sqrt(2 * H / 9.81);
  for (int k = 1; k < 4; ++k) {
    t += 2 * std::pow(e, k) * std::sqrt(2 * 9.81 * H) / 9.81;
    CHECK(b.impact_times[std::size_t(k)] == Approx(t).epsilon(1e-11));
  }
  REQUIRE(b.apex_heights.size() >= 3);
  for (int k = 1; k <= 3; ++k)
    CHECK(b.apex_heights[std::size_t(k - 1)] == Approx(std::pow(e, 2 * k) * H).epsilon(1e-9));
  // No penetration while it bounces; once the impacts fall below the restitution threshold
  // the touch-down is plastic and the rest of that step is integrated with the ball on the
  // ground, which the contact solver then holds: at most g dt^2 / 2 deep.
  CHECK(b.max_penetration <= 9.81 / (2 * 240.0 * 240.0));
}

TEST_CASE("drop without exact times: the apex error is at most 2 v_k dt", "[world][bounce]") {
  // An impact is seen at the first step start with the ball inside the ground, up to one
  // step late: the turning point is off by at most v_k dt, and the rebound starts from there
  // with the restitution of the pre-step speed; together at most 2 v_k dt of height (v_k the
  // k-th impact speed). Measured at dt = 1/240: errors 4.2e-3, 5.2e-3, 4.1e-3 m.
  const double H = 1.0, e = 0.5, dt = 1.0 / 240.0;
  const Bounces b = drop<double, SemiImplicitEuler>(0.1, H, e, false, dt, 240 * 5);
  REQUIRE(b.apex_heights.size() >= 3);
  for (int k = 1; k <= 3; ++k) {
    const double vk = std::pow(e, k - 1) * std::sqrt(2 * 9.81 * H);
    CHECK(std::abs(b.apex_heights[std::size_t(k - 1)] - std::pow(e, 2 * k) * H) <= 2 * vk * dt);
  }
  CHECK(b.impact_times[0] == Approx(std::sqrt(2 * H / 9.81)).margin(dt));
}

TEST_CASE("drop in float with exact times", "[world][bounce]") {
  // float: the apex is computed from states accurate to ~1e-7 relative; 1e-4 allows for the
  // round-off of 100s of steps.
  const Bounces b = drop<float, RungeKutta4>(0.1f, 1.0f, 0.5f, true, 1.0f / 240.0f, 240 * 3);
  REQUIRE(b.apex_heights.size() >= 2);
  CHECK(b.apex_heights[0] == Approx(0.25).epsilon(1e-4));
  CHECK(b.apex_heights[1] == Approx(0.0625).epsilon(1e-3));
}

TEMPLATE_TEST_CASE("Newton's cradle with e = 1: the last ball leaves at V, the others rest", "[world][cradle]", float,
                   double) {
  using T = TestType;
  // The collision pass applies the two-body collision impulse (docs/conventions.md) contact by
  // contact along the row: each equal-mass e = 1 exchange is exact up to round-off.
  WorldSettings<T> s;
  s.gravity.setZero();
  CollisionWorld<T> w(s);
  const auto ids = scenes::cradle(w, 5, T(1));
  for (int i = 0; i < 120; ++i) w.step(T(1) / T(240));
  const T tol = T(1e3) * std::numeric_limits<T>::epsilon();
  for (std::size_t k = 0; k + 1 < ids.size(); ++k) CHECK(w.velocity(ids[k]).norm() < tol);
  CHECK(w.velocity(ids.back()).x() == Approx(1.0).epsilon(double(tol)));
  CHECK(w.kinetic_energy() == Approx(0.5).epsilon(double(tol)));
}

TEST_CASE("incline: static when tan < mu, else a = g (sin - mu cos) within 1 %", "[world][incline]") {
  struct Case {
    double deg, mu;
  };
  for (const Case c : {Case{20, 0.5}, Case{30, 0.7}, Case{30, 0.5}, Case{45, 0.5}, Case{30, 0.2}}) {
    WorldSettings<double> s;
    s.sleeping = false;  // the friction must hold the box, not sleep
    CollisionWorld<double> w(s);
    const double a = c.deg * std::numbers::pi / 180.0;
    const BodyId box = scenes::incline(w, a, c.mu);
    const Vec3<double> x0 = w.state(box).x_world;
    for (int i = 0; i < 120; ++i) w.step(1.0 / 60.0);
    const Vec3<double> down = scenes::incline_downhill(a);
    const double moved = (w.state(box).x_world - x0).dot(down);
    INFO("angle " << c.deg << " mu " << c.mu << " moved " << moved);
    if (std::tan(a) < c.mu) {
      // Static friction: the first cold step lets it slip by a micrometre (1.2e-6 m measured
      // at 20 degrees); the friction anchor then pulls it back to where it was put (1e-14 m
      // measured after 2 s: the offset shrinks by 1 - baumgarte = 0.8 a step).
      CHECK(std::abs(moved) < 1e-9);
      CHECK(w.velocity(box).norm() < 1e-9);
    } else {
      const double expected = 9.81 * (std::sin(a) - c.mu * std::cos(a));
      CHECK(w.velocity(box).dot(down) / w.time() == Approx(expected).epsilon(0.01));
      CHECK(std::abs(w.velocity(box).y()) < 1e-9);  // no sideways creep
    }
  }
}

TEST_CASE("without friction anchors a sticking box keeps the slip of its cold first step", "[world][incline]") {
  // The control for the anchored case above: the same 20 degree slope, mu = 0.5, anchoring
  // off. The warm-started friction then holds the box where the first step left it.
  WorldSettings<double> s;
  s.sleeping = false;
  s.friction_anchor_distance = 0;
  CollisionWorld<double> w(s);
  const double a = 20 * std::numbers::pi / 180.0;
  const BodyId box = scenes::incline(w, a, 0.5);
  const Vec3<double> x0 = w.state(box).x_world;
  for (int i = 0; i < 120; ++i) w.step(1.0 / 60.0);
  const double moved = (w.state(box).x_world - x0).dot(scenes::incline_downhill(a));
  CHECK(moved > 1e-7);
  CHECK(moved < 1e-5);
  CHECK(w.velocity(box).norm() < 1e-9);
}

TEST_CASE("a stack of 10 cubes stands 10 s at dt = 1/60: drift < 1e-6 m sideways, 1e-4 m down", "[world][stack]") {
  // The bounds (MuJoCo stayed within 1e-5 m). Sleeping off: the solver must hold it.
  WorldSettings<double> s;
  s.sleeping = false;
  CollisionWorld<double> w(s);
  const auto ids = scenes::stack(w, 10);
  const Vec3<double> x0 = w.state(ids.back()).x_world;
  double max_pen = 0;
  for (int i = 0; i < 600; ++i) {
    w.step(1.0 / 60.0);
    max_pen = std::max(max_pen, w.diagnostics().max_penetration);
  }
  const Vec3<double> d = w.state(ids.back()).x_world - x0;
  CHECK(d.head<2>().norm() < 1e-6);
  CHECK(d.z() > -1e-4);
  CHECK(d.z() < 1e-4);
  CHECK(max_pen < 1e-4);
  CHECK(w.diagnostics().contact_count == 40);
}
