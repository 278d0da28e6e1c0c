#pragma once
/// @file
/// Any bounded shape against a half-space: every corner, vertex or rim point below the plane is
/// a contact (FCL gives one point for a box lying flat), and so is the rest of the feature that
/// faces the plane within the manifold reach. The candidate points (plane_candidates) are also
/// what a convex body offers a single mesh triangle (mesh_contacts.hpp), which is why they are
/// apart from the dispatch in narrow_phase.hpp.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <type_traits>
#include <variant>

#include "rigid/collision/contact_sink.hpp"
#include "rigid/collision/manifold.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/primitive_contacts.hpp"  // capsule_segment
#include "rigid/collision/shapes.hpp"

namespace rigid::detail {

// The points of a bounded shape that can be deepest below a plane with outward normal n
// (world): the corners of a box, a hull's or mesh's vertices, the deepest points of the
// spheres at a capsule's segment ends, and per cylinder cap its deepest rim point (exact)
// plus, while the cap faces the plane more than the side does (axis within 45 degrees of n),
// a body-fixed regular polygon of rim points, so that a cap lying flat gives a manifold (the
// merge removes coincidences). A cylinder on its side rolls: its rim points turn through the
// contact, and as contacts of their own they braked the roll (a cylinder rolling at 2 m/s kept
// 89 % of its speed over 2 s at h = 1/60); the deepest rim points alone are its exact line
// contact. f(point, vertex) for each, vertex a number fixed per point of the shape (box corner
// bits x = 1, y = 2, z = 4; a hull's vertex index; cylinder_rim_slot; capsule end 0 (-z), 1).
template <Scalar T, typename F>
void plane_candidates(const Shape<T>& a, const Pose<T>& pa, const Vec3<T>& n, int rim_points, F&& f) {
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) {
          f(Vec3<T>(pa.position - s.radius * n), 0u);
        } else if constexpr (std::is_same_v<S, Box<T>>) {
          const Vec3<T> h = s.half_extents();
          for (std::uint32_t i = 0; i < 8; ++i)
            f(pa.to_world(Vec3<T>(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z())), i);
        } else if constexpr (std::is_same_v<S, Capsule<T>>) {
          const auto [e0, e1] = capsule_segment(s, pa);
          f(Vec3<T>(e0 - s.radius * n), 0u);
          if (s.cylinder_height > T(0)) f(Vec3<T>(e1 - s.radius * n), 1u);
        } else if constexpr (std::is_same_v<S, Cylinder<T>>) {
          const Vec3<T> axis = pa.rotation.col(2);
          const Vec3<T> radial = n - n.dot(axis) * axis;
          const T rlen = radial.norm();
          const int k = std::clamp(rim_points, 3, 32);
          for (T side : {T(1), T(-1)}) {
            const Vec3<T> centre = pa.position + side * (s.height / T(2)) * axis;
            if (rlen > T(1e-9)) f(Vec3<T>(centre - (s.radius / rlen) * radial), cylinder_rim_slot(side > T(0), -1, k));
            if (std::abs(n.dot(axis)) < std::numbers::sqrt2_v<T> / T(2)) continue;
            for (int i = 0; i < k; ++i) {
              const T ang = T(2) * std::numbers::pi_v<T> * T(i) / T(k);
              f(Vec3<T>(centre + s.radius * (std::cos(ang) * pa.rotation.col(0) + std::sin(ang) * pa.rotation.col(1))),
                cylinder_rim_slot(side > T(0), i, k));
            }
          }
        } else if constexpr (std::is_same_v<S, ConvexHull<T>> || std::is_same_v<S, Mesh<T>>) {
          for (std::size_t i = 0; i < s.data->vertices.size(); ++i) f(pa.to_world(s.data->vertices[i]), std::uint32_t(i));
        }
      },
      a);
}

// Any bounded shape A against half-space B: each candidate point below the plane (within the
// margin) is a contact; if any is, so is every point of A's feature facing the plane (a face,
// an edge) within the reach.
template <Scalar T>
void against_half_space(const Shape<T>& a, const Pose<T>& pa, const HalfSpace<T>& b, const Pose<T>& pb,
                        int rim_points, Sink<T>& sink) {
  const Vec3<T> n = pb.rotation * b.normal;
  const T plane = n.dot(pb.position) + b.offset;
  bool touching = false;
  plane_candidates(a, pa, n, rim_points, [&](const Vec3<T>& p, std::uint32_t vertex) {
    const T s = n.dot(p) - plane;
    touching = touching || s <= sink.margin;
    sink.from_a_surface(p, n, s, vertex + 1);
  });
  if (!touching || !(sink.reach > sink.margin)) return;
  Feature<T> f;
  extreme_feature(a, pa, Vec3<T>(-n), rim_points, f);
  if (f.count < 2) return;
  for (int i = 0; i < f.count; ++i) {
    const Vec3<T>& p = f.points[static_cast<std::size_t>(i)];
    const T s = n.dot(p) - plane;
    if (s > sink.margin && s <= sink.reach) sink.emit(p - (s / T(2)) * n, n, -s, f.ids[static_cast<std::size_t>(i)] + 1);
  }
}

}  // namespace rigid::detail
