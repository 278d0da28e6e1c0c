// Large coordinates: one scene at the origin and 10 km from it, in float and in double. The
// reference is the double run at the origin; a run 10 km away is compared with it after
// subtracting the offset, so everything that differs is round-off of the large coordinates.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "scenes/scenes.hpp"
#include "stress_support.hpp"

using namespace rigid;
using rigid::stress::fmt;
using rigid::stress::summary;

namespace {

// 10 km from the origin along the diagonal, so all three coordinates are large (5.77 km each).
const Vec3<double> far_offset = Vec3<double>::Ones().normalized() * 1e4;
constexpr int steps = 120;  // 2 s at h = 1/60

struct Trajectory {
  std::vector<Vec3<double>> x;  // final centres, minus the offset
  std::vector<Mat3<double>> R;  // final orientations
};

// The ground z <= offset_z, and three bodies exercising the three kinds of motion: a unit
// cube dropped 0.5 m that lands and rests (contact, friction, sleeping), a sphere thrown at
// 2.3 m/s bouncing with e = 0.5, and a 0.2 x 0.4 x 0.6 m box spinning in free flight (no
// contact in the 2 s). Positions are formed in T from the offset and the local position.
template <Scalar T>
Trajectory run(const Vec3<double>& offset) {
  CollisionWorld<T> w;
  const Vec3<T> o = offset.cast<T>();
  BodyDesc<T> ground;
  ground.type = BodyType::fixed;
  ground.shape.emplace(HalfSpace<T>(Vec3<T>::UnitZ(), o.z()));
  ground.position = Vec3<T>(o.x(), o.y(), T(0));
  ground.material = {T(0.5), T(0.5)};
  // The plane z = offset_z, expressed with the body at (o_x, o_y, 0): normal.r <= offset.
  w.add_body(ground);
  const Material<T> m{T(0.5), T(0.5)};
  scenes::cube(w, T(1), T(1), Vec3<T>(o + Vec3<T>(T(0), T(0), T(1))), m);
  scenes::sphere(w, T(0.25), T(1), Vec3<T>(o + Vec3<T>(T(2), T(0), T(1))), m, Vec3<T>(T(1), T(0.5), T(2)));
  BodyDesc<T> spinner;
  spinner.shape.emplace(Box<T>(T(0.2), T(0.4), T(0.6)));
  spinner.mass = MassProperties<T>::solid_box(T(1), Vec3<T>(T(0.2), T(0.4), T(0.6)));
  spinner.position = o + Vec3<T>(T(-2), T(0), T(20));
  spinner.velocity = Vec3<T>(T(0), T(0), T(5));
  spinner.angular_velocity_world = Vec3<T>(T(1), T(5), T(0.5));
  w.add_body(spinner);
  for (int i = 0; i < steps; ++i) w.step(T(1) / T(60));
  Trajectory out;
  for (const BodyId id : w.body_ids()) {
    if (id.index == 0) continue;  // the ground
    out.x.push_back(w.state(id).x_world.template cast<double>() - offset);
    out.R.push_back(w.state(id).orientation.template cast<double>());
  }
  return out;
}

struct Errors {
  double position = 0;  // m, max over bodies
  double angle = 0;     // rad, max over bodies
};

Errors compare(const Trajectory& a, const Trajectory& b) {
  Errors e;
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    e.position = std::max(e.position, (a.x[k] - b.x[k]).norm());
    e.angle = std::max(e.angle, so3_angle_between(a.R[k], b.R[k]));
  }
  return e;
}

}  // namespace

TEST_CASE("large coordinates: the same scene 10 km from the origin in float and double", "[stress][large-coordinates]") {
  const Trajectory reference = run<double>(Vec3<double>::Zero());
  const Errors float_near = compare(run<float>(Vec3<double>::Zero()), reference);
  const Errors float_far = compare(run<float>(far_offset), reference);
  const Errors double_far = compare(run<double>(far_offset), reference);
  // The round-off estimate: every step rounds each coordinate of each position, |x| <= X =
  // 1e4 m + the scene's 20 m, to within half an ulp, eps X / 2; over n steps the position can
  // be off by n eps X / 2 per coordinate if every rounding goes the same way, sqrt(3) times
  // that in norm. The contact geometry sees the same rounded positions and feeds errors of
  // that size back through the penetration correction, so the bound is taken twice:
  //   |error| <= sqrt(3) n eps_T X.
  // Asserted both ways: below that bound in each scalar, and the float error at 10 km above
  // the float error at the origin (the loss of accuracy is real, and it is the coordinates').
  const auto bound = [](double eps) { return std::sqrt(3.0) * steps * eps * (1e4 + 20); };
  const double bound_f = bound(std::numeric_limits<float>::epsilon());
  const double bound_d = bound(std::numeric_limits<double>::epsilon());
  summary("large coordinates float at the origin", "position error " + fmt(float_near.position) + " m, angle " +
          fmt(float_near.angle) + " rad", "for comparison");
  summary("large coordinates float at 10 km", "position error " + fmt(float_far.position) + " m, angle " +
          fmt(float_far.angle) + " rad (eps X = " + fmt(std::numeric_limits<float>::epsilon() * 1e4) + " m)",
          "<= sqrt(3) n eps X = " + fmt(bound_f) + " m, > error at the origin");
  summary("large coordinates double at 10 km", "position error " + fmt(double_far.position) + " m, angle " +
          fmt(double_far.angle) + " rad (eps X = " + fmt(std::numeric_limits<double>::epsilon() * 1e4) + " m)",
          "<= sqrt(3) n eps X = " + fmt(bound_d) + " m");
  CHECK(float_far.position <= bound_f);
  CHECK(double_far.position <= bound_d);
  CHECK(float_far.position > float_near.position);
}
