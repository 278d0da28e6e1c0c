// rigid::core as a user sees it: one torque-free body, one second of RK4.
#include <cmath>
#include <cstdio>

#include <rigid/core.hpp>

int main() {
  using namespace rigid;
  const auto m = MassProperties<double>::solid_box(1.0, Vec3<double>(1, 2, 3));
  using O = MatrixOrientation<double>;
  auto s = make_state<O>(m, Vec3<double>::Zero(), O::identity(), Vec3<double>::Zero(), Vec3<double>(1, 0.5, 3));
  const double E0 = kinetic_energy(m, s);
  integrate_steps(RungeKutta4{}, s, m, 0.0, 1e-3, 1000, NoForces{});
  const double drift = std::abs(kinetic_energy(m, s) - E0) / E0;
  // RK4 at h = 1 ms conserves this body's energy to ~1e-12; 1e-9 catches a broken build.
  if (!(drift < 1e-9)) {
    std::printf("consumer_core: energy drift %g\n", drift);
    return 1;
  }
  std::printf("consumer_core: ok (energy drift %.2e)\n", drift);
  return 0;
}
