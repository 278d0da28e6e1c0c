// The debug-draw hook, shape meshes, recordings and the glTF writer (issue 9), in one test
// program: one world instantiation (CollisionWorld<double>) keeps the compile time down.
#include <catch2/catch.hpp>

#include <array>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <unistd.h>
#include <vector>

#include <tiny_gltf.h>

#include "worlds.hpp"  // first: the suite's shared World instances
#include "rigid/debug/draw_world.hpp"
#include "rigid/debug/shape_mesh.hpp"
#include "rigid/io/gltf_writer.hpp"
#include "rigid/io/recording.hpp"
#include "rigid/mesh/validation.hpp"
#include "scenes/scenes.hpp"

using namespace rigid;
using World3 = CollisionWorld<double>;

namespace {

// A drawer that keeps everything it is handed.
struct RecordingDrawer {
  struct Body {
    BodyId id;
    BodyType type;
    bool has_shape;
    ShapeKind kind;
    Pose<double> pose;
  };
  std::vector<Body> bodies;
  std::vector<Contact<double>> contacts;
  std::vector<DrawnVelocity<double>> velocities;
  void draw_body(const DrawnBody<double>& b) {
    bodies.push_back({b.id, b.type, b.shape != nullptr, b.shape ? kind(*b.shape) : ShapeKind::mesh, b.pose});
  }
  void draw_contact(const Contact<double>& c) { contacts.push_back(c); }
  void draw_velocity(const DrawnVelocity<double>& v) { velocities.push_back(v); }
};
static_assert(DebugDrawer<RecordingDrawer, double>);
static_assert(!DebugDrawer<int, double>);

// Draws contacts only; the other two calls go to the empty defaults.
struct ContactCounter : NullDebugDrawer<double> {
  int contacts = 0;
  void draw_contact(const Contact<double>&) { ++contacts; }
};
static_assert(DebugDrawer<ContactCounter, double>);

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("rigid_test_" + std::to_string(::getpid()) + "_" + name);
}

// The floats an accessor holds, N per element, following its view's stride.
template <int N>
std::vector<std::array<float, N>> read_floats(const tinygltf::Model& model, int accessor) {
  const auto& a = model.accessors.at(std::size_t(accessor));
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const auto& view = model.bufferViews.at(std::size_t(a.bufferView));
  const auto& data = model.buffers.at(std::size_t(view.buffer)).data;
  const std::size_t stride = view.byteStride ? view.byteStride : N * sizeof(float);
  std::vector<std::array<float, N>> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i) {
    const std::size_t at = view.byteOffset + a.byteOffset + i * stride;
    REQUIRE(at + N * sizeof(float) <= data.size());
    std::memcpy(out[i].data(), data.data() + at, N * sizeof(float));
  }
  return out;
}

// float round-off of a stored value (glTF keeps float): half an ulp, with room for one more
// rounding in the quaternion -> matrix products below.
double float_tolerance(double magnitude) { return 4 * double(FLT_EPSILON) * std::max(1.0, std::abs(magnitude)); }

Mat3<double> matrix_of(const std::array<float, 4>& xyzw) {
  return Quat<double>(double(xyzw[3]), double(xyzw[0]), double(xyzw[1]), double(xyzw[2])).toRotationMatrix();
}

// Writes the recording as a .glb in the temporary directory and reads it back with TinyGLTF
// (an independent reader); the file is removed, the loader's error text must be empty.
tinygltf::Model write_and_read_back(const io::Recording& rec, const std::string& name) {
  const auto path = temp_file(name);
  io::write_glb(rec, path);
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string()));
  std::filesystem::remove(path);
  CHECK(err.empty());
  return model;
}

}  // namespace

TEST_CASE("debug_draw hands over the bodies, contacts and velocities of a stack") {
  WorldSettings<double> settings;
  settings.sleeping = false;
  World3 world(settings);
  const auto ids = scenes::stack(world, 2, 1.0);  // ground 0, cubes 1 (bottom) and 2
  world.step(1.0 / 60.0);

  RecordingDrawer d;
  debug_draw(world, d, DebugDrawOptions{true, true, true, true});
  REQUIRE(d.bodies.size() == 3);
  CHECK(d.bodies[0].type == BodyType::fixed);
  CHECK(d.bodies[0].kind == ShapeKind::half_space);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& b = d.bodies[ids[k].index];
    CHECK(b.id == ids[k]);
    CHECK(b.type == BodyType::dynamic);
    CHECK(b.kind == ShapeKind::box);
    // The drawn pose is the world's, and (the stack stands: tests/examples drift < 1e-6 m) the
    // scene's: unit cubes centred at z = 0.5 and 1.5, unrotated.
    CHECK(b.pose.position == world.pose(ids[k]).position);
    CHECK(b.pose.rotation == world.pose(ids[k]).rotation);
    CHECK((b.pose.position - Vec3<double>(0, 0, 0.5 + double(k))).norm() < 1e-6);
    CHECK((b.pose.rotation - Mat3<double>::Identity()).norm() < 1e-6);
  }

  // Face on face: the four corners of the 1 x 1 contact square, for each of the two pairs, on
  // the planes z = 0 (ground) and z = 1; the normal points from B towards A
  // (docs/conventions.md), so it is +z when A is the upper body.
  REQUIRE(d.contacts.size() == world.contacts().size());
  CHECK(d.contacts.size() == 8);
  int on_ground = 0, between = 0;
  for (const auto& c : d.contacts) {
    const double za = world.state(world.id(c.body_a)).x_world.z(), zb = world.state(world.id(c.body_b)).x_world.z();
    const Vec3<double> up_from_b = (za > zb ? 1.0 : -1.0) * Vec3<double>::UnitZ();
    CHECK((c.normal_world - up_from_b).norm() < 1e-9);
    CHECK(c.depth >= 0);
    CHECK(c.depth < 1e-3);
    CHECK(std::abs(std::abs(c.point_world.x()) - 0.5) < 1e-3);
    CHECK(std::abs(std::abs(c.point_world.y()) - 0.5) < 1e-3);
    const bool ground = c.body_a == 0 || c.body_b == 0;
    (ground ? on_ground : between) += 1;
    CHECK(std::abs(c.point_world.z() - (ground ? 0.0 : 1.0)) < 1e-3);
  }
  CHECK(on_ground == 4);
  CHECK(between == 4);

  // Velocities for the two cubes only (a fixed body has none), as the world reports them.
  REQUIRE(d.velocities.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(d.velocities[k].id == ids[k]);
    CHECK(d.velocities[k].x_world == world.state(ids[k]).x_world);
    CHECK(d.velocities[k].v_world == world.velocity(ids[k]));
    CHECK(d.velocities[k].w_world == world.angular_velocity(ids[k]));
  }
}

TEST_CASE("debug_draw draws only what the options ask for") {
  World3 world;
  scenes::stack(world, 2, 1.0);
  world.step(1.0 / 60.0);
  RecordingDrawer d;
  debug_draw(world, d);  // defaults: bodies and contacts, no velocities
  CHECK(d.bodies.size() == 3);
  CHECK(d.contacts.size() == world.contacts().size());
  CHECK(d.velocities.empty());
  RecordingDrawer none;
  debug_draw(world, none, DebugDrawOptions{false, false, false, true});
  CHECK(none.bodies.empty());
  CHECK(none.contacts.empty());
  RecordingDrawer moving;
  debug_draw(world, moving, DebugDrawOptions{true, false, false, false});
  REQUIRE(moving.bodies.size() == 2);
  CHECK(moving.bodies[0].type == BodyType::dynamic);
  ContactCounter counter;
  debug_draw(world, counter);
  CHECK(std::size_t(counter.contacts) == world.contacts().size());
}

TEST_CASE("debug_draw velocities of a falling sphere are g t") {
  World3 world;
  const BodyId ball = scenes::bounce(world, 0.1, 1.0, 0.5);
  const double h = 1.0 / 240.0;
  for (int i = 0; i < 24; ++i) world.step(h);
  RecordingDrawer d;
  debug_draw(world, d, DebugDrawOptions{false, false, true, true});
  REQUIRE(d.velocities.size() == 1);
  CHECK(d.velocities[0].id == ball);
  // Free fall from rest: semi-implicit Euler's v += g h is exact for constant g, so after 24
  // steps v = -9.81 * 0.1 m/s (to the round-off of 24 additions).
  CHECK(std::abs(d.velocities[0].v_world.z() + 9.81 * 24 * h) < 1e-13);
  CHECK(d.velocities[0].v_world.head<2>().norm() == 0);
  CHECK(d.velocities[0].w_world.norm() == 0);
}

TEST_CASE("shape meshes are closed, outward and exactly as large as their shapes") {
  // The round meshes are lathes: rings of n vertices, each ring a regular n-gon, consecutive
  // rings joined by planar trapezoids (isosceles: the two ring edges are parallel). So each band
  // is a frustum of a regular n-gon pyramid, of volume (h/3)(A1 + A2 + sqrt(A1 A2)) with
  // A = (n/2) rho^2 sin(2 pi/n): the mesh volume is (n/(2 pi)) sin(2 pi/n) times that of the
  // stack of circular frustums through the same profile. That, and the solid's own volume as
  // an upper bound (inscribed), are independent of the mesh code. Bounding boxes are exact.
  const double pi = std::numbers::pi;
  const ShapeMeshDetail<double> defaults{};
  const int n = defaults.segments, m = defaults.stacks;
  const double polygon = n / (2 * pi) * std::sin(2 * pi / n);
  auto lathe_volume = [&](const std::vector<std::pair<double, double>>& profile) {  // (rho, z), top to bottom
    double v = 0;
    for (std::size_t i = 0; i + 1 < profile.size(); ++i) {
      const auto [r1, z1] = profile[i];
      const auto [r2, z2] = profile[i + 1];
      v += pi * (z1 - z2) / 3 * (r1 * r1 + r1 * r2 + r2 * r2);
    }
    return polygon * v;
  };
  const double r = 0.3, h = 0.8;
  std::vector<std::pair<double, double>> sphere_profile, capsule_profile;
  for (int i = 0; i <= m; ++i) sphere_profile.emplace_back(r * std::sin(pi * i / m), r * std::cos(pi * i / m));
  for (int i = 0; i <= m / 2; ++i) capsule_profile.emplace_back(r * std::sin(pi * i / m), h / 2 + r * std::cos(pi * i / m));
  for (int i = m / 2; i <= m; ++i) capsule_profile.emplace_back(r * std::sin(pi * i / m), -h / 2 + r * std::cos(pi * i / m));
  struct Case {
    Shape<double> shape;
    double solid_volume, mesh_volume;
    Vec3<double> half_extent;
  };
  const std::vector<Case> cases{
      {Sphere<double>(r), 4.0 / 3 * pi * r * r * r, lathe_volume(sphere_profile), Vec3<double>::Constant(r)},
      {Box<double>(1, 2, 3), 6.0, 6.0, Vec3<double>(0.5, 1, 1.5)},
      {Cylinder<double>(r, h), pi * r * r * h, polygon * pi * r * r * h, Vec3<double>(r, r, h / 2)},
      {Capsule<double>(r, h), pi * r * r * h + 4.0 / 3 * pi * r * r * r, lathe_volume(capsule_profile),
       Vec3<double>(r, r, h / 2 + r)},
  };
  for (const auto& c : cases) {
    INFO(name(kind(c.shape)));
    const TriangleMesh<double> m = shape_mesh(c.shape);
    const auto check = validate_solid(m);  // throws InvalidMesh if open, non-manifold or inward
    CHECK(check.signed_volume == Approx(c.mesh_volume).epsilon(1e-12));
    CHECK(check.signed_volume <= c.solid_volume * (1 + 1e-12));
    Vec3<double> lo = m.vertices[0], hi = lo;
    for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    CHECK((hi - c.half_extent).norm() < 1e-12);
    CHECK((lo + c.half_extent).norm() < 1e-12);
  }

  // A half-space: a square of the requested side in its plane, wound to face out of the solid.
  ShapeMeshDetail<double> how;
  how.half_space_size = 8;
  const Vec3<double> normal = Vec3<double>(1, 2, 2) / 3;
  const TriangleMesh<double> sq = shape_mesh(Shape<double>{HalfSpace<double>(normal, 1.5)}, how);
  REQUIRE(sq.vertices.size() == 4);
  REQUIRE(sq.triangles.size() == 2);
  for (const auto& v : sq.vertices) CHECK(std::abs(normal.dot(v) - 1.5) < 1e-12);
  for (const auto& t : sq.triangles) {
    const Vec3<double> face = (sq.vertices[t[1]] - sq.vertices[t[0]]).cross(sq.vertices[t[2]] - sq.vertices[t[0]]);
    CHECK((face.normalized() - normal).norm() < 1e-12);
    CHECK(face.norm() / 2 == Approx(32.0).epsilon(1e-12));  // half of the 8 x 8 square
  }
  CHECK((sq.vertices[0] - sq.vertices[2]).norm() == Approx(8 * std::sqrt(2.0)).epsilon(1e-12));

  ShapeMeshDetail<double> bad;
  bad.stacks = 3;
  CHECK_THROWS_AS(shape_mesh(Shape<double>{Sphere<double>(1)}, bad), InvalidArgument);
  bad = {};
  bad.half_space_size = -1;
  CHECK_THROWS_AS(shape_mesh(Shape<double>{HalfSpace<double>()}, bad), InvalidArgument);
}

TEST_CASE("a recording keeps the frame rate at the simulated times") {
  World3 world;
  scenes::bounce(world, 0.1, 1.0, 0.5);
  const double h = 1.0 / 240.0;
  io::Recording rec(50.0);
  rec.add_bodies(world);
  REQUIRE(rec.bodies().size() == 2);
  CHECK(rec.bodies()[0].half_space.has_value());
  CHECK(rec.bodies()[1].mesh == 0);
  rec.record(world);
  std::vector<double> step_times{0.0};
  for (int i = 0; i < 240; ++i) {
    world.step(h);
    step_times.push_back(world.time());
    rec.record(world);
  }
  rec.record_final(world);
  // Frame k is the first state at or past k / 50 s: step ceil(4.8 k) of 1/240 s; the last frame
  // is the final state (t = 1 = 50/50, itself a frame time).
  REQUIRE(rec.frame_count() == 51);
  for (std::size_t k = 0; k < rec.frame_count(); ++k) {
    const auto step = static_cast<std::size_t>(std::ceil(4.8 * double(k) - 1e-9));
    CHECK(rec.times()[k] == step_times[step]);
  }

  // Steps longer than the frame period: every state.
  io::Recording every(1000.0);
  World3 other;
  scenes::bounce(other, 0.1, 1.0, 0.5);
  every.add_bodies(other);
  every.record(other);
  for (int i = 0; i < 10; ++i) other.step(h), every.record(other);
  CHECK(every.frame_count() == 11);
}

TEST_CASE("a recording rejects bad input before it changes") {
  CHECK_THROWS_AS(io::Recording(0.0), InvalidArgument);
  CHECK_THROWS_AS(io::Recording(std::nan("")), InvalidArgument);
  io::Recording rec;
  const Shape<double> ball{Sphere<double>(0.5)};
  rec.add_body(std::string("ball"), BodyType::dynamic, &ball, Pose<double>{});
  const std::vector<Pose<double>> one{Pose<double>{}};
  CHECK_THROWS_AS(rec.add_frame(0.0, std::vector<Pose<double>>{}), InvalidArgument);
  Pose<double> bad;
  bad.position.x() = std::nan("");
  CHECK_THROWS_AS(rec.add_frame(0.0, std::vector{bad}), InvalidArgument);
  CHECK(rec.frame_count() == 0);
  rec.add_frame(1.0, one);
  CHECK_THROWS_AS(rec.add_frame(1.0, one), InvalidArgument);  // not later
  CHECK_THROWS_AS(rec.add_frame(1.0 + 1e-12, one), InvalidArgument);  // not later in float
  CHECK_THROWS_AS(rec.add_body(std::string("late"), BodyType::dynamic, &ball, Pose<double>{}), InvalidArgument);
  CHECK(rec.frame_count() == 1);
  CHECK(rec.bodies().size() == 1);
  CHECK_THROWS_AS(io::write_glb(rec, "/nonexistent-directory/out.glb"), io::WriteError);
}

TEST_CASE("a glTF file read back holds the world's bodies, meshes and poses at its keyframe times") {
  // A fixed ground, a tumbling cube dropped on it, a sphere thrown sideways, and a kinematic
  // capsule gliding and turning: every kind of node and both animated paths.
  World3 world;
  scenes::ground(world);
  const double pi = std::numbers::pi;
  const BodyId cube = scenes::cube(world, 0.4, 1.0, Vec3<double>(0, 0, 1.0), Material<double>{0.3, 0.5},
                                   Eigen::AngleAxisd(0.4, Vec3<double>(1, 1, 0).normalized()).toRotationMatrix());
  world.set_velocity(cube, Vec3<double>(0.2, 0, 0), Vec3<double>(1, 4, 2));
  scenes::sphere(world, 0.25, 2.0, Vec3<double>(1.5, 0, 0.25), Material<double>{0, 0.5}, Vec3<double>(-1, 0.5, 0));
  BodyDesc<double> glider;
  glider.type = BodyType::kinematic;
  glider.shape = Shape<double>{Capsule<double>(0.1, 0.5)};
  glider.position = Vec3<double>(-2, 1, 0.5);
  glider.velocity = Vec3<double>(0.5, 0, 0);
  glider.angular_velocity_world = Vec3<double>(0, 0, pi);
  world.add_body(glider);
  const std::size_t n = world.body_count();
  const std::vector<BodyId> ids = world.body_ids();

  // Record at 30 frames/s while stepping at 120/s, and keep every step's poses independently.
  const double h = 1.0 / 120.0;
  io::Recording rec(30.0);
  rec.add_bodies(world);
  rec.record(world);
  std::vector<double> times{0.0};
  std::vector<std::vector<Pose<double>>> poses(1);
  for (const BodyId id : ids) poses[0].push_back(world.pose(id));
  for (int i = 0; i < 120; ++i) {
    world.step(h);
    rec.record(world);
    times.push_back(world.time());
    poses.emplace_back();
    for (const BodyId id : ids) poses.back().push_back(world.pose(id));
  }
  rec.record_final(world);
  const tinygltf::Model model = write_and_read_back(rec, "readback.glb");

  // The z-up root and one child node per body, in id order.
  REQUIRE(model.nodes.size() == n + 1);
  REQUIRE(model.scenes.size() == 1);
  CHECK(model.scenes[0].nodes == std::vector<int>{0});
  const auto& root = model.nodes[0];
  REQUIRE(root.rotation.size() == 4);
  CHECK(root.rotation[0] == Approx(-std::sqrt(0.5)));  // -90 degrees about x: z up -> y up
  CHECK(root.rotation[3] == Approx(std::sqrt(0.5)));
  REQUIRE(root.children.size() == n);
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(root.children[i] == int(i + 1));
    const auto& node = model.nodes[i + 1];
    CHECK(node.extras.Get("rigid_body_id").Get<int>() == int(i));
    CHECK(node.extras.Get("rigid_body_type").Get<std::string>() == name(world.type(ids[i])));
    REQUIRE(node.mesh >= 0);
  }

  // Keyframes: every 4th step (1/30 s = 4 steps of 1/120 s), 31 of them from 0 to 1 s.
  REQUIRE(model.animations.size() == 1);
  const auto& anim = model.animations[0];
  CHECK(anim.channels.size() == 2 * (n - 1));  // translation + rotation of each non-fixed body
  for (const auto& ch : anim.channels) {
    const auto body = std::size_t(ch.target_node - 1);
    INFO("body " << body << " " << ch.target_path);
    CHECK(world.type(ids[body]) != BodyType::fixed);
    const auto& sampler = anim.samplers.at(std::size_t(ch.sampler));
    CHECK(sampler.interpolation == "LINEAR");
    const auto t = read_floats<1>(model, sampler.input);
    REQUIRE(t.size() == 31);
    for (std::size_t k = 0; k < t.size(); ++k) {
      const std::size_t step = 4 * k;
      CHECK(std::abs(double(t[k][0]) - times[step]) <= float_tolerance(times[step]));
      const Pose<double>& p = poses[step][body];
      if (ch.target_path == "translation") {
        const auto x = read_floats<3>(model, sampler.output);
        for (int c = 0; c < 3; ++c) CHECK(std::abs(double(x[k][std::size_t(c)]) - p.position[c]) <= float_tolerance(p.position[c]));
      } else {
        REQUIRE(ch.target_path == "rotation");
        const auto q = read_floats<4>(model, sampler.output);
        CHECK((matrix_of(q[k]) - p.rotation).norm() <= float_tolerance(1));
      }
    }
  }

  // The fixed ground: placed by its node, no animation, a square in z = 0 at least 10 m wide.
  const auto& ground = model.nodes[1];
  CHECK(ground.translation == std::vector<double>{0, 0, 0});
  const auto& ground_prim = model.meshes.at(std::size_t(ground.mesh)).primitives.at(0);
  const auto& gpos = model.accessors.at(std::size_t(ground_prim.attributes.at("POSITION")));
  CHECK(gpos.minValues[2] == 0);
  CHECK(gpos.maxValues[2] == 0);
  CHECK(gpos.maxValues[0] - gpos.minValues[0] >= 10);
  CHECK(model.materials.at(std::size_t(ground_prim.material)).doubleSided);

  // Meshes: the bounds (accessor min/max, and the decoded vertices themselves) are the shapes'.
  auto check_bounds = [&](std::size_t node, const Vec3<double>& half) {
    INFO("node " << node);
    const auto& prim = model.meshes.at(std::size_t(model.nodes[node].mesh)).primitives.at(0);
    const int position = prim.attributes.at("POSITION");
    const auto& acc = model.accessors.at(std::size_t(position));
    Vec3<double> lo = Vec3<double>::Constant(1e30), hi = -lo;
    for (const auto& v : read_floats<3>(model, position))
      for (int c = 0; c < 3; ++c)
        lo[c] = std::min(lo[c], double(v[std::size_t(c)])), hi[c] = std::max(hi[c], double(v[std::size_t(c)]));
    for (int c = 0; c < 3; ++c) {
      CHECK(std::abs(hi[c] - half[c]) <= float_tolerance(half[c]));
      CHECK(std::abs(lo[c] + half[c]) <= float_tolerance(half[c]));
      CHECK(acc.maxValues[std::size_t(c)] == hi[c]);
      CHECK(acc.minValues[std::size_t(c)] == lo[c]);
    }
    CHECK(prim.mode == TINYGLTF_MODE_TRIANGLES);
  };
  check_bounds(2, Vec3<double>::Constant(0.2));            // cube of side 0.4
  check_bounds(3, Vec3<double>::Constant(0.25));           // sphere of radius 0.25
  check_bounds(4, Vec3<double>(0.1, 0.1, 0.25 + 0.1));     // capsule: radius 0.1, cylinder 0.5
}

TEST_CASE("a recording without frames is a static glTF scene") {
  io::Recording rec;
  rec.add_body(std::string("mesh"), BodyType::fixed, tessellate::box(Vec3<double>(1, 2, 4)), Pose<double>{});
  const tinygltf::Model model = write_and_read_back(rec, "static.glb");
  CHECK(model.nodes.size() == 2);
  CHECK(model.animations.empty());
  CHECK(model.meshes.size() == 1);
  const auto& acc = model.accessors.at(std::size_t(model.meshes[0].primitives[0].attributes.at("POSITION")));
  CHECK(acc.count == 8);
  CHECK(acc.maxValues == std::vector<double>{0.5, 1, 2});
}
