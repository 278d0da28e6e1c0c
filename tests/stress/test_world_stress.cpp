// World stress, in double at the examples' step h = 1/60 s: tall stacks and pyramids standing
// 30 s, heavy boxes on light ones, a fast sphere against a thin wall, and randomised scenes
// from fixed seeds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/collision/time_of_impact.hpp"
#include "scenes/scenes.hpp"
#include "stress_support.hpp"

using namespace rigid;
using rigid::stress::fmt;
using rigid::stress::summary;
using W = CollisionWorld<double>;

namespace {

constexpr double h = 1.0 / 60.0;

struct Standing {
  double worst_horizontal = 0;  // max over boxes and steps of the horizontal distance from the start
  double worst_vertical = 0;    // ... and of |z - z0|
  double lowest_top = 1e300;    // the top box's lowest z over the run
};

// Steps the world for `seconds` and tracks how far each body in ids strayed from where it started.
Standing stand(W& w, const std::vector<BodyId>& ids, double seconds) {
  std::vector<Vec3<double>> start;
  for (const BodyId id : ids) start.push_back(w.state(id).x_world);
  Standing out;
  const int steps = int(std::lround(seconds / h));
  for (int i = 0; i < steps; ++i) {
    w.step(h);
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const Vec3<double> d = w.state(ids[k]).x_world - start[k];
      out.worst_horizontal = std::max(out.worst_horizontal, std::hypot(d.x(), d.y()));
      out.worst_vertical = std::max(out.worst_vertical, std::abs(d.z()));
    }
    out.lowest_top = std::min(out.lowest_top, w.state(ids.back()).x_world.z());
  }
  return out;
}

}  // namespace

// The criterion for both: every box within 1 mm of where it started, horizontally and
// vertically, at every step of 30 s. A box that has fallen (or a stack that has sunk into
// itself, or toppled) is centimetres to metres away; 1 mm is 0.1 % of a box side. Sleeping is
// off, so that the solver has to hold the structure at every step instead of freezing it
// after 0.5 s at rest.
constexpr double stand_tolerance = 1e-3;

WorldSettings<double> awake_settings() {
  WorldSettings<double> s;
  s.sleeping = false;
  return s;
}

namespace {
// Runs `stand`, prints its figures against the criterion and checks them.
void check_stands(const std::string& name, W& w, const std::vector<BodyId>& ids, double seconds) {
  const Standing r = stand(w, ids, seconds);
  summary(name + " for " + fmt(seconds) + " s", "worst horizontal = " + fmt(r.worst_horizontal) +
          " m, worst vertical = " + fmt(r.worst_vertical) + " m, top box lowest z = " + fmt(r.lowest_top) + " m",
          "both <= 1e-3 m");
  CHECK(r.worst_horizontal <= stand_tolerance);
  CHECK(r.worst_vertical <= stand_tolerance);
}
}  // namespace

TEST_CASE("a stack of 20 unit cubes stands 30 s at h = 1/60", "[stress][stack]") {
  W w(awake_settings());
  const std::vector<BodyId> ids = scenes::stack(w, 20);
  check_stands("stack 20", w, ids, stress::scaled(30.0, 3.0));
}

// Each cube rests on two: two strip-shaped manifolds (0.475 x 1 m). What holds it (measured,
// docs/stability.md): the clipped manifold keeps a tilted face's far edge as a speculative
// contact (the narrow phase gave the touching edge only, and the boxes rocked on it: 31 mm of
// creep), and static friction anchors pull back the residual slip of iterated friction. The
// worst drift is the cold start's first 0.2 s (the solver's 10 iterations do not converge a
// 10-layer cold start); after that the boxes return to within 42 um of where they started.
// Its ~110 manifolds are solved in pair order (SolverSettings::colouring_min_manifolds is off):
// 0.49 mm worst. Coloured level by level (stages/solve_schedule.hpp, colouring_min_manifolds 0)
// it is 0.85 mm, in colours without levels 1.38 mm: the cold start is sensitive to the order.
TEST_CASE("a 10-layer pyramid of 55 unit cubes stands 30 s at h = 1/60", "[stress][pyramid]") {
  W w(awake_settings());
  const std::vector<BodyId> ids = scenes::pyramid(w, 10);
  check_stands("pyramid 10", w, ids, stress::scaled(30.0, 2.0));
}

namespace {

struct MassRatioRun {
  double deepest_settled = 0;  // deepest contact over the steps after the first second
  double sunk_1s = 0, sunk_end = 0;  // heavy box below its resting height z = 1.5 m
};

// A 1 kg unit cube on the ground and a unit cube `ratio` times heavier on top, released
// `drop` above resting contact, 10 s with sleeping off.
MassRatioRun mass_ratio_run(double ratio, double drop) {
  W w(awake_settings());
  scenes::ground(w);
  const Material<double> m{0, 0.5};
  scenes::cube(w, 1.0, 1.0, Vec3<double>(0, 0, 0.5), m);
  const BodyId heavy = scenes::cube(w, 1.0, ratio, Vec3<double>(0, 0, 1.5 + drop), m);
  MassRatioRun r;
  const int steps = stress::scaled(600, 120);
  for (int i = 0; i < steps; ++i) {
    w.step(h);
    if (i >= 60)
      r.deepest_settled = std::max({r.deepest_settled, w.diagnostics().max_penetration_after,
                                    w.diagnostics().max_penetration});
    if (i == 59) r.sunk_1s = 1.5 - w.state(heavy).x_world.z();
  }
  r.sunk_end = 1.5 - w.state(heavy).x_world.z();
  summary("mass ratio " + fmt(ratio) + ", dropped " + fmt(drop) + " m",
          "deepest penetration after 1 s = " + fmt(r.deepest_settled) + " m, heavy box below resting height: " +
              fmt(r.sunk_1s) + " m at 1 s, " + fmt(r.sunk_end) + " m at the end",
          "all <= 1e-2 m");
  return r;
}

// Criterion: once settled (after the first second, so that a drop's impact, which discrete
// detection sees only after the box has moved up to v h = 2.3 cm into the other, is over), no
// contact deeper than 1 cm and the heavy box within 1 cm of resting height: sinking through
// would take it 1 m down. 1 cm is where a user sees the boxes overlap; a well-conditioned
// resting contact keeps ~ the slop (2e-6 m).
void check_mass_ratio(const MassRatioRun& r) {
  CHECK(r.deepest_settled <= 1e-2);
  CHECK(std::abs(r.sunk_1s) <= 1e-2);
  CHECK(std::abs(r.sunk_end) <= 1e-2);
}

}  // namespace

TEST_CASE("a box 100 and 1000 times heavier resting on a light one does not sink through", "[stress][mass-ratio]") {
  for (const double ratio : {100.0, 1000.0}) check_mass_ratio(mass_ratio_run(ratio, 0.0));
}

// Dropped 10 cm (1.4 m/s), the heavy box is seen only once it is up to v h = 2.3 cm inside the
// light one. Plain Gauss-Seidel position projection then moved the light box, not the heavy
// one (1.8 cm deep at 1 s for 100:1, still 1.7 cm at 10 s for 1000:1); the position shock
// pass (contact_solver.hpp, solve_positions) freezes the light box below and lifts the heavy
// one out at once: 2e-6 m (the slop) at 1 s for both ratios.
TEST_CASE("a box 100 and 1000 times heavier dropped 10 cm onto a light one does not sink through",
          "[stress][mass-ratio]") {
  for (const double ratio : {100.0, 1000.0}) check_mass_ratio(mass_ratio_run(ratio, 0.1));
}

TEST_CASE("high speed: the collision module's time of impact catches a 5 cm sphere at 100 m/s on a 1 cm wall",
          "[stress][high-speed]") {
  // The step at h = 1/60 moves the sphere 1.67 m, the wall is 1 cm thick: the poses at both
  // ends of the step are clear of the wall. The exact time of first contact is when the
  // sphere's front (radius 2.5 cm) reaches the wall's near face: s = (1 - 0.005 - 0.025) / 1.667.
  const Collider<double> ball(Sphere<double>(0.025)), wall(Box<double>(0.01, 2, 2));
  const Pose<double> a0{Vec3<double>(-1, 0, 1), Mat3<double>::Identity()};
  const Pose<double> a1{Vec3<double>(-1 + 100 * h, 0, 1), Mat3<double>::Identity()};
  const Pose<double> b{Vec3<double>(0, 0, 1), Mat3<double>::Identity()};
  const double exact = (1 - 0.005 - 0.025) / (100 * h);
  const auto ca = conservative_advancement(ball, a0, a1, wall, b, b);
  summary("high speed, conservative advancement", "hit = " + std::to_string(ca.hit) + ", time = " + fmt(ca.time) +
          " (exact " + fmt(exact) + ")", "hit, |time - exact| <= 1e-6 m / 1.67 m");
  CHECK(ca.hit);
  CHECK(std::abs(ca.time - exact) * 100 * h <= 1e-6);  // distance tolerance 1e-6 m (TimeOfImpactOptions)
}

namespace {
// The 5 cm, 0.1 kg sphere sent from x = -1 m at +100 m/s (e = 0.5) towards whatever wall w has,
// 30 steps: its id and the furthest x its centre reached at a step end.
std::pair<BodyId, double> fly_at_wall(W& w) {
  const BodyId ball = scenes::sphere(w, 0.025, 0.1, Vec3<double>(-1, 0, 1), Material<double>{0.5, 0},
                                     Vec3<double>(100, 0, 0));
  double furthest = -1e300;
  for (int i = 0; i < 30; ++i) {
    w.step(h);
    furthest = std::max(furthest, w.state(ball).x_world.x());
  }
  return {ball, furthest};
}
}  // namespace

// Until exact_toi covered every static body this failed (issue 7 report): the thin box got no
// time of impact, the sphere was tested against it only at the ends of each step (both clear of
// it) and passed through. Now the world advances the sphere to its first contact with the box
// by conservative advancement (world.hpp, first_impact) and bounces it there.
TEST_CASE("high speed: a 5 cm sphere at 100 m/s does not pass through a 1 cm static wall with exact_toi on",
          "[stress][high-speed]") {
  WorldSettings<double> s;
  s.gravity.setZero();
  s.exact_toi = true;
  W w(s);
  scenes::thin_wall(w);
  // Criterion: the sphere's centre never gets past the wall's near face less its radius
  // (x <= -0.005 - 0.025 + 1e-3 at every step end), and it ends moving back (v_x < 0).
  const auto [ball, furthest] = fly_at_wall(w);
  summary("high speed, world exact_toi vs a static thin box", "furthest centre x = " + fmt(furthest) +
          " m, final v_x = " + fmt(w.velocity(ball).x()) + " m/s", "x <= -0.029 m, final v_x < 0");
  CHECK(furthest <= -0.03 + 1e-3);
  CHECK(w.velocity(ball).x() < 0);
}

TEST_CASE("high speed: the same sphere against a static half-space wall with exact_toi on", "[stress][high-speed]") {
  // What exact_toi does today: the wall's near face as a half-space {x >= -0.005} is solid on
  // the far side (outward normal -x). The impact time is the root of the ballistic
  // quadratic, so the sphere reverses exactly at the face: x never exceeds -0.005 - 0.025.
  WorldSettings<double> s;
  s.gravity.setZero();
  s.exact_toi = true;
  W w(s);
  BodyDesc<double> d;
  d.type = BodyType::fixed;
  d.shape.emplace(HalfSpace<double>(Vec3<double>(-1, 0, 0), 0.005));  // -x <= 0.005
  d.material = {0.5, 0};
  w.add_body(d);
  const auto [ball, furthest] = fly_at_wall(w);
  // After the impact v = -e v = -50 m/s (the collision impulse, e = 0.5, B static).
  summary("high speed, world exact_toi vs a half-space wall",
          "furthest centre x = " + fmt(furthest) + " m, final v_x = " + fmt(w.velocity(ball).x()) + " m/s",
          "x <= -0.03 + 1e-9 m, v_x = -50 m/s to 1e-9");
  CHECK(furthest <= -0.03 + 1e-9);
  CHECK(std::abs(w.velocity(ball).x() + 50) <= 1e-9 * 50);
}

// ---- randomised scenes --------------------------------------------------------------------

namespace {

struct RandomScene {
  std::vector<BodyId> ids;
  double mass_total = 0;
};

// n bodies of random shape (sphere, box, capsule, cylinder), size 0.1-0.5 m, density 500-2000
// kg/m^3, placed on a grid (so none overlap at the start) 0.5-4 m above the ground, with random
// velocities up to 5 m/s, spins up to 10 rad/s, restitution in [0, 1], friction in [0, 1].
RandomScene random_scene(W& w, std::uint64_t seed, int n) {
  std::uint64_t rng = seed;
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * 0.5 * (scenes::unit_noise(rng) + 1); };
  w.reserve(std::size_t(n) + 1);
  scenes::ground(w, 0.5, uniform(0, 1));
  RandomScene out;
  const int side = int(std::ceil(std::sqrt(double(n))));
  for (int i = 0; i < n; ++i) {
    BodyDesc<double> d;
    const double size = uniform(0.1, 0.5), density = uniform(500, 2000);
    const int kind = int(uniform(0, 4)) % 4;
    if (kind == 0) d.shape = Shape<double>{Sphere<double>(size / 2)};
    if (kind == 1) d.shape = Shape<double>{Box<double>(size, uniform(0.1, 0.5), uniform(0.1, 0.5))};
    if (kind == 2) d.shape = Shape<double>{Capsule<double>(size / 4, uniform(0.05, 0.3))};
    if (kind == 3) d.shape = Shape<double>{Cylinder<double>(size / 2, uniform(0.1, 0.5))};
    d.mass = mass_properties(*d.shape, Density<double>{density}).properties;
    d.position = Vec3<double>(0.8 * (i % side) - 0.4 * side, 0.8 * ((i / side) % side) - 0.4 * side,
                              uniform(0.5, 4.0));
    d.orientation = so3_exp(Vec3<double>(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)));
    d.velocity = Vec3<double>(uniform(-5, 5), uniform(-5, 5), uniform(-5, 5));
    d.angular_velocity_world = Vec3<double>(uniform(-10, 10), uniform(-10, 10), uniform(-10, 10));
    d.material = {uniform(0, 1), uniform(0, 1)};
    out.mass_total += d.mass->mass();
    out.ids.push_back(w.add_body(d));
  }
  return out;
}

}  // namespace

namespace {

struct RandomRun {
  double E0 = 0, energy_tolerance = 0, worst_gain = -1e300;
  double worst_below = 0, depth_bound = 0;  // deepest lowest point at a step end, and its bound
  double lowest_final_centre = 1e300;      // the lowest centre at the end
  double final_depth = 0;                  // deepest contact at the end
  bool finite = true;
  int bodies = 0, steps = 0;
};

RandomRun random_run(std::uint64_t seed) {
  RandomRun r;
  r.bodies = stress::scaled(40, 12);
  r.steps = stress::scaled(300, 60);
  W w;
  const RandomScene scene = random_scene(w, seed, r.bodies);
  r.E0 = w.kinetic_energy() + w.potential_energy();
  r.energy_tolerance = scene.mass_total * 9.81 * 1e-6;
  // The fastest any point can move: |v| <= 5 sqrt(3) m/s at the start plus a fall of at most
  // 4 m, and |w| <= 10 sqrt(3) rad/s (the energy criterion keeps them below that) times the
  // largest bounding radius.
  double radius = 0;
  for (const BodyId id : scene.ids) radius = std::max(radius, bounding_radius(*w.shape(id)));
  r.depth_bound = (std::sqrt(75.0 + 2 * 9.81 * 4) + 10 * std::sqrt(3.0) * radius) * h;
  for (int i = 0; i < r.steps; ++i) {
    w.step(h);
    r.worst_gain = std::max(r.worst_gain, w.diagnostics().total_energy() - r.E0);
    for (const BodyId id : scene.ids) {
      const auto& st = w.state(id);
      const Vec3<double> down_body = st.orientation.transpose() * Vec3<double>(-Vec3<double>::UnitZ());
      const Vec3<double> lowest = st.orientation * support(*w.shape(id), down_body) + st.x_world;
      r.worst_below = std::max(r.worst_below, -lowest.z());
      r.finite = r.finite && st.all_finite();
    }
  }
  for (const BodyId id : scene.ids) r.lowest_final_centre = std::min(r.lowest_final_centre, w.state(id).x_world.z());
  r.final_depth = w.measure_max_penetration();
  summary("random scene seed " + std::to_string(seed) + ", " + std::to_string(r.bodies) + " bodies, " +
              std::to_string(r.steps) + " steps",
          "max energy gain = " + fmt(r.worst_gain) + " J (E0 = " + fmt(r.E0) + " J), deepest lowest point = " +
              fmt(r.worst_below) + " m, lowest final centre z = " + fmt(r.lowest_final_centre) +
              " m, final max penetration = " + fmt(r.final_depth) + " m",
          "gain <= " + fmt(r.energy_tolerance) + " J, depth <= (v_max + w_max r_max) h = " + fmt(r.depth_bound) +
              " m, final centres > 0, final penetration <= 0.01 m");
  return r;
}

// The three seeded runs, computed once for the two test cases below.
const std::vector<RandomRun>& random_runs() {
  static const std::vector<RandomRun> runs = {random_run(1), random_run(2), random_run(3)};
  return runs;
}

}  // namespace

TEST_CASE("randomised scenes from fixed seeds: finite, no energy gain, nobody below the ground", "[stress][random]") {
  // Criteria at every step, for every seed:
  //  - every state finite (a non-finite step would also throw NumericalError);
  //  - total energy (kinetic + potential) never above the initial energy by more than
  //    m_total |g| 1e-6 m. Why that tolerance: free flight under semi-implicit Euler loses
  //    m g^2 h^2 / 2 a step; impulses with e <= 1 and friction inside the Coulomb cone cannot
  //    add kinetic energy; the position projection only lifts a body out of the penetration
  //    the step itself created, whose potential energy the step had already released, down
  //    to the linear slop (2e-6 m). 1e-6 m of lift of the whole mass is that slop's order;
  //    an energy gain from the solver shows as centimetres (a body launched);
  //  - detection is discrete (exact times only for spheres on half-spaces), so a body may be
  //    found in the ground by as much as it moves in one step, (v_max + w_max r_max) h: no
  //    lowest point deeper than that at any step end; at the end every centre above ground.
  for (const RandomRun& r : random_runs()) {
    CHECK(r.finite);
    CHECK(r.worst_gain <= r.energy_tolerance);
    CHECK(r.worst_below <= r.depth_bound);
    CHECK(r.lowest_final_centre > 0);
  }
}

// After 5 s the deepest contact was 8.7 mm (seed 1), 24 mm (seed 2) and 26 mm (seed 3), all on
// capsules rolling at 2-5 m/s: the position pass anchored contacts on material surface points,
// which a rolling body turns away from the contact within the step, so it saw r (1 - cos(w h))
// of lift that was not there. Spheres and capsules are now anchored on their core (centre,
// axis; ContactConstraint::local_a): 0.69 mm, 1.8 mm and 2.4 mm. Criterion: <= 1 cm, the same as
// the mass-ratio test.
TEST_CASE("randomised scenes from fixed seeds: contacts resolved to 1 cm at the end", "[stress][random]") {
  for (const RandomRun& r : random_runs()) CHECK(r.final_depth <= 0.01);
}
