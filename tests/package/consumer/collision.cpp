// rigid::collision as a user sees it: a unit sphere 0.9 m above the ground touches it 0.1 m deep.
#include <cmath>
#include <cstdio>

#include <rigid/collision.hpp>

int main() {
  using namespace rigid;
  const Collider<double> ball(Shape<double>{Sphere<double>(1.0)});
  const Collider<double> ground(Shape<double>{HalfSpace<double>{Vec3<double>::UnitZ(), 0.0}});
  Pose<double> above;
  above.position = Vec3<double>(0, 0, 0.9);
  const auto cs = contacts(ball, above, ground, Pose<double>{});
  // One contact, normal +z (from the ground, B, towards the ball, A), depth 0.1 to round-off.
  if (cs.size() != 1 || std::abs(cs[0].depth - 0.1) > 1e-12 || std::abs(cs[0].normal_world.z() - 1) > 1e-12) {
    std::printf("consumer_collision: %zu contacts, unexpected\n", cs.size());
    return 1;
  }
  std::printf("consumer_collision: ok (depth %.3f)\n", cs[0].depth);
  return 0;
}
