#pragma once
// One contact point between two bodies, in the convention of docs/conventions.md ("The contact
// convention"): the normal is a
// unit vector pointing from body B towards body A, and depth >= 0 is the penetration along it.
// This header needs only Eigen, so the response code can use contacts without FCL.

#include <cstdint>

#include "rigid/math/types.hpp"

namespace rigid {

using BodyId = std::uint32_t;

template <Scalar T>
struct Contact {
  BodyId body_a{};
  BodyId body_b{};
  Vec3<T> point_world = Vec3<T>::Zero();
  Vec3<T> normal_world = Vec3<T>::UnitZ();  // unit, from B towards A
  T depth{};                                // >= 0
  // Signed distance of the surfaces along the normal: -depth when they overlap, the gap when a
  // detector reports surfaces that are apart but within its margin (speculative contacts).
  T separation{};
};

}  // namespace rigid
