#pragma once
/// @file
/// The collision shapes, in body coordinates (origin at the centre of mass for the solid
/// primitives; axes of symmetry along body z). Eigen only: the FCL geometry for a shape is
/// built by rigid/collision/collider.hpp.
///
///   Sphere      radius
///   Box         full side lengths along body x, y, z (as MassProperties::solid_box)
///   Capsule     radius and the length of its cylindrical part, axis z (as solid_capsule)
///   Cylinder    radius and full height, axis z (as solid_cylinder)
///   HalfSpace   the solid {r : normal . r <= offset}; infinite, so only for static bodies
///   ConvexHull  the convex hull of a point set (rigid/collision/convex_hull.hpp builds it)
///   Mesh        a closed triangle mesh (rigid::TriangleMesh), shared, not copied
///   Compound    bounded shapes (not compounds) at fixed poses in the compound's frame, shared
///
/// Hull and mesh data sit behind shared_ptr<const ...> so that a Shape is cheap to copy and
/// many bodies can share one mesh.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "rigid/collision/pose.hpp"
#include "rigid/error.hpp"
#include "rigid/math/types.hpp"
#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid {

namespace detail {
template <Scalar T>
void require_positive_length(T value, const char* what) {
  if (!(value > T(0)) || !std::isfinite(value))
    throw InvalidArgument(detail::concat(what, " must be finite and > 0, got ", value));
}
}  // namespace detail

/// A sphere about the body origin.
template <Scalar T>
struct Sphere {
  using Scalar = T;  ///< the scalar type
  /// m, > 0.
  T radius;
  /// Throws InvalidArgument unless r is finite and > 0.
  explicit Sphere(T r) : radius(r) { detail::require_positive_length(r, "sphere radius"); }
};

/// A box centred on the body origin, edges along the body axes.
template <Scalar T>
struct Box {
  using Scalar = T;  ///< the scalar type
  Vec3<T> sides;  ///< full edge lengths
  /// Full edge lengths s (m); throws InvalidArgument unless each is finite and > 0.
  explicit Box(const Vec3<T>& s) : sides(s) {
    for (int k = 0; k < 3; ++k) detail::require_positive_length(s[k], "box side length");
  }
  /// Full edge lengths along body x, y, z (m).
  Box(T sx, T sy, T sz) : Box(Vec3<T>(sx, sy, sz)) {}
  /// Half the edge lengths (m).
  [[nodiscard]] Vec3<T> half_extents() const { return T(0.5) * sides; }
};

/// A capsule along body z: a cylinder capped by two hemispheres, centred on the origin.
template <Scalar T>
struct Capsule {
  using Scalar = T;  ///< the scalar type
  /// m, > 0.
  T radius;
  T cylinder_height;  ///< the segment between the two hemisphere centres, >= 0
  /// Radius r > 0 and cylinder height h >= 0 (m).
  Capsule(T r, T h) : radius(r), cylinder_height(h) {
    detail::require_positive_length(r, "capsule radius");
    if (!(h >= T(0)) || !std::isfinite(h))
      throw InvalidArgument(detail::concat("capsule cylinder height must be finite and >= 0, got ", h));
  }
};

/// A solid cylinder along body z, centred on the origin.
template <Scalar T>
struct Cylinder {
  using Scalar = T;  ///< the scalar type
  /// m, > 0.
  T radius;
  /// The full length along z (m), > 0.
  T height;
  /// Radius r and full height h (m), both > 0.
  Cylinder(T r, T h) : radius(r), height(h) {
    detail::require_positive_length(r, "cylinder radius");
    detail::require_positive_length(h, "cylinder height");
  }
};

/// The solid half-space normal . r <= offset (the ground, a wall); static bodies only.
template <Scalar T>
struct HalfSpace {
  using Scalar = T;  ///< the scalar type
  Vec3<T> normal;  ///< unit, outward (pointing out of the solid)
  T offset;        ///< the boundary plane is normal . r = offset
  /// Outward normal n (normalised here) and offset d (m).
  explicit HalfSpace(const Vec3<T>& n = Vec3<T>::UnitZ(), T d = T(0)) : offset(d) {
    const T len = n.norm();
    if (!n.allFinite() || !(len > T(0)) || !std::isfinite(d))
      throw InvalidArgument(detail::concat("half-space needs a finite non-zero normal and a finite offset, got n = ",
                                           n.transpose(), ", offset = ", d));
    normal = n / len;
    offset = d;
  }
};

/// A convex polyhedron: vertices (all of them on the hull) and outward triangles.
template <Scalar T>
struct ConvexHullData {
  /// The hull's vertices (body frame, m).
  std::vector<Vec3<T>> vertices;
  /// Outward (counter-clockwise seen from outside) triangles, indices into vertices.
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// A convex polyhedron shape, shared between copies.
template <Scalar T>
struct ConvexHull {
  using Scalar = T;  ///< the scalar type
  /// The polyhedron (body frame).
  std::shared_ptr<const ConvexHullData<T>> data;
  /// make_convex_hull (convex_hull.hpp) builds valid data; data made by hand is checked here for
  /// what the collision code dereferences: present, a solid (>= 4 vertices and faces), indices
  /// in range, finite vertices. Convexity and orientation are the builder's to guarantee.
  explicit ConvexHull(std::shared_ptr<const ConvexHullData<T>> hull) : data(std::move(hull)) {
    if (!data) throw InvalidArgument("convex hull shape needs hull data, got a null pointer");
    const auto n = data->vertices.size();
    if (n < 4 || data->triangles.size() < 4)
      throw InvalidArgument(detail::concat("convex hull shape needs at least 4 vertices and 4 triangles, got ", n,
                                           " and ", data->triangles.size()));
    for (std::size_t t = 0; t < data->triangles.size(); ++t)
      for (auto i : data->triangles[t])
        if (i >= n)
          throw InvalidArgument(detail::concat("convex hull triangle ", t, " has vertex index ", i, " but the hull has ",
                                               n, " vertices"));
    for (std::size_t i = 0; i < n; ++i)
      if (!data->vertices[i].allFinite())
        throw InvalidArgument(detail::concat("convex hull vertex ", i, " is not finite: (",
                                             data->vertices[i].transpose(), ")"));
  }
};

/// A triangle mesh shape (closed or not), shared between copies.
template <Scalar T>
struct Mesh {
  using Scalar = T;  ///< the scalar type
  /// The triangles (body frame, m).
  std::shared_ptr<const TriangleMesh<T>> data;
  /// Shares mesh; throws InvalidArgument for an empty or non-finite one.
  explicit Mesh(std::shared_ptr<const TriangleMesh<T>> mesh) : data(std::move(mesh)) {
    if (!data || data->vertices.empty() || data->triangles.empty())
      throw InvalidArgument("mesh shape needs a non-empty triangle mesh");
    const auto n = data->vertices.size();
    for (std::size_t t = 0; t < data->triangles.size(); ++t)
      for (auto i : data->triangles[t])
        if (i >= n)
          throw InvalidArgument(detail::concat("mesh triangle ", t, " has vertex index ", i,
                                               " but the mesh has ", n, " vertices"));
    for (std::size_t i = 0; i < n; ++i)
      if (!data->vertices[i].allFinite())
        throw InvalidArgument(detail::concat("mesh vertex ", i, " is not finite"));
  }
  /// Takes mesh over.
  explicit Mesh(TriangleMesh<T> mesh) : Mesh(std::make_shared<const TriangleMesh<T>>(std::move(mesh))) {}
};

template <Scalar T>
struct CompoundData;

/// Several bounded shapes held as one body's shape, each at a fixed pose in the compound's
/// frame (the children are in CompoundData, defined after Shape since a child is a Shape).
/// Shared between copies, like hull and mesh data.
template <Scalar T>
struct Compound {
  using Scalar = T;  ///< the scalar type
  /// The children (compound frame).
  std::shared_ptr<const CompoundData<T>> data;
  /// Shares children (make_compound() builds them from a list); throws InvalidArgument naming
  /// the child (index and name) for a half-space or a compound among them, an invalid pose, or
  /// for no child at all.
  explicit Compound(std::shared_ptr<const CompoundData<T>> children);
};

/// Any collision shape, in body coordinates.
template <Scalar T>
using Shape = std::variant<Sphere<T>, Box<T>, Capsule<T>, Cylinder<T>, HalfSpace<T>, ConvexHull<T>, Mesh<T>, Compound<T>>;

/// The kind of a shape, in the variant's order (used to dispatch pairs and to name them).
enum class ShapeKind : std::uint8_t { sphere, box, capsule, cylinder, half_space, convex_hull, mesh, compound };
/// How many kinds of shape there are.
inline constexpr int shape_kind_count = 8;

/// One child of a compound: a shape placed in the compound's frame by pose (a point r of the
/// child is at pose.rotation r + pose.position in the compound's frame).
template <Scalar T>
struct CompoundChild {
  Shape<T> shape;      ///< bounded, not a compound
  Pose<T> pose{};      ///< child frame -> compound frame
  std::string name{};  ///< for messages (an OBJ piece's o/g name); may be empty
};

/// The children of a compound.
template <Scalar T>
struct CompoundData {
  std::vector<CompoundChild<T>> children;  ///< at least one
};

template <Scalar T>
Compound<T>::Compound(std::shared_ptr<const CompoundData<T>> children) : data(std::move(children)) {
  if (!data || data->children.empty()) throw InvalidArgument("a compound needs at least one child, got none");
  for (std::size_t i = 0; i < data->children.size(); ++i) {
    const CompoundChild<T>& c = data->children[i];
    const std::string label =
        detail::concat("compound child ", i, c.name.empty() ? "" : " '", c.name, c.name.empty() ? "" : "'");
    if (std::holds_alternative<HalfSpace<T>>(c.shape))
      throw InvalidArgument(label + " is a half-space: a compound's children must be bounded");
    if (std::holds_alternative<Compound<T>>(c.shape))
      throw InvalidArgument(label + " is a compound: compounds do not nest (give its children instead)");
    require_valid_pose(c.pose, label + " pose");
  }
}

/// A compound of these children (checked as Compound's constructor says).
template <Scalar T>
[[nodiscard]] Compound<T> make_compound(std::vector<CompoundChild<T>> children) {
  auto data = std::make_shared<CompoundData<T>>();
  data->children = std::move(children);
  return Compound<T>(std::move(data));
}

/// Which alternative s holds.
template <Scalar T>
[[nodiscard]] ShapeKind kind(const Shape<T>& s) {
  return static_cast<ShapeKind>(s.index());
}

/// "sphere", "box", ...: the kind's name in messages.
[[nodiscard]] inline const char* name(ShapeKind k) {
  constexpr std::array<const char*, shape_kind_count> names{"sphere",     "box",         "capsule", "cylinder",
                                                            "half-space", "convex hull", "mesh",    "compound"};
  return names[static_cast<std::size_t>(k)];
}

/// The shape is a triangle mesh or a compound with one among its children (the paths that
/// treat meshes apart, such as speculative contacts, then treat it so).
template <Scalar T>
[[nodiscard]] bool has_mesh(const Shape<T>& s) {
  if (std::holds_alternative<Mesh<T>>(s)) return true;
  if (const auto* c = std::get_if<Compound<T>>(&s))
    for (const CompoundChild<T>& child : c->data->children)
      if (std::holds_alternative<Mesh<T>>(child.shape)) return true;
  return false;
}

/// Every shape but the half-space is bounded.
template <Scalar T>
[[nodiscard]] bool is_bounded(const Shape<T>& s) {
  return !std::holds_alternative<HalfSpace<T>>(s);
}

/// The point of the shape furthest along direction d (body frame; d need not be unit). For a
/// mesh it is a vertex of its convex hull, which is exact wherever only the extreme matters
/// (a support plane, a bounding box).
template <Scalar T>
[[nodiscard]] Vec3<T> support(const Shape<T>& shape, const Vec3<T>& d) {
  auto sgn = [](T v) { return v >= T(0) ? T(1) : T(-1); };
  auto max_vertex = [&](const std::vector<Vec3<T>>& vs) {
    std::size_t best = 0;
    T best_dot = -std::numeric_limits<T>::infinity();
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const T p = vs[i].dot(d);
      if (p > best_dot) best_dot = p, best = i;
    }
    return vs[best];
  };
  return std::visit(
      [&](const auto& s) -> Vec3<T> {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) {
          const T n = d.norm();
          return n > T(0) ? Vec3<T>(d * (s.radius / n)) : Vec3<T>(T(0), T(0), s.radius);
        } else if constexpr (std::is_same_v<S, Box<T>>) {
          const Vec3<T> h = s.half_extents();
          return Vec3<T>(sgn(d.x()) * h.x(), sgn(d.y()) * h.y(), sgn(d.z()) * h.z());
        } else if constexpr (std::is_same_v<S, Capsule<T>>) {
          const T n = d.norm();
          const Vec3<T> end(T(0), T(0), sgn(d.z()) * s.cylinder_height / T(2));
          return n > T(0) ? Vec3<T>(end + d * (s.radius / n)) : end;
        } else if constexpr (std::is_same_v<S, Cylinder<T>>) {
          const T radial = std::hypot(d.x(), d.y());
          Vec3<T> p(T(0), T(0), sgn(d.z()) * s.height / T(2));
          if (radial > T(0)) p.template head<2>() = d.template head<2>() * (s.radius / radial);
          return p;
        } else if constexpr (std::is_same_v<S, HalfSpace<T>>) {
          throw InvalidArgument("a half-space has no support point (it is unbounded)");
        } else if constexpr (std::is_same_v<S, Compound<T>>) {
          // The union's extreme point is the most extreme of the children's.
          Vec3<T> best = Vec3<T>::Zero();
          T best_dot = -std::numeric_limits<T>::infinity();
          for (const CompoundChild<T>& c : s.data->children) {
            const Vec3<T> p = c.pose.to_world(support(c.shape, Vec3<T>(c.pose.rotation.transpose() * d)));
            if (p.dot(d) > best_dot) best_dot = p.dot(d), best = p;
          }
          return best;
        } else {
          return max_vertex(s.data->vertices);
        }
      },
      shape);
}

/// The largest distance from the body origin to a point of the shape: bounds how far any
/// point moves when the body turns (time of impact).
template <Scalar T>
[[nodiscard]] T bounding_radius(const Shape<T>& shape) {
  auto max_norm = [](const std::vector<Vec3<T>>& vs) {
    T r = 0;
    for (const auto& v : vs) r = std::max(r, v.norm());
    return r;
  };
  return std::visit(
      [&](const auto& s) -> T {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) return s.radius;
        else if constexpr (std::is_same_v<S, Box<T>>) return s.half_extents().norm();
        else if constexpr (std::is_same_v<S, Capsule<T>>) return s.radius + s.cylinder_height / T(2);
        else if constexpr (std::is_same_v<S, Cylinder<T>>) return std::hypot(s.radius, s.height / T(2));
        else if constexpr (std::is_same_v<S, HalfSpace<T>>) return std::numeric_limits<T>::infinity();
        else if constexpr (std::is_same_v<S, Compound<T>>) {
          T r = 0;
          for (const CompoundChild<T>& c : s.data->children)
            r = std::max(r, c.pose.position.norm() + bounding_radius(c.shape));
          return r;
        } else return max_norm(s.data->vertices);
      },
      shape);
}

/// A length the shape is at least as thick as, about its origin: the radius of a ball around
/// the origin inside the shape for the primitives (half the thinnest extent). For a hull it is
/// the distance from the origin to the nearest face plane (0 if the origin is outside); for a
/// mesh, which may be arbitrarily thin, 0 — the bisection time of impact then needs an explicit
/// sample count (see time_of_impact.hpp). For a compound, the least of its children's (each
/// about its own origin): no child is thinner, which is what the bisection's sampling needs.
template <Scalar T>
[[nodiscard]] T inner_radius(const Shape<T>& shape) {
  return std::visit(
      [&](const auto& s) -> T {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) return s.radius;
        else if constexpr (std::is_same_v<S, Box<T>>) return s.half_extents().minCoeff();
        else if constexpr (std::is_same_v<S, Capsule<T>>) return s.radius;
        else if constexpr (std::is_same_v<S, Cylinder<T>>) return std::min(s.radius, s.height / T(2));
        else if constexpr (std::is_same_v<S, HalfSpace<T>>) return std::numeric_limits<T>::infinity();
        else if constexpr (std::is_same_v<S, ConvexHull<T>>) {
          T r = std::numeric_limits<T>::infinity();
          for (const auto& tri : s.data->triangles) {
            const Vec3<T>& a = s.data->vertices[tri[0]];
            const Vec3<T> n = (s.data->vertices[tri[1]] - a).cross(s.data->vertices[tri[2]] - a);
            const T len = n.norm();
            if (len > T(0)) r = std::min(r, a.dot(n) / len);  // > 0 when the origin is inside
          }
          return std::max(r, T(0));
        } else if constexpr (std::is_same_v<S, Compound<T>>) {
          T r = std::numeric_limits<T>::infinity();
          for (const CompoundChild<T>& c : s.data->children) r = std::min(r, inner_radius(c.shape));
          return r;
        } else return T(0);
      },
      shape);
}

}  // namespace rigid
