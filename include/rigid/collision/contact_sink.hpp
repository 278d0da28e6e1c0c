#pragma once
/// @file
/// The sink every contact kernel of the narrow phase writes through: it puts a kernel's point,
/// normal and depth into a Contact in the contact convention (docs/conventions.md, "The contact
/// convention"), flipping the normal for a kernel that was called with A and B swapped, so that
/// no kernel has to know which body the caller calls A. Its own header because every kernel
/// header (primitive_contacts.hpp, half_space_contacts.hpp, mesh_contacts.hpp) and the dispatch
/// (narrow_phase.hpp) share it.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/math/types.hpp"

namespace rigid::detail {

// Collects contacts for one pair; `flip` when a kernel was called with A and B swapped.
template <Scalar T>
struct Sink {
  std::vector<Contact<T>>& out;
  BodyIndex a, b;
  T margin;
  T reach = T(0);  // ContactOptions::manifold_reach
  bool flip = false;

  void emit(const Vec3<T>& point, const Vec3<T>& n_b_to_a, T depth, std::uint32_t feature = 0) {
    Contact<T> c;
    c.body_a = a;
    c.body_b = b;
    c.point_world = point;
    c.normal_world = flip ? Vec3<T>(-n_b_to_a) : n_b_to_a;
    c.depth = std::max(depth, T(0));
    c.separation = -depth;
    c.feature = feature;
    out.push_back(c);
  }
  // p_a: the point of the kernel's A furthest into B (along -n), separation s = -depth.
  // B's surface is at p_a - s n; the contact point is midway.
  void from_a_surface(const Vec3<T>& p_a, const Vec3<T>& n, T s, std::uint32_t feature = 0) {
    if (!(s <= margin)) return;
    emit(p_a - (s / T(2)) * n, n, -s, feature);
  }
};

}  // namespace rigid::detail
