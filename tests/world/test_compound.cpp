// Compound bodies in the world: a table of five boxes stands on the ground without drift, two
// cubes side by side behave like the 2x1x1 box they make, and Bullet's V-HACD duck comes to rest
// like its single hull.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <string>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/collision/compound.hpp"
#include "rigid/io/obj_reader.hpp"
#include "rigid/world/collision_world.hpp"
#include "l_prism.hpp"

using namespace rigid;
using T = double;

namespace {

CompoundChild<T> box_at(const Vec3<T>& sides, const Vec3<T>& centre) {
  return CompoundChild<T>{Box<T>(sides), Pose<T>{centre, Mat3<T>::Identity()}, ""};
}

// Bullet's V-HACD duck (5 hull pieces) and the convex hull of the original duck mesh (data/README.md).
Compound<T> duck_pieces() {
  return compound_from_pieces(io::read_obj_pieces<T>(std::string(RIGID_MESH_DATA_DIR) + "/duck_vhacd.obj"));
}
Shape<T> duck_hull() {
  const TriangleMesh<T> m = io::read_obj<T>(std::string(RIGID_MESH_DATA_DIR) + "/duck_hull.obj");
  return ConvexHull<T>(std::make_shared<const ConvexHullData<T>>(ConvexHullData<T>{m.vertices, m.triangles}));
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
    // Standing on four legs: each leg's four bottom corners on the ground, keyed by leg and corner,
    // so no two of the table's contacts share a key (the persistent manifold matches by it).
    std::set<std::uint32_t> keys;
    for (const Contact<T>& c : w.contacts()) keys.insert(c.feature);
    if (!sleeping) {
      CHECK(w.contacts().size() == 16);
      CHECK(keys.size() == w.contacts().size());
      CHECK(keys.count(0) == 0);
    }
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

TEST_CASE("the V-HACD duck comes to rest on the ground like its single hull") {
  // Both ducks (y up in the file, turned to z up) dropped with the lowest point 5 cm above the
  // ground, 0.05 rad off upright about x. After 4 s at h = 1/240 both are at rest (below 1e-3 m/s
  // and 1e-2 rad/s, or asleep; measured 0 for both: asleep) and upright alike, their up axes
  // within 0.01 rad of each other (measured 9.4e-4 rad), each with its lowest point on the ground
  // to 1 mm. (Their centres of mass differ, 0.594 against 0.633 m up: the hull encloses 21 %
  // more volume than the decomposition, over the duck's concave neck and tail.)
  const Mat3<T> R = so3_exp<T>(Vec3<T>(std::numbers::pi / 2 + 0.05, 0, 0));
  struct Rest {
    Pose<T> pose;
    T speed, spin, lowest;
  };
  auto drop = [&](const Shape<T>& shape) {
    CollisionWorld<T> w;
    w.add_body(fixed_body(HalfSpace<T>{}));
    BodyDesc<T> d = dynamic_body(shape, Density<T>{100.0});
    const Vec3<T> low = R * support(*d.shape, Vec3<T>(-(R.transpose() * Vec3<T>::UnitZ())));
    const BodyId id = w.add_body(d.at({0, 0, 0.05 - low.z()}).oriented(R));
    for (int i = 0; i < 4 * 240; ++i) w.step(1.0 / 240);
    const Pose<T> p = w.pose(id);
    const T lowest = p.to_world(support(*w.shape(id), Vec3<T>(-(p.rotation.transpose() * Vec3<T>::UnitZ())))).z();
    return Rest{p, w.velocity(id).norm(), w.angular_velocity(id).norm(), lowest};
  };
  const Rest pieces = drop(duck_pieces()), hull = drop(duck_hull());
  const T up_angle = std::acos(std::clamp(pieces.pose.rotation.col(1).dot(hull.pose.rotation.col(1)), T(-1), T(1)));
  INFO("pieces: com z " << pieces.pose.position.z() << ", speed " << pieces.speed << ", spin " << pieces.spin
                        << "; hull: com z " << hull.pose.position.z() << ", speed " << hull.speed << ", spin "
                        << hull.spin << "; up axes " << up_angle << " rad apart; lowest points " << pieces.lowest
                        << ", " << hull.lowest << " m");
  CHECK(pieces.speed < 1e-3);
  CHECK(pieces.spin < 1e-2);
  CHECK(hull.speed < 1e-3);
  CHECK(hull.spin < 1e-2);
  CHECK(up_angle < 0.01);
  CHECK(std::abs(pieces.lowest) < 1e-3);
  CHECK(std::abs(hull.lowest) < 1e-3);
}

TEST_CASE("a fast compound with a non-convex mesh child meets a thin fixed plate at its exact time") {
  // The L-shaped prism (l_prism.hpp, lowest face z = -0.5 in its frame) as the one child of a
  // compound, falling at 50 m/s onto a fixed plate 1 cm thick whose top is 0.5 m below its lowest
  // face: one step of 1/60 s carries it 0.83 m, past the plate. A mesh child has no separating
  // distance from FCL's triangles while apart, so its impact is found by sampling, as a mesh
  // body's: it lands at its exact time and never passes the plate. Resting on it afterwards a
  // mesh pair has no speculative contact, so between steps it sinks at most g h^2 = 2.7 mm
  // before its contact lifts it.
  CollisionWorld<T> w;
  w.add_body(BodyDesc<T>{.type = BodyType::fixed,
                         .shape = Shape<T>{Box<T>(4.0, 4.0, 0.01)},
                         .material = {T(0), T(0)},
                         .position = Vec3<T>(0, 0, -0.005)});
  const Compound<T> l = make_compound<T>({CompoundChild<T>{Mesh<T>(testing::l_prism<T>()), Pose<T>{}, "l"}});
  const BodyId body = w.add_body(BodyDesc<T>{.shape = Shape<T>{l},
                                             .mass = MassProperties<T>::from_principal(1.0, Vec3<T>(1, 1, 1)),
                                             .material = {T(0), T(0)},
                                             .position = Vec3<T>(0, 0, 1.0),
                                             .velocity = Vec3<T>(0, 0, -50)});
  std::optional<Impact<T>> impact;
  T lowest = 1.0;
  for (int i = 0; i < 6; ++i) {
    w.step(1.0 / 60);
    for (const auto& im : w.impacts())
      if (!impact && im.body == body) impact = im;
    lowest = std::min(lowest, w.state(body).x_world.z() - 0.5);
  }
  REQUIRE(impact);
  // Falling from 50 m/s through 0.5 m, gravity speeding it: 0.5 = 50 t + g t^2 / 2, so
  // t = (sqrt(50^2 + 2 g 0.5) - 50) / g = 9.9902 ms; the sampled impact is bisected to 1e-9 of
  // the step.
  const T g = 9.81;
  CHECK(impact->time == Approx((std::sqrt(2500.0 + 2 * g * 0.5) - 50.0) / g).margin(1e-6));
  CHECK(lowest > -g / 3600.0);
}
