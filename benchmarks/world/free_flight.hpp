#pragma once
// The free-flight scene of the collision-module skip: `count` boxes 2 m apart on a cubic grid,
// no ground, each with its own velocity and spin, falling together under gravity, so no two
// ever touch. free_flight_core runs it in World<double> (the NoContacts detector: rigid::core
// only, compiled in its own translation unit without any collision header); bench_world.cpp
// runs the same bodies in a CollisionWorld, which pays for the broad phase every step.

#include <benchmark/benchmark.h>

#include <cmath>

#include "rigid/world/body.hpp"

namespace rigid::bench {

template <typename W>
void free_flight_bodies(W& world, int count) {
  world.reserve(std::size_t(count));
  const int side = int(std::ceil(std::cbrt(double(count))));
  for (int k = 0; k < count; ++k) {
    BodyDesc<double> d;
    d.shape = Shape<double>{Box<double>(0.1, 0.2, 0.3)};
    d.mass = MassProperties<double>::solid_box(1.0, Vec3<double>(0.1, 0.2, 0.3));
    d.position = Vec3<double>(2.0 * (k % side), 2.0 * ((k / side) % side), 2.0 * (k / (side * side)));
    d.velocity = Vec3<double>(0.1 * (k % 3), 0.0, 0.0);
    d.angular_velocity_world = Vec3<double>(1.0 + 0.1 * (k % 7), 0.5, 3.0 - 0.2 * (k % 5));
    world.add_body(d);
  }
}

void free_flight_core(benchmark::State& state);

}  // namespace rigid::bench
