// Compound bodies in the world: a table of five boxes stands on the ground without drift, and
// two cubes side by side behave like the 2x1x1 box they make.
#include <catch2/catch.hpp>

#include <cmath>

#include "rigid/collision/compound.hpp"
#include "rigid/world/collision_world.hpp"

using namespace rigid;
using T = double;

namespace {

CompoundChild<T> box_at(const Vec3<T>& sides, const Vec3<T>& centre) {
  return CompoundChild<T>{Box<T>(sides), Pose<T>{centre, Mat3<T>::Identity()}, ""};
}

// A table 1.0 x 0.6 m, 0.76 m tall: a 4 cm top on four 4 x 4 cm legs 0.72 m long, legs 2 cm
// in from the edges. In this frame the floor is z = 0.
Compound<T> table() {
  std::vector<CompoundChild<T>> parts{box_at({1.0, 0.6, 0.04}, {0, 0, 0.74})};
  for (const T sx : {-1.0, 1.0})
    for (const T sy : {-1.0, 1.0}) parts.push_back(box_at({0.04, 0.04, 0.72}, {sx * 0.46, sy * 0.26, 0.36}));
  return make_compound(std::move(parts));
}

// The angle between the body's z axis and the world's (rad).
T tilt(const Mat3<T>& R_wb) { return std::acos(std::clamp(R_wb(2, 2), T(-1), T(1))); }

}  // namespace

TEST_CASE("a table of five boxes dropped 3 mm stands on the ground without drift") {
  // Default settings, h = 1/240. After 1 s of settling, over the next 5 s the centre of mass
  // moves less than 1e-4 m and the body tilts by less than 1e-4 rad (the issue's "stands without
  // drift"); it rests with its legs on the floor: the com at its height in the table's frame,
  // to within 1 mm (the solver's allowed penetration is well below that).
  for (const bool sleeping : {true, false}) {
    WorldSettings<T> settings;
    settings.sleeping = sleeping;
    CollisionWorld<T> w(settings);
    w.add_body(fixed_body(HalfSpace<T>{}));
    const Compound<T> t = table();
    const ShapeMassProperties<T> props = mass_properties(Shape<T>(t), Density<T>{600.0});
    const BodyId id = w.add_body(dynamic_body(t, Density<T>{600.0}).at(props.centre_of_mass + Vec3<T>(0, 0, 0.003)));
    const T h = 1.0 / 240;
    for (int i = 0; i < 240; ++i) w.step(h);
    const Pose<T> settled = w.pose(id);
    for (int i = 0; i < 5 * 240; ++i) w.step(h);
    const Pose<T> end = w.pose(id);
    INFO("sleeping " << sleeping << ": drift " << (end.position - settled.position).norm() << " m, tilt "
                     << tilt(end.rotation) << " rad, com height " << end.position.z() << " (expected "
                     << props.centre_of_mass.z() << ")");
    CHECK((end.position - settled.position).norm() < 1e-4);
    CHECK(tilt(end.rotation) < 1e-4);
    CHECK(std::abs(tilt(end.rotation) - tilt(settled.rotation)) < 1e-4);
    CHECK(std::abs(end.position.z() - props.centre_of_mass.z()) < 1e-3);
  }
}

TEST_CASE("two cubes side by side fall and rest like the 2x1x1 box they make") {
  // Same mass and inertia (collision_compound checks that exactly), same drop: 0.2 m onto the
  // ground, tilted 0.1 rad about y so that an edge lands first. The compound's contacts come
  // from two children (and are keyed per child), the box's from one; the solids are the same
  // but the point sets are not (6 points on the ground against 4), so friction is shared out
  // differently: the heights agree to 1e-4 m throughout (measured 8.8e-10 m), the
  // horizontal slide after the edge strikes to 3 mm (measured 1.7 mm), and both come to rest
  // flat at z = 0.5 within 1 mm.
  const Mat3<T> R = so3_exp<T>(Vec3<T>(0, 0.1, 0));
  const Compound<T> cubes = make_compound<T>({box_at({1, 1, 1}, {-0.5, 0, 0}), box_at({1, 1, 1}, {0.5, 0, 0})});
  CollisionWorld<T> wc, wb;
  for (CollisionWorld<T>* w : {&wc, &wb}) w->add_body(fixed_body(HalfSpace<T>{}));
  const T z0 = 0.2 + 0.5 * std::cos(0.1) + 1.0 * std::sin(0.1);  // lowest corner 0.2 m up
  const BodyId c = wc.add_body(dynamic_body(cubes, TotalMass<T>{2.0}).at({0, 0, z0}).oriented(R));
  const BodyId b = wb.add_body(dynamic_body(Box<T>(2, 1, 1), TotalMass<T>{2.0}).at({0, 0, z0}).oriented(R));
  T worst = 0, worst_z = 0;
  for (int i = 0; i < 3 * 240; ++i) {
    wc.step(1.0 / 240);
    wb.step(1.0 / 240);
    worst = std::max(worst, (wc.pose(c).position - wb.pose(b).position).norm());
    worst_z = std::max(worst_z, std::abs(wc.pose(c).position.z() - wb.pose(b).position.z()));
  }
  INFO("largest distance between the two centres of mass: " << worst << " m, in height " << worst_z << " m");
  CHECK(worst_z < 1e-4);
  CHECK(worst < 3e-3);
  CHECK(std::abs(wc.pose(c).position.z() - 0.5) < 1e-3);
  CHECK(std::abs(wb.pose(b).position.z() - 0.5) < 1e-3);
  CHECK(tilt(wc.pose(c).rotation) < 1e-3);
}

TEST_CASE("a compound body takes its mass from its children and its frame at their centre of mass") {
  // An off-centre compound (one cube at x = 3): the body's mass is the cube's, its frame sits at
  // the cube's centre (the shape is recentred), so the child ends up at the body origin.
  CollisionWorld<T> w;
  const Compound<T> one = make_compound<T>({box_at({1, 1, 1}, {3, 0, 0})});
  const BodyId id = w.add_body(dynamic_body(one, Density<T>{1000.0}).at({0, 0, 5}));
  CHECK(w.mass_properties(id).mass() == Approx(1000.0).epsilon(1e-15));  // 1 m^3 at 1000 kg/m^3
  const auto& s = std::get<Compound<T>>(*w.shape(id));
  CHECK(s.data->children[0].pose.position.norm() == 0);
}
