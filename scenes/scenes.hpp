#pragma once
// The scenes of the examples, tests and benchmarks, defined once (issue 5). Each function
// adds bodies to a collision-enabled world (World<T, I, FclDetector<T>>) and returns the ids
// a caller measures. Geometry in SI units, z up, the ground is the half-space z <= 0.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>
#include <vector>

#include "rigid/collision/convex_hull.hpp"
#include "rigid/collision/mass.hpp"
#include "rigid/world/collision_world.hpp"

namespace rigid::scenes {

// The fixed ground z <= 0.
template <typename W>
BodyId ground(W& world, typename W::Scalar friction = 0.5, typename W::Scalar restitution = 0) {
  using T = typename W::Scalar;
  return world.add_body(fixed_body(HalfSpace<T>{}).with({.restitution = restitution, .friction = friction}));
}

template <typename W>
BodyId sphere(W& world, typename W::Scalar radius, typename W::Scalar mass, const Vec3<typename W::Scalar>& x,
              const Material<typename W::Scalar>& m, const Vec3<typename W::Scalar>& v = Vec3<typename W::Scalar>::Zero()) {
  using T = typename W::Scalar;
  // Built whole: GCC 12 at -O3 warns (falsely) of an uninitialised variant index when a
  // BodyDesc's shape is assigned after construction.
  return world.add_body(BodyDesc<T>{.shape = Shape<T>{Sphere<T>{radius}},
                                    .mass = MassProperties<T>::solid_sphere(mass, radius),
                                    .material = m,
                                    .position = x,
                                    .velocity = v});
}

template <typename W>
BodyId cube(W& world, typename W::Scalar side, typename W::Scalar mass, const Vec3<typename W::Scalar>& x,
            const Material<typename W::Scalar>& m,
            const Mat3<typename W::Scalar>& R = Mat3<typename W::Scalar>::Identity()) {
  using T = typename W::Scalar;
  return world.add_body(BodyDesc<T>{.shape = Shape<T>{Box<T>{side, side, side}},
                                    .mass = MassProperties<T>::solid_box(mass, Vec3<T>::Constant(side)),
                                    .material = m,
                                    .position = x,
                                    .orientation = R});
}

// bounce: a sphere whose lowest point is H above the ground, at rest; contact restitution e,
// no friction. Returns the sphere's id.
// The high-speed wall: a fixed box 1 cm thick (along x) and 2 m square, its near face at
// x = -0.005, centred at (0, 0, 1); restitution 0.5, no friction.
template <typename W>
BodyId thin_wall(W& world) {
  using T = typename W::Scalar;
  return world.add_body(BodyDesc<T>{.type = BodyType::fixed,
                                    .shape = Shape<T>{Box<T>{T(0.01), T(2), T(2)}},
                                    .mass = {},
                                    .material = {T(0.5), T(0)},
                                    .position = Vec3<T>(T(0), T(0), T(1))});
}

template <typename W>
BodyId bounce(W& world, typename W::Scalar radius, typename W::Scalar height, typename W::Scalar restitution) {
  using T = typename W::Scalar;
  ground(world, T(0), restitution);
  return sphere(world, radius, T(1), Vec3<T>(T(0), T(0), radius + height), Material<T>{restitution, T(0)});
}

// stack: n cubes of side s, 1 kg, exactly touching, at rest, friction 0.5. Ids bottom to top.
template <typename W>
std::vector<BodyId> stack(W& world, int n, typename W::Scalar side = 1) {
  using T = typename W::Scalar;
  ground(world, T(0.5), T(0));
  std::vector<BodyId> ids;
  for (int k = 0; k < n; ++k)
    ids.push_back(cube(world, side, T(1), Vec3<T>(T(0), T(0), side / T(2) + T(k) * side), Material<T>{T(0), T(0.5)}));
  return ids;
}

// pyramid: `base` cubes of side s (1 kg) in the bottom row, one fewer in each row above, in
// the x-z plane, each row's cubes centred over the gaps of the row below, exactly touching, at
// rest, friction 0.5, restitution 0 (base 20: 210 boxes; base 10: a 10-layer pyramid of 55).
// Neighbours in a row are `gap` sides apart, so side faces do not touch. Ids bottom row first.
template <typename W>
std::vector<BodyId> pyramid(W& world, int base, typename W::Scalar side = 1, typename W::Scalar gap = 0.05) {
  using T = typename W::Scalar;
  world.reserve(std::size_t(base) * std::size_t(base + 1) / 2 + 1);
  ground(world, T(0.5), T(0));
  std::vector<BodyId> ids;
  const T pitch = side + gap * side;
  for (int row = 0; row < base; ++row) {
    const int count = base - row;
    const T x0 = -T(0.5) * pitch * T(count - 1);
    for (int i = 0; i < count; ++i)
      ids.push_back(cube(world, side, T(1), Vec3<T>(x0 + T(i) * pitch, T(0), side / T(2) + T(row) * side),
                         Material<T>{T(0), T(0.5)}));
  }
  return ids;
}

// A deterministic pseudo-random number in [-1, 1] (SplitMix64, Steele et al. 2014), so the
// pile is the same on every platform and scalar.
inline double unit_noise(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return double(z >> 11) * (2.0 / double(1ull << 53)) - 1.0;
}

enum class PileShape { sphere, box };

// pile: n^3 spheres (radius 0.1) or cubes (side 0.2), 1 kg, at rest on a grid 0.25 m apart,
// centred on x = y = 0, lowest centres at z = 0.5, each offset in x and y by up to +-1 cm;
// friction 0.5, restitution 0. Returns the ids of the bodies (not the ground).
template <typename W>
std::vector<BodyId> pile(W& world, PileShape shape, int n) {
  using T = typename W::Scalar;
  world.reserve(std::size_t(n) * n * n + 1);
  ground(world, T(0.5), T(0));
  std::vector<BodyId> ids;
  std::uint64_t rng = 20260513;
  const T spacing = T(0.25), half = T(0.5) * spacing * T(n - 1);
  const Material<T> m{T(0), T(0.5)};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const T dx = T(0.01 * unit_noise(rng)), dy = T(0.01 * unit_noise(rng));
        const Vec3<T> x(T(i) * spacing - half + dx, T(j) * spacing - half + dy, T(0.5) + T(k) * spacing);
        ids.push_back(shape == PileShape::sphere ? sphere(world, T(0.1), T(1), x, m) : cube(world, T(0.2), T(1), x, m));
      }
  return ids;
}

// cradle: k equal spheres (radius 0.5, 1 kg) in a row along x, each touching the next, e = 1,
// no friction; the first moves at v towards the others. Gravity must be switched off by the
// caller's settings (WorldSettings::gravity = 0). Ids along the row.
template <typename W>
std::vector<BodyId> cradle(W& world, int k, typename W::Scalar speed) {
  using T = typename W::Scalar;
  std::vector<BodyId> ids;
  const T r = T(0.5);
  for (int i = 0; i < k; ++i)
    ids.push_back(sphere(world, r, T(1), Vec3<T>(T(2) * r * T(i), T(0), T(0)), Material<T>{T(1), T(0)},
                         i == 0 ? Vec3<T>(speed, T(0), T(0)) : Vec3<T>::Zero()));
  return ids;
}

// incline: a fixed slope through the origin with outward normal n = (sin a, 0, cos a) and a
// 1 kg cube of side 0.5 lying flat on it at rest; friction mu between them, restitution 0.
// Downhill is (cos a, 0, -sin a). Returns the cube's id.
template <typename W>
BodyId incline(W& world, typename W::Scalar angle_rad, typename W::Scalar mu, typename W::Scalar side = 0.5) {
  using T = typename W::Scalar;
  const T s = std::sin(angle_rad), c = std::cos(angle_rad);
  Mat3<T> R;  // rotation about y by the angle: R e_z = n
  R << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  world.add_body(BodyDesc<T>{.type = BodyType::fixed,
                             .shape = Shape<T>{HalfSpace<T>{Vec3<T>(s, T(0), c), T(0)}},
                             .mass = {},
                             .material = {T(0), mu}});
  return cube(world, side, T(1), Vec3<T>(T(0.5) * side * Vec3<T>(s, T(0), c)), Material<T>{T(0), mu}, R);
}

// shoot: a steel sphere of radius r (7 800 kg/m^3) at the origin fired along +x at `speed` (m/s)
// at a steel plate 1 cm thick (along x) and 0.5 m square whose near face is `gap` metres from
// the sphere's surface, moving towards it (along -x) at `target_speed`. No ground, no spin:
// gravity pulls both alike, so their relative motion is a straight line, and the sphere meets
// the plate at t = gap / (speed + target_speed). Restitution e for both, no friction.
template <typename W>
struct ShootBodies {
  BodyId bullet, plate;
};
template <typename W>
ShootBodies<W> shoot(W& world, typename W::Scalar speed, typename W::Scalar target_speed, typename W::Scalar radius,
                     typename W::Scalar gap, typename W::Scalar restitution = 0) {
  using T = typename W::Scalar;
  constexpr T steel = T(7800);
  const T thickness = T(0.01), side = T(0.5);
  const Material<T> m{restitution, T(0)};
  const T bullet_mass = steel * T(4) / T(3) * std::numbers::pi_v<T> * radius * radius * radius;
  const BodyId bullet = sphere(world, radius, bullet_mass, Vec3<T>::Zero(), m, Vec3<T>(speed, T(0), T(0)));
  const T plate_mass = steel * thickness * side * side;
  const BodyId plate = world.add_body(BodyDesc<T>{.shape = Shape<T>{Box<T>{thickness, side, side}},
                                                  .mass = MassProperties<T>::solid_box(plate_mass, Vec3<T>(thickness, side, side)),
                                                  .material = m,
                                                  .position = Vec3<T>(radius + gap + thickness / 2, T(0), T(0)),
                                                  .velocity = Vec3<T>(-target_speed, T(0), T(0))});
  return {bullet, plate};
}

// mixed: the scene of the determinism tests and benchmarks, every kind of contact at once.
// The ground; an n x n x 3 grid (0.3 m apart, lowest centres at z = 0.4, jittered by up to
// +-2 cm and turned at random) of 1 kg spheres (r 0.1), cubes (0.2), convex hulls (a
// skewed 8-corner block about 0.2 m) and capsules (r 0.07, 0.15 long), in turn, falling into
// a pile; a stack of 5 cubes (0.3 m) at x = 2 m; a cube resting on the ground at x = -2 m (it
// falls asleep) and a sphere above it that lands on it at about t = 1.9 s (and wakes it);
// a kinematic box sliding at 0.2 m/s along +x through the pile's edge. Friction 0.5,
// restitution 0.1 (a few bounces). Returns the ids it names.
template <typename W>
struct MixedBodies {
  std::vector<BodyId> pile, stack;
  BodyId sleeper, waker, pusher;
};
template <typename W>
MixedBodies<W> mixed(W& world, int n) {
  using T = typename W::Scalar;
  MixedBodies<W> out;
  world.reserve(std::size_t(3 * n * n + 9));
  ground(world, T(0.5), T(0.1));
  const Material<T> m{T(0.1), T(0.5)};
  std::uint64_t rng = 20261224;
  std::vector<Vec3<T>> corners;
  for (int c = 0; c < 8; ++c)
    corners.emplace_back(T(0.1) * T(c & 1 ? 1.1 : -0.9), T(0.1) * T(c & 2 ? 1.0 : -0.8) + T(0.02) * T(c & 1),
                         T(0.1) * T(c & 4 ? 0.9 : -1.0) - T(0.03) * T((c >> 1) & 1));
  const Shape<T> hull{make_convex_hull(corners)};
  const T half = T(0.15) * T(n - 1);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3<T> x(T(0.3) * T(i) - half + T(0.02 * unit_noise(rng)), T(0.3) * T(j) - half + T(0.02 * unit_noise(rng)),
                        T(0.4) + T(0.3) * T(k));
        const Vec3<T> turn(T(unit_noise(rng)), T(unit_noise(rng)), T(unit_noise(rng)));
        const Mat3<T> R = so3_exp<T>(turn);
        const int kind = (i + j + k) % 4;
        BodyDesc<T> d = kind == 0   ? dynamic_body(Sphere<T>{T(0.1)}, TotalMass<T>{T(1)})
                        : kind == 1 ? dynamic_body(Box<T>{T(0.2), T(0.2), T(0.2)}, TotalMass<T>{T(1)})
                        : kind == 2 ? dynamic_body(hull, TotalMass<T>{T(1)})
                                    : dynamic_body(Capsule<T>{T(0.07), T(0.15)}, TotalMass<T>{T(1)});
        d.material = m;
        out.pile.push_back(world.add_body(d.at(x).oriented(R)));
      }
  for (int k = 0; k < 5; ++k) out.stack.push_back(cube(world, T(0.3), T(1), Vec3<T>(T(2), T(0), T(0.15) + T(0.3) * T(k)), m));
  out.sleeper = cube(world, T(0.3), T(2), Vec3<T>(T(-2), T(0), T(0.15)), m);
  // Free fall from 18 m above the cube's top: t = sqrt(2 * 18 / 9.81) = 1.92 s.
  out.waker = sphere(world, T(0.1), T(0.5), Vec3<T>(T(-2), T(0), T(0.3) + T(18) + T(0.1)), m);
  BodyDesc<T> pusher = kinematic_body(Box<T>{T(0.2), T(1), T(0.3)});
  out.pusher = world.add_body(pusher.at(Vec3<T>(-half - T(0.6), T(0), T(0.15))).moving(Vec3<T>(T(0.2), T(0), T(0))));
  return out;
}

template <Scalar T>
[[nodiscard]] Vec3<T> incline_downhill(T angle_rad) {
  return Vec3<T>(std::cos(angle_rad), T(0), -std::sin(angle_rad));
}

}  // namespace rigid::scenes
