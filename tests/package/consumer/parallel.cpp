// rigid::parallel as a user sees it: a world stepped on a oneTBB executor of two threads
// leaves the state the serial world leaves, and the executor runs every task once.
#include <atomic>
#include <cstddef>
#include <cstdio>
#include <vector>

#include <rigid/parallel/tbb_executor.hpp>
#include <rigid/world/world.hpp>

namespace {

template <typename W>
std::vector<rigid::BodyId> add_bodies(W& world) {
  std::vector<rigid::BodyId> ids;
  for (int k = 0; k < 8; ++k) {
    rigid::BodyDesc<double> d;
    d.mass = rigid::MassProperties<double>::solid_box(1.0 + k, rigid::Vec3<double>(1, 2, 3));
    d.position = rigid::Vec3<double>(k, 0, 10);
    d.velocity = rigid::Vec3<double>(1, -k, 3);
    d.angular_velocity_world = rigid::Vec3<double>(0.1 * k, 2, 0.5);
    ids.push_back(world.add_body(d));
  }
  return ids;
}

}  // namespace

int main() {
  rigid::TbbExecutor pool(2);
  std::vector<std::atomic<int>> runs(1000);
  auto task = [&](std::size_t k) { runs[k].fetch_add(1); };
  pool.run(runs.size(), rigid::TaskRef(task));
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (runs[k].load() != 1) {
      std::printf("consumer_parallel: task %zu ran %d times\n", k, runs[k].load());
      return 1;
    }

  rigid::World<double> serial, threaded;
  threaded.set_executor(pool);
  const auto a = add_bodies(serial), b = add_bodies(threaded);
  for (int i = 0; i < 100; ++i) {
    serial.step(0.01);
    threaded.step(0.01);
  }
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!(serial.state(a[k]) == threaded.state(b[k]))) {
      std::printf("consumer_parallel: body %zu differs between the serial and the TBB world\n", k);
      return 1;
    }
  if (threaded.executor().concurrency() != 2) {
    std::printf("consumer_parallel: the world's executor has %zu threads, not 2\n", threaded.executor().concurrency());
    return 1;
  }
  std::printf("consumer_parallel: ok (%zu bodies, 100 steps on 2 TBB threads)\n", a.size());
  return 0;
}
