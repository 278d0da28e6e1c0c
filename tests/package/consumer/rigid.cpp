// rigid::rigid and the umbrella header: a CollisionWorld with a ball dropped on the ground.
#include <cstdio>

#include <rigid/rigid.hpp>

int main() {
  using namespace rigid;
  CollisionWorld<double> world;
  BodyDesc<double> ground;
  ground.type = BodyType::fixed;
  ground.shape = Shape<double>{HalfSpace<double>{Vec3<double>::UnitZ(), 0.0}};
  world.add_body(ground);
  BodyDesc<double> ball;
  ball.shape = Shape<double>{Sphere<double>(0.1)};
  ball.mass = MassProperties<double>::solid_sphere(1.0, 0.1);
  ball.position = Vec3<double>(0, 0, 0.5);
  const BodyId id = world.add_body(ball);
  for (int i = 0; i < 240; ++i) world.step(1.0 / 120);
  const double z = world.state(id).x_world.z();
  if (!(z > 0.09 && z < 0.11)) {
    std::printf("consumer_rigid: ball at z = %g, not resting on the ground\n", z);
    return 1;
  }
  std::printf("consumer_rigid: ok (ball at rest at z = %.4f, rigid %s)\n", z, RIGID_VERSION_STRING);
  return 0;
}
