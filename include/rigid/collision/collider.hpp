#pragma once
// The bridge to FCL: a Collider is a Shape plus the FCL geometry built from it once (BVH for
// a mesh, fcl::Convex for a hull). FCL works in double here whatever T is — libccd, which FCL
// uses for GJK/EPA, is double only — so every value crosses this file converted.
//
// fcl_contacts() is the ONE place where FCL's contact convention is turned into ours:
// FCL's normal points from contact.o1 into contact.o2, and for shape-vs-mesh pairs FCL swaps
// the objects (o1 is then the mesh), so the orientation is decided by comparing contact.o1
// with our body A's geometry, never by argument order. Ours (DESIGN.md §2): from B to A.
//
// Measured on Debian's FCL 0.7 / libccd 2.1: only the GJK solver GST_LIBCCD gives usable
// depths and normals (GST_INDEP returned negative depths and normals in the wrong frame), and
// libccd's EPA has returned a NaN normal (libccd issue 25), so every value is checked before it
// is used and a contact with a non-finite or degenerate value is dropped.

#include <cmath>
#include <memory>
#include <vector>

#include <fcl/fcl.h>

#include "rigid/collision/contact.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid {

namespace detail {

inline fcl::Vector3d to_fcl(const auto& v) { return v.template cast<double>(); }

template <Scalar T>
[[nodiscard]] fcl::Transform3d to_fcl(const Pose<T>& p) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = p.rotation.template cast<double>();
  tf.translation() = p.position.template cast<double>();
  return tf;
}

template <Scalar T>
[[nodiscard]] std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const Shape<T>& shape) {
  std::shared_ptr<fcl::CollisionGeometryd> g = std::visit(
      [](const auto& s) -> std::shared_ptr<fcl::CollisionGeometryd> {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere<T>>) {
          return std::make_shared<fcl::Sphered>(double(s.radius));
        } else if constexpr (std::is_same_v<S, Box<T>>) {
          return std::make_shared<fcl::Boxd>(to_fcl(s.sides));
        } else if constexpr (std::is_same_v<S, Capsule<T>>) {
          return std::make_shared<fcl::Capsuled>(double(s.radius), double(s.cylinder_height));
        } else if constexpr (std::is_same_v<S, Cylinder<T>>) {
          return std::make_shared<fcl::Cylinderd>(double(s.radius), double(s.height));
        } else if constexpr (std::is_same_v<S, HalfSpace<T>>) {
          return std::make_shared<fcl::Halfspaced>(to_fcl(s.normal), double(s.offset));
        } else if constexpr (std::is_same_v<S, ConvexHull<T>>) {
          auto verts = std::make_shared<std::vector<fcl::Vector3d>>();
          verts->reserve(s.data->vertices.size());
          for (const auto& v : s.data->vertices) verts->push_back(to_fcl(v));
          auto faces = std::make_shared<std::vector<int>>();
          faces->reserve(s.data->triangles.size() * 4);
          for (const auto& t : s.data->triangles) {
            faces->push_back(3);
            for (auto i : t) faces->push_back(static_cast<int>(i));
          }
          return std::make_shared<fcl::Convexd>(verts, static_cast<int>(s.data->triangles.size()), faces);
        } else {
          auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
          std::vector<fcl::Vector3d> verts;
          verts.reserve(s.data->vertices.size());
          for (const auto& v : s.data->vertices) verts.push_back(to_fcl(v));
          std::vector<fcl::Triangle> tris;
          tris.reserve(s.data->triangles.size());
          for (const auto& t : s.data->triangles) tris.emplace_back(t[0], t[1], t[2]);
          bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(verts.size()));
          bvh->addSubModel(verts, tris);
          bvh->endModel();
          return bvh;
        }
      },
      shape);
  g->computeLocalAABB();
  return g;
}

}  // namespace detail

template <Scalar T>
class Collider {
 public:
  explicit Collider(Shape<T> shape) : shape_(std::move(shape)), geometry_(detail::make_fcl_geometry<T>(shape_)) {}

  [[nodiscard]] const Shape<T>& shape() const { return shape_; }
  [[nodiscard]] ShapeKind kind() const { return rigid::kind(shape_); }
  // Shared so that the broad phase's fcl::CollisionObject and every copy of this collider use
  // one geometry (one BVH per mesh).
  [[nodiscard]] const std::shared_ptr<fcl::CollisionGeometryd>& geometry() const { return geometry_; }

 private:
  Shape<T> shape_;
  std::shared_ptr<fcl::CollisionGeometryd> geometry_;
};

namespace detail {

// How many contacts FCL may report for one pair. Box-box gives up to 8 (a manifold), a mesh
// one per intersecting triangle pair.
inline constexpr std::size_t fcl_max_contacts = 64;

inline fcl::CollisionRequestd fcl_collision_request() {
  fcl::CollisionRequestd request(fcl_max_contacts, /*enable_contact=*/true);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  return request;
}

// Appends FCL's contacts for (a at pa, b at pb) in our convention (normal B -> A). The FCL
// result object is reused per thread, so the hot path does not allocate once warmed up.
template <Scalar T>
std::size_t fcl_contacts(const Collider<T>& a, const Pose<T>& pa, BodyId id_a, const Collider<T>& b,
                         const Pose<T>& pb, BodyId id_b, std::vector<Contact<T>>& out) {
  static const fcl::CollisionRequestd request = fcl_collision_request();
  thread_local fcl::CollisionResultd result;
  result.clear();
  fcl::collide(a.geometry().get(), to_fcl(pa), b.geometry().get(), to_fcl(pb), request, result);
  const std::size_t before = out.size();
  const bool same_geometry = a.geometry() == b.geometry();
  for (std::size_t i = 0; i < result.numContacts(); ++i) {
    const fcl::Contactd& c = result.getContact(i);
    fcl::Vector3d n = c.normal;
    const double depth = c.penetration_depth;
    const double len = n.norm();
    // Drop what FCL cannot vouch for: NaN anywhere, a normal that is not close to unit
    // length, a depth far below zero (GST_LIBCCD gives >= 0 up to round-off).
    if (!c.pos.allFinite() || !n.allFinite() || !std::isfinite(depth) || !(std::abs(len - 1.0) < 1e-3) ||
        depth < -1e-9)
      continue;
    n /= len;
    // FCL: from o1 into o2. When o1 is A that is A -> B, the opposite of ours. If both bodies
    // share one geometry FCL cannot have swapped them (it only swaps shape-vs-mesh).
    const bool o1_is_a = same_geometry || c.o1 == a.geometry().get();
    if (o1_is_a) n = -n;
    Contact<T> k;
    k.body_a = id_a;
    k.body_b = id_b;
    k.point_world = c.pos.cast<T>();
    k.normal_world = n.cast<T>();
    k.depth = depth > 0.0 ? T(depth) : T(0);
    out.push_back(k);
  }
  return out.size() - before;
}

// The Euclidean distance between two separated shapes, or a value <= 0 if they overlap
// (then it is not a penetration depth). Returns NaN if FCL produced nothing usable.
template <Scalar T>
[[nodiscard]] double fcl_distance(const Collider<T>& a, const Pose<T>& pa, const Collider<T>& b, const Pose<T>& pb) {
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd result;
  const double d = fcl::distance(a.geometry().get(), to_fcl(pa), b.geometry().get(), to_fcl(pb), request, result);
  return std::isfinite(d) ? d : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace detail
}  // namespace rigid
