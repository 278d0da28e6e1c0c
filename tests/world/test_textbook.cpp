// Textbook mechanics with the world's defaults: rolling cylinders, momentum in free-space
// collisions, free flight and bounces, each against its closed form.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/collision/convex_hull.hpp"
#include "rigid/integrate/torque_free_solution.hpp"
#include "rigid/mesh/primitives/tessellation.hpp"
#include "rigid/mesh/principal_body.hpp"
#include "run_size.hpp"
#include "scenes/scenes.hpp"

using namespace rigid;

namespace {

constexpr double g = 9.81;

// A solid cylinder (r = 0.1 m, length 0.3 m, 1 kg) lying with its axis along world y on a
// fixed plane through the origin tilted by `angle` about y (normal (sin a, 0, cos a)),
// friction mu = 0.6 on both, restitution e. Returns the world and the cylinder's id.
struct RollingCylinder {
  CollisionWorld<double> world;
  BodyId cylinder{};
  Vec3<double> normal, downhill;
};

void add_rolling_cylinder(RollingCylinder& scene, double angle, double e, double radius = 0.1, double length = 0.3,
                          const Vec3<double>& v0 = Vec3<double>::Zero(), double spin0 = 0) {
  const double s = std::sin(angle), c = std::cos(angle);
  scene.normal = Vec3<double>(s, 0, c);
  scene.downhill = Vec3<double>(c, 0, -s);
  BodyDesc<double> ground;
  ground.type = BodyType::fixed;
  ground.shape.emplace(HalfSpace<double>{scene.normal, 0});
  ground.material = {e, 0.6};
  scene.world.add_body(ground);
  Mat3<double> tilt, lie;
  tilt << c, 0, s, 0, 1, 0, -s, 0, c;  // about y by the angle
  lie << 1, 0, 0, 0, 0, -1, 0, 1, 0;   // body z (the axis) to world -y
  BodyDesc<double> d;
  d.shape.emplace(Cylinder<double>{radius, length});
  d.mass = MassProperties<double>::solid_cylinder(1.0, radius, length);
  d.material = {e, 0.6};
  d.orientation = tilt * lie;
  d.position = radius * scene.normal;
  d.velocity = v0;
  d.angular_velocity_world = Vec3<double>(0, spin0, 0);
  scene.cylinder = scene.world.add_body(d);
}

struct Roll {
  double acceleration = 0;  // mean, from the downhill velocity at the end
  double max_hop = 0;       // largest lift of the axis above rolling height
  double speed = 0;         // downhill speed at the end
};

Roll roll(double angle, double e, double h, double seconds, const Vec3<double>& v0 = Vec3<double>::Zero(),
          double spin0 = 0, double radius = 0.1, double length = 0.3) {
  RollingCylinder scene;
  add_rolling_cylinder(scene, angle, e, radius, length, v0, spin0);
  Roll out;
  const int steps = int(std::lround(seconds / h));
  for (int i = 0; i < steps; ++i) {
    scene.world.step(h);
    out.max_hop = std::max(out.max_hop, scene.normal.dot(scene.world.state(scene.cylinder).x_world) - radius);
  }
  out.speed = scene.downhill.dot(scene.world.velocity(scene.cylinder));
  out.acceleration = (out.speed - scene.downhill.dot(v0)) / double(scene.world.time());
  return out;
}

}  // namespace

TEST_CASE("a solid cylinder rolls down a 20 degree incline at 2/3 g sin(theta), without hopping", "[world][rolling]") {
  // Rolling without slip (mu = 0.6 > tan(theta) / 3 = 0.12): a = g sin(theta) / (1 + I / (m r^2))
  // with I = m r^2 / 2, so a = 2/3 g sin(theta) = 2.2368 m/s^2 (any mechanics text, e.g.
  // Kleppner and Kolenkow §7.7). Targets: 0.5 % at h = 1/240, 2 % at 1/60, lift below 0.1 mm.
  const double angle = 20 * std::numbers::pi / 180;
  const double exact = 2.0 / 3.0 * g * std::sin(angle);
  for (const double e : {0.0, 0.01}) {
    for (const auto& [h, tolerance] : {std::pair{1.0 / 240, 0.005}, std::pair{1.0 / 60, 0.02}}) {
      const Roll r = roll(angle, e, h, 2.0);
      INFO("e = " << e << ", h = 1/" << 1 / h << ": acceleration " << r.acceleration << ", hop " << r.max_hop);
      CHECK(r.acceleration == Approx(exact).epsilon(tolerance));
      CHECK(r.max_hop < 1e-4);
    }
  }
}

TEST_CASE("a cylinder and a coin rolling on flat ground keep their speed", "[world][rolling]") {
  // No rolling resistance: v = w r stays 2 m/s. Targets: 99.5 % over 2 s at 1/240, 98 % at 1/60.
  // The coin (r = 0.05 m, 1 cm thick) rolls on its rim with its axis horizontal.
  for (const auto& [radius, length] : {std::pair{0.1, 0.3}, std::pair{0.05, 0.01}}) {
    for (const double e : {0.0, 0.01}) {
      for (const auto& [h, keep] : {std::pair{1.0 / 240, 0.995}, std::pair{1.0 / 60, 0.98}}) {
        const Roll r = roll(0.0, e, h, 2.0, Vec3<double>(2, 0, 0), 2 / radius, radius, length);
        INFO("r = " << radius << ", e = " << e << ", h = 1/" << 1 / h << ": speed " << r.speed << ", hop " << r.max_hop);
        CHECK(r.speed >= keep * 2.0);
        CHECK(r.speed <= 2.0 * (1 + 1e-9));
        CHECK(r.max_hop < 1e-4);
      }
    }
  }
}

TEST_CASE("a cap's rim anchor lies on the rim, where the cap's support point along the normal is", "[world][rolling]") {
  // ContactConstraint::surface_a with rim_a: the rim circle's extreme point along -n, which is
  // the cap's centre minus r times n projected onto the cap's plane, normalised.
  ContactConstraint<double> c;
  c.n = Vec3<double>(0.3, -0.2, 0.9).normalized();
  c.local_a = Vec3<double>(0, 0, -0.15);
  c.round_a = 0.1;
  c.rim_a = true;
  const Mat3<double> R = so3_exp<double>(Vec3<double>(0.4, -0.1, 0.2));
  const Vec3<double> x(1, 2, 3);
  const Vec3<double> p = c.surface_a(x, R);
  // Brute force: the lowest of 100 000 points of the rim along n.
  double best = 1e300;
  Vec3<double> arg = Vec3<double>::Zero();
  for (int i = 0; i < 100000; ++i) {
    const double a = 2 * std::numbers::pi * i / 100000;
    const Vec3<double> q = x + R * Vec3<double>(0.1 * std::cos(a), 0.1 * std::sin(a), -0.15);
    if (c.n.dot(q) < best) best = c.n.dot(q), arg = q;
  }
  CHECK(c.n.dot(p) == Approx(best).epsilon(1e-12));
  CHECK((p - arg).norm() < 1e-5);  // the sampling's resolution, 2 pi r / 1e5 = 6e-6 m
  CHECK(((R.transpose() * (p - x)).head<2>().norm()) == Approx(0.1).epsilon(1e-14));
}

TEST_CASE("two bodies colliding in free space conserve momentum and angular momentum, and energy never grows",
          "[world][collision][momentum]") {
  // A sphere hits a cube off-centre (so the cube spins and the sphere slides on its face), no
  // gravity and nothing else in the world: total p and J = sum x x p + L about any fixed point
  // are constants of the motion. Bound: 1e-9 relative (the correction of penetration, which
  // moved bodies apart while their velocities differed, changed J by 5e-4). Kinetic energy:
  // impulses with e <= 1 and friction inside the cone only take it away.
  for (const double h : {1.0 / 240, 1.0 / 60}) {
    for (const double e : {0.0, 0.5, 1.0}) {
      for (const double mu : {0.0, 0.5}) {
        WorldSettings<double> s;
        s.gravity.setZero();
        CollisionWorld<double> w(s);
        const BodyId cube = scenes::cube(w, 1.0, 2.0, Vec3<double>(0, 0, 0), Material<double>{e, mu});
        const BodyId ball =
            scenes::sphere(w, 0.2, 0.5, Vec3<double>(-2, 0.3, 0.25), Material<double>{e, mu}, Vec3<double>(5, 0, 0.3));
        const Vec3<double> pivot(3, -7, 2);
        auto momenta = [&](const Vec3<double>& about) {
          Vec3<double> P = Vec3<double>::Zero(), J = Vec3<double>::Zero();
          for (const BodyId b : {cube, ball}) {
            const auto& st = w.state(b);
            P += st.p_world;
            J += (st.x_world - about).cross(st.p_world) + st.L_world;
          }
          return std::pair{P, J};
        };
        const auto [P0, J0] = momenta(Vec3<double>::Zero());
        const Vec3<double> Jp0 = momenta(pivot).second;
        const double E0 = w.kinetic_energy();
        double worst_J = 0, worst_Jp = 0, worst_P = 0, highest_E = E0;
        bool hit = false;
        for (int i = 0; i < int(std::lround(1.0 / h)); ++i) {
          w.step(h);
          hit = hit || !w.constraints().empty();
          const auto [P, J] = momenta(Vec3<double>::Zero());
          worst_P = std::max(worst_P, (P - P0).norm() / P0.norm());
          worst_J = std::max(worst_J, (J - J0).norm() / J0.norm());
          worst_Jp = std::max(worst_Jp, (momenta(pivot).second - Jp0).norm() / Jp0.norm());
          highest_E = std::max(highest_E, w.kinetic_energy());
        }
        INFO("h = 1/" << 1 / h << ", e = " << e << ", mu = " << mu << ": |dJ|/|J| " << worst_J << ", about (3, -7, 2) "
                      << worst_Jp << ", |dP|/|P| " << worst_P << ", energy " << (highest_E - E0) / E0 << " of E0");
        REQUIRE(hit);
        CHECK(worst_P <= 1e-12);
        CHECK(worst_J <= 1e-9);
        CHECK(worst_Jp <= 1e-9);
        CHECK(highest_E <= E0 * (1 + 1e-12));
      }
    }
  }
}

TEST_CASE("default world: free flight under gravity follows the parabola to round-off", "[world][defaults]") {
  // x(t) = x0 + v0 t + g t^2 / 2 exactly; the default free-flight integrator moves a body along
  // it for any step. 1e-12 relative to the distance flown, over 5 s at 1/60 (300 steps).
  for (const double h : {1.0 / 60, 1.0 / 240}) {
    CollisionWorld<double> w;
    const Vec3<double> x0(0, 0, 100), v0(3, -1, 20);
    const BodyId box = scenes::cube(w, 0.5, 1.0, x0, Material<double>{});
    w.set_velocity(box, v0, Vec3<double>(0.3, 2.0, -1.0));
    const int steps = int(std::lround(5.0 / h));
    double worst = 0;
    for (int i = 0; i < steps; ++i) {
      w.step(h);
      const double t = double(w.time());
      const Vec3<double> exact = x0 + v0 * t + 0.5 * Vec3<double>(0, 0, -g) * t * t;
      worst = std::max(worst, (w.state(box).x_world - exact).norm() / (exact - x0).norm());
    }
    INFO("h = 1/" << 1 / h << ": largest relative error " << worst);
    CHECK(worst <= 1e-12);
  }
}

TEST_CASE("default world: a free asymmetric body turns along the exact torque-free motion", "[world][defaults]") {
  // The closed-form solution (Jacobi elliptic functions) from the same initial state: the
  // default integrator follows it to round-off, so the rotation is exact (better than second
  // order) and the energy error stays at round-off. Bound 1e-10 after 10 s at 1/60.
  WorldSettings<double> s;
  s.gravity.setZero();
  World<double> w(s);
  BodyDesc<double> d;
  d.mass = MassProperties<double>::solid_box(2.0, Vec3<double>(1, 2, 3));
  d.angular_velocity_world = Vec3<double>(0.01, 3, 0.02);
  const BodyId body = w.add_body(d);
  const auto& m = w.mass_properties(body);
  const Vec3<double> L0 = w.state(body).L_world;
  const double E0 = w.kinetic_energy();
  for (int i = 0; i < 600; ++i) w.step(1.0 / 60);
  // solid_box's body axes are principal; R0 = E, so the body-frame L is L0 and R(t) = flow.
  const TorqueFreeFlow<double> exact = torque_free_flow<double>(m.I_body().diagonal(), L0, double(w.time()));
  const Mat3<double> R_exact = exact.rotation;
  CHECK((w.state(body).orientation - R_exact).norm() < 1e-10);
  CHECK(w.kinetic_energy() == Approx(E0).epsilon(1e-12));
  CHECK((w.state(body).L_world - L0).norm() == 0.0);
}

TEST_CASE("default world: a ball dropped from 1 m with e = 0.8 reaches its apexes e^(2k) H", "[world][defaults][bounce]") {
  // Apex k after the k-th impact at e^(2k) H (impact speed sqrt(2 g H), leaving at e times it).
  // Target: four apexes within 1e-6 of that at 1/60 and 1/240 with no setting touched.
  for (const double h : {1.0 / 60, 1.0 / 240}) {
    CollisionWorld<double> w;
    const double H = 1.0, e = 0.8, r = 0.1;
    const BodyId ball = scenes::bounce(w, r, H, e);
    std::vector<double> apexes;
    double prev_vz = 0, prev_z = H;
    bool rising = false;
    for (int i = 0; i < int(10 / h) && apexes.size() < 4; ++i) {
      w.step(h);
      const double vz = w.velocity(ball).z(), z = w.state(ball).x_world.z() - r;
      if (!rising && vz > 0 && prev_vz <= 0) rising = true;
      else if (rising && vz <= 0) {
        rising = false;
        apexes.push_back(prev_z + prev_vz * prev_vz / (2 * g));  // the arc through the last rising state
      }
      prev_vz = vz, prev_z = z;
    }
    REQUIRE(apexes.size() == 4);
    for (std::size_t k = 0; k < 4; ++k) {
      INFO("h = 1/" << 1 / h << ", apex " << k + 1 << ": " << apexes[k]);
      CHECK(std::abs(apexes[k] - std::pow(e, 2.0 * double(k + 1)) * H) <= 1e-6);
    }
  }
}

TEST_CASE("a restitution of 0.01 and one of 0 rest alike: slow pairs get speculative contacts either way",
          "[world][speculative]") {
  // Resting and slow contacts are plastic for every pair (no approach beats the restitution
  // threshold, 0.1 m/s), so an elastic pair gets the plastic pair's speculative contacts and
  // the two runs are the same to the bit. Dropped 5 mm (0.31 m/s at impact, above the
  // threshold), the elastic box bounces at 3 mm/s and then rests like the plastic one: both
  // within the solver's slop (2e-6 m) of the resting height.
  for (const double drop : {0.0, 0.005}) {
    std::vector<Vec3<double>> positions;
    std::vector<std::size_t> counts;
    for (const double e : {0.0, 0.01}) {
      WorldSettings<double> s;
      s.sleeping = false;
      CollisionWorld<double> w(s);
      BodyDesc<double> base;
      base.type = BodyType::fixed;
      base.shape.emplace(Box<double>{2, 2, 1});
      base.position = Vec3<double>(0, 0, -0.5);
      base.material = {e, 0.5};
      w.add_body(base);
      const BodyId box = scenes::cube(w, 0.5, 1.0, Vec3<double>(0.1, -0.2, 0.25 + drop), Material<double>{e, 0.5});
      for (int i = 0; i < 480; ++i) w.step(1.0 / 240);
      positions.push_back(w.state(box).x_world);
      counts.push_back(w.diagnostics().contact_count);
    }
    INFO("dropped " << drop << " m: heights " << positions[0].z() << " and " << positions[1].z());
    CHECK(counts[0] == 4);
    CHECK(counts[1] == 4);
    for (const auto& x : positions) CHECK(std::abs(x.z() - 0.25) <= 2e-6 + 1e-12);
    if (drop == 0.0) CHECK(positions[0] == positions[1]);
  }
}

TEST_CASE("contact_count includes the speculative contacts that hold a body", "[world][diagnostics]") {
  // A plastic sphere falling at 2 m/s onto a fixed box is stopped at the surface by its
  // speculative contact in the step it would have passed into it: in that step no surface
  // touches, yet one contact holds the sphere.
  CollisionWorld<double> w;
  BodyDesc<double> base;
  base.type = BodyType::fixed;
  base.shape.emplace(Box<double>{2, 2, 1});
  base.position = Vec3<double>(0, 0, -0.5);
  w.add_body(base);
  const BodyId ball = scenes::sphere(w, 0.1, 1.0, Vec3<double>(0, 0, 0.13), Material<double>{0, 0.5},
                                     Vec3<double>(0, 0, -2));
  bool held_apart = false;
  for (int i = 0; i < 30; ++i) {
    w.step(1.0 / 240);
    const auto& d = w.diagnostics();
    CHECK(d.contact_count >= d.touching_contacts);
    CHECK(d.contact_count <= d.touching_contacts + d.speculative_contacts);
    if (d.touching_contacts == 0 && d.contact_count == 1) held_apart = true;
  }
  CHECK(held_apart);
  CHECK(w.state(ball).x_world.z() == Approx(0.1).margin(1e-5));
}

TEST_CASE("a torus mesh dropped at 12 headings comes to rest and sleeps, as its convex hull does", "[world][mesh]") {
  // R = 0.25 m, r = 0.1 m, 1 000 triangles, tilted 50 degrees about x and 70 about z, turned
  // to 12 headings about z (30 degrees apart), dropped 0.35 m. Before, 8 of the 12 fell into a
  // 4-step cycle on the ground (lifted by the solve, struck again by an exact impact time) and
  // never slept. Now every one sleeps within 5 s, and lands no deeper than 1 mm (its hull the
  // same); the unoptimised build drops 3 of the 12.
  const auto body = make_principal_body(tessellate::torus(0.25, 0.1, 50, 10));
  const Shape<double> mesh{Mesh<double>(body.mesh)};
  const Shape<double> hull{make_convex_hull(body.mesh.vertices)};
  const int headings = testing::scaled(12, 3);
  for (const Shape<double>* shape : {&mesh, &hull}) {
    for (int k = 0; k < headings; ++k) {
      CollisionWorld<double> w;
      scenes::ground(w);
      BodyDesc<double> d;
      d.shape = *shape;
      d.mass = body.mass_properties;
      d.material = {0, 0.5};
      d.orientation = (Eigen::AngleAxisd(k * std::numbers::pi / 6, Vec3<double>::UnitZ()) *
                       Eigen::AngleAxisd(50 * std::numbers::pi / 180, Vec3<double>::UnitX()) *
                       Eigen::AngleAxisd(70 * std::numbers::pi / 180, Vec3<double>::UnitZ()))
                          .toRotationMatrix();
      d.position = Vec3<double>(0, 0, 0.45);
      const BodyId id = w.add_body(d);
      double deepest = 0;
      for (int i = 0; i < 5 * 240 && !w.sleeping(id); ++i) {
        w.step(1.0 / 240);
        deepest = std::max(deepest, w.diagnostics().max_penetration);
      }
      INFO((shape == &mesh ? "mesh" : "hull") << ", heading " << 30 * k << " deg: deepest " << deepest);
      CHECK(w.sleeping(id));
      CHECK(deepest < 1e-3);
    }
  }
}
