#pragma once
// The seeded scenes the query tests share (world_queries, world_scene_queries): bodies of every
// bounded kind at random poses and a ground half-space.

#include <random>
#include <vector>

#include "rigid/collision/convex_hull.hpp"
#include "rigid/mesh/primitives/tessellation.hpp"
#include "scenes/scenes.hpp"

namespace rigid::testing {

inline Mat3<double> random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// A shape of kind k (0..5, every bounded kind) of random size about 0.2 to 1 m.
inline Shape<double> random_shape(int k, std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.2, 1.0);
  switch (k) {
    case 0: return Sphere<double>(size(rng));
    case 1: return Box<double>(size(rng), size(rng), size(rng));
    case 2: return Capsule<double>(0.5 * size(rng), size(rng));
    case 3: return Cylinder<double>(0.5 * size(rng), size(rng));
    case 4: {
      std::uniform_real_distribution<double> u(-0.5, 0.5);
      std::vector<Vec3<double>> points(12);
      for (auto& p : points) p = Vec3<double>(u(rng), u(rng), u(rng));
      return make_convex_hull(points);
    }
    default: return Mesh<double>(tessellate::uv_sphere(0.5 * size(rng), 8, 6));
  }
}

// `count` bodies of every bounded kind at random poses in the cube [-10, 10]^3, dynamic and
// fixed alternately (meshes fixed), and a ground half-space z <= -12. The worlds are made
// with no_gravity(): the scene stays where it was put unless a test moves it.
inline WorldSettings<double> no_gravity() {
  WorldSettings<double> settings;
  settings.gravity = Vec3<double>::Zero();
  return settings;
}

inline void populate(CollisionWorld<double>& w, int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < count; ++i) {
    const int k = i % 6;
    const Shape<double> shape = random_shape(k, rng);
    BodyDesc<double> d;
    if (k == 5 || i % 2 == 1) {
      d.type = BodyType::fixed;
      d.shape = shape;
    } else {
      d = dynamic_body<double>(shape, Density<double>{1000.0});
    }
    d.position = Vec3<double>(u(rng), u(rng), u(rng));
    d.orientation = random_rotation(rng);
    w.add_body(d);
  }
  w.add_body(fixed_body(HalfSpace<double>(Vec3<double>::UnitZ(), -12.0)));
}

}  // namespace rigid::testing
