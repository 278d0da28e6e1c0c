// raycast: picks a body out of a pile by a ray and throws it. A pile of N^3 spheres or cubes
// (scenes::pile, as the pile example) lands for --settle steps; a ray from the camera point
// --origin towards --target picks the first body it enters (cast_ray, world/queries.hpp); that
// body is thrown along the ray at --speed (its velocity set, its spin kept) and the world steps
// on for --after steps. With --json it prints the hit (hit, body, point, normal, distance), the
// count of movable bodies the ray enters (bodies_on_ray), the figures that check the hit
// against the geometry by other queries (the hit point's signed distance to the body's surface
// by closest_point, its distance from the ray, the normal's length and its cosine with the
// ray) and what became of the thrown body (its displacement along the ray, its speed at the end).

#include <array>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/worlds.hpp"  // first: the examples' shared World instances
#include "common/world_recorder.hpp"
#include "rigid/world/queries.hpp"
#include "scenes/scenes.hpp"

namespace {

std::array<double, 3> json_vec(const rigid::Vec3<double>& v) { return {v.x(), v.y(), v.z()}; }

rigid::Vec3<double> vec(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

int main(int argc, char** argv) {
  using namespace rigid;
  CLI::App app{"raycast: pick a body in a pile by a ray and throw it"};
  std::string shape = "sphere";
  int grid = 4;
  double dt = 1.0 / 240.0, speed = 5.0;
  long long settle = 480, after = 120;
  // The default camera looks down at the pile's middle from 3 m off its side: the ray meets
  // the pile's outer layer.
  std::vector<double> origin{3.0, -2.0, 2.5}, target{0.0, 0.0, 0.3};
  bool json = false;
  examples::RecordingOptions record;
  app.add_option("--shape", shape, "sphere|box (default sphere)")->check(CLI::IsMember({"sphere", "box"}));
  app.add_option("--grid", grid, "bodies per side of the pile (default 4: 64 bodies)")->check(CLI::Range(1, 30));
  app.add_option("--dt", dt, "time step (s, default 1/240)")->check(CLI::PositiveNumber);
  app.add_option("--settle", settle, "steps before the ray is cast (default 480)")->check(CLI::Range(0LL, 10000000LL));
  app.add_option("--after", after, "steps after the throw (default 120)")->check(CLI::Range(0LL, 10000000LL));
  app.add_option("--origin", origin, "the camera point x,y,z (m, default 3,-2,2.5)")->delimiter(',')->expected(3);
  app.add_option("--target", target, "a point the ray passes through x,y,z (m, default 0,0,0.3)")
      ->delimiter(',')
      ->expected(3);
  app.add_option("--speed", speed, "the thrown body's speed along the ray (m/s, default 5)")->check(CLI::NonNegativeNumber);
  app.add_flag("--json", json, "print one JSON object");
  examples::add_recording_options(app, record, "write the time series (energy, momentum, contacts, penetration) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    CollisionWorld<double> world;
    scenes::pile(world, shape == "box" ? scenes::PileShape::box : scenes::PileShape::sphere, grid);
    examples::WorldRecorder recorder(record, world);
    for (long long i = 0; i < settle; ++i) {
      world.step(dt);
      recorder.after_step(world);
    }
    const Vec3<double> from = vec(origin), towards = vec(target) - from;
    if (!(towards.norm() > 0.0)) throw InvalidArgument("--target must differ from --origin");
    const Vec3<double> dir = towards.normalized();
    // The ground is a body too; a pick only throws what can move.
    QueryFilter movable;
    movable.skip = [&](BodyId id) { return world.type(id) != BodyType::dynamic; };
    const auto hit = cast_ray(world, from, dir, 100.0, movable);
    nlohmann::json j;
    j["hit"] = hit.has_value();
    // Every movable body on the ray, nearest first: the first is the pick (a number, for checks).
    j["bodies_on_ray"] = cast_ray_all(world, from, dir, 100.0, movable).size();
    if (hit) {
      const BodyId body = hit->body;
      j["body"] = body.index;
      j["point"] = json_vec(hit->point_world);
      j["normal"] = json_vec(hit->normal_world);
      j["distance"] = hit->distance;
      j["point_surface_distance"] = std::abs(closest_point(world, body, hit->point_world).signed_distance);
      j["point_off_ray"] = (hit->point_world - (from + hit->distance * dir)).norm();
      j["normal_length"] = hit->normal_world.norm();
      j["normal_dot_ray"] = hit->normal_world.dot(dir);
      const Vec3<double> x0 = world.pose(body).position;
      world.set_velocity(body, speed * dir, world.angular_velocity(body));
      for (long long i = 0; i < after; ++i) {
        world.step(dt);
        recorder.after_step(world);
      }
      const Vec3<double> moved = world.pose(body).position - x0;
      j["thrown_displacement"] = json_vec(moved);
      j["thrown_along_ray"] = moved.dot(dir);
      j["thrown_speed_end"] = world.velocity(body).norm();
    }
    recorder.finish(world);
    j["bodies"] = world.body_count();
    j["state_hash"] = hex16(state_hash(world));
    if (json) std::cout << j.dump() << "\n";
    else std::cout << j.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "raycast: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
