#pragma once
/// @file
/// The bridge to FCL: a Collider is a Shape plus the FCL geometry built from it once (BVH for
/// a mesh, fcl::Convex for a hull). FCL works in double here whatever T is — libccd, which FCL
/// uses for GJK/EPA, is double only — so every value crosses this file converted.
///
/// fcl_contacts() is the ONE place where FCL's contact convention is turned into ours:
/// FCL's normal points from contact.o1 into contact.o2, and for shape-vs-mesh pairs FCL swaps
/// the objects (o1 is then the mesh), so the orientation is decided by comparing contact.o1
/// with our body A's geometry, never by argument order. Ours: from B to A (docs/conventions.md,
/// "The contact convention").
///
/// Measured on Debian's FCL 0.7 / libccd 2.1: only the GJK solver GST_LIBCCD gives usable
/// depths and normals (GST_INDEP returned negative depths and normals in the wrong frame), and
/// libccd's EPA has returned a NaN normal (libccd issue 25), so every value is checked before it
/// is used and a contact with a non-finite or degenerate value is dropped.

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include <fcl/fcl.h>

#include "rigid/collision/contact.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/collision/shapes.hpp"
#include "rigid/mesh/operations.hpp"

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
        } else if constexpr (std::is_same_v<S, Compound<T>>) {
          // A bound only: every query on a compound goes to its children's own geometry
          // (Collider::children()), never to this.
          return std::make_shared<fcl::Sphered>(double(bounding_radius(Shape<T>(s))));
        } else if (mesh_is_convex(*s.data)) {
          // A convex mesh collides as the polyhedron it is: GJK/EPA on fcl::Convex gives one
          // true contact normal and depth, where the triangle soup gives one per triangle
          // pair with depths that mean nothing at edges (measured on this FCL).
          auto verts = std::make_shared<std::vector<fcl::Vector3d>>();
          for (const auto& v : s.data->vertices) verts->push_back(to_fcl(v));
          auto faces = std::make_shared<std::vector<int>>();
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

template <Scalar T>
struct ChildCollider;

}  // namespace detail

/// A shape with its FCL geometry, built once and shared by every copy. A compound's collider
/// holds one collider per child instead (children()).
template <Scalar T>
class Collider {
 public:
  /// Builds the FCL geometry of shape (body frame, m).
  explicit Collider(Shape<T> shape)
      : shape_(std::move(shape)), geometry_(detail::make_fcl_geometry<T>(shape_)),
        convex_(kind() != ShapeKind::half_space && kind() != ShapeKind::compound &&
                (kind() != ShapeKind::mesh || detail::mesh_is_convex(*std::get<Mesh<T>>(shape_).data))) {
    if (kind() == ShapeKind::mesh && !convex_) build_neighbours(*std::get<Mesh<T>>(shape_).data);
    if (kind() == ShapeKind::compound) build_children(std::get<Compound<T>>(shape_));
  }

  /// A compound's children, each with its own collider, its pose in the compound's frame and
  /// its box there; empty for any other shape.
  [[nodiscard]] const std::vector<detail::ChildCollider<T>>& children() const {
    static const std::vector<detail::ChildCollider<T>> none;
    return children_ ? *children_ : none;
  }
  /// The shape is a compound (children() is not empty).
  [[nodiscard]] bool compound() const { return children_ != nullptr; }

  /// The shape, in body coordinates.
  [[nodiscard]] const Shape<T>& shape() const { return shape_; }
  /// Which alternative the shape is.
  [[nodiscard]] ShapeKind kind() const { return rigid::kind(shape_); }
  /// Shared so that the broad phase's fcl::CollisionObject and every copy of this collider use
  /// one geometry (one BVH per mesh).
  [[nodiscard]] const std::shared_ptr<fcl::CollisionGeometryd>& geometry() const { return geometry_; }
  /// A bounded convex solid (every primitive but the half-space, a hull, a convex mesh): FCL
  /// handles it with GJK/EPA, and the narrow phase can clip a manifold for it.
  [[nodiscard]] bool convex() const { return convex_; }

  /// For a non-convex mesh: the triangles sharing a vertex with triangle t (t included), in
  /// [begin, end). The narrow phase widens FCL's crossing triangles by these, so that the
  /// triangle under a body's corner is seen where the body does not cross it.
  [[nodiscard]] std::pair<const int*, const int*> neighbours(int t) const {
    const auto& off = neighbours_->first;
    const auto& idx = neighbours_->second;
    const auto i = static_cast<std::size_t>(t);
    return {idx.data() + off[i], idx.data() + off[i + 1]};
  }
  /// neighbours() is available (a non-convex mesh).
  [[nodiscard]] bool has_neighbours() const { return neighbours_ != nullptr; }

 private:
  void build_neighbours(const TriangleMesh<T>& m) {
    // Vertex -> triangles, then triangle -> union over its vertices (CSR both times).
    const std::size_t nv = m.vertices.size(), nt = m.triangles.size();
    std::vector<std::size_t> vstart(nv + 1, 0);
    for (const auto& t : m.triangles)
      for (auto v : t) ++vstart[v + 1];
    for (std::size_t v = 0; v < nv; ++v) vstart[v + 1] += vstart[v];
    std::vector<int> vtris(vstart[nv]);
    std::vector<std::size_t> fill(vstart.begin(), vstart.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (auto v : m.triangles[t]) vtris[fill[v]++] = static_cast<int>(t);
    auto csr = std::make_shared<std::pair<std::vector<std::size_t>, std::vector<int>>>();
    csr->first.reserve(nt + 1);
    csr->first.push_back(0);
    std::vector<int> scratch;
    for (std::size_t t = 0; t < nt; ++t) {
      scratch.clear();
      for (auto v : m.triangles[t]) scratch.insert(scratch.end(), vtris.begin() + static_cast<std::ptrdiff_t>(vstart[v]),
                                                   vtris.begin() + static_cast<std::ptrdiff_t>(vstart[v + 1]));
      std::sort(scratch.begin(), scratch.end());
      scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
      csr->second.insert(csr->second.end(), scratch.begin(), scratch.end());
      csr->first.push_back(csr->second.size());
    }
    neighbours_ = std::move(csr);
  }

  void build_children(const Compound<T>& c);

  Shape<T> shape_;
  std::shared_ptr<fcl::CollisionGeometryd> geometry_;
  bool convex_;
  std::shared_ptr<const std::pair<std::vector<std::size_t>, std::vector<int>>> neighbours_;
  std::shared_ptr<const std::vector<detail::ChildCollider<T>>> children_;
};

namespace detail {

/// A compound's child as the collision code uses it: its collider, its pose in the compound's
/// frame, and its axis-aligned box in that frame (centre, half extents), from which the box at
/// any pose of the compound is one rotation away (the narrow phase skips far child pairs by it).
template <Scalar T>
struct ChildCollider {
  Collider<T> collider;   ///< the child's own shape and geometry
  Pose<T> pose;           ///< child frame -> compound frame
  Vec3<T> box_centre;     ///< compound frame (m)
  Vec3<T> box_half;       ///< half extents along the compound's axes (m)
};

}  // namespace detail

template <Scalar T>
void Collider<T>::build_children(const Compound<T>& c) {
  auto out = std::make_shared<std::vector<detail::ChildCollider<T>>>();
  out->reserve(c.data->children.size());
  for (const CompoundChild<T>& child : c.data->children) {
    Vec3<T> lo, hi;
    for (int k = 0; k < 3; ++k) {
      const Vec3<T> e_child = child.pose.rotation.row(k).transpose();  // compound axis k, child frame
      hi[k] = child.pose.to_world(support(child.shape, e_child))[k];
      lo[k] = child.pose.to_world(support(child.shape, Vec3<T>(-e_child)))[k];
    }
    out->push_back({Collider<T>(child.shape), child.pose, T(0.5) * (lo + hi), T(0.5) * (hi - lo)});
  }
  children_ = std::move(out);
}

namespace detail {

/// How many contacts FCL may report for one pair. Box-box gives up to 8 (a manifold); the
/// triangle queries for a mesh need one per triangle (pair) in contact.
inline constexpr std::size_t fcl_max_contacts = 64;
inline constexpr std::size_t fcl_max_triangle_pairs = std::size_t(1) << 16;

inline fcl::CollisionRequestd fcl_collision_request(std::size_t max_contacts = fcl_max_contacts) {
  fcl::CollisionRequestd request(max_contacts, /*enable_contact=*/true);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  return request;
}

/// Appends FCL's contacts for (a at pa, b at pb) in our convention (normal B -> A). The FCL
/// result object is reused per thread, so the hot path does not allocate once warmed up.
template <Scalar T>
std::size_t fcl_contacts(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                         const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out) {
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
    k.separation = -k.depth;
    out.push_back(k);
  }
  return out.size() - before;
}

/// The primitive pairs FCL finds in contact: (triangle of A, triangle of B), -1 on a side that
/// is not a triangle mesh. Orientation by contact.o1, as in fcl_contacts.
template <Scalar T>
void fcl_primitive_pairs(const Collider<T>& a, const Pose<T>& pa, const Collider<T>& b, const Pose<T>& pb,
                         std::vector<std::pair<int, int>>& pairs) {
  static const fcl::CollisionRequestd request = fcl_collision_request(fcl_max_triangle_pairs);
  thread_local fcl::CollisionResultd result;
  result.clear();
  fcl::collide(a.geometry().get(), to_fcl(pa), b.geometry().get(), to_fcl(pb), request, result);
  const bool same_geometry = a.geometry() == b.geometry();
  for (std::size_t i = 0; i < result.numContacts(); ++i) {
    const fcl::Contactd& c = result.getContact(i);
    const bool o1_is_a = same_geometry || c.o1 == a.geometry().get();
    pairs.emplace_back(o1_is_a ? c.b1 : c.b2, o1_is_a ? c.b2 : c.b1);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
}

/// Two shapes FCL's collide() did not report: if GJK says they are within `margin` (also
/// exactly touching, where GJK/EPA may go either way), one contact of depth 0. For touching
/// shapes the nearest points coincide and give no direction, so A is first moved away from B
/// along the line between their origins by 2 margin, and the normal is taken there.
template <Scalar T>
bool fcl_margin_contact(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b, const Pose<T>& pb,
                        BodyIndex id_b, double margin, std::vector<Contact<T>>& out) {
  fcl::DistanceRequestd request(/*enable_nearest_points=*/true);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  const bool same_geometry = a.geometry() == b.geometry();
  auto nearest = [&](const fcl::Transform3d& ta, fcl::Vector3d& on_a, fcl::Vector3d& on_b) {
    fcl::DistanceResultd result;
    const double d = fcl::distance(a.geometry().get(), ta, b.geometry().get(), to_fcl(pb), request, result);
    const bool o1_is_a = same_geometry || result.o1 == a.geometry().get();
    on_a = result.nearest_points[o1_is_a ? 0 : 1];
    on_b = result.nearest_points[o1_is_a ? 1 : 0];
    return d;
  };
  fcl::Vector3d on_a, on_b;
  const fcl::Transform3d ta = to_fcl(pa);
  double d = nearest(ta, on_a, on_b);
  if (!std::isfinite(d) || d > margin) return false;
  fcl::Vector3d shift = fcl::Vector3d::Zero();
  if (!(d > 0.0)) {
    fcl::Vector3d away = (pa.position - pb.position).template cast<double>();
    if (!(away.norm() > 0.0)) away = fcl::Vector3d::UnitZ();
    shift = away.normalized() * (2.0 * margin);
    fcl::Transform3d moved = ta;
    moved.translation() += shift;
    d = nearest(moved, on_a, on_b);
    if (!std::isfinite(d) || !(d > 0.0) || d > 3.0 * margin) return false;
    on_a -= shift;
  }
  const fcl::Vector3d diff = on_a + shift - on_b;
  const double len = diff.norm();
  if (!on_a.allFinite() || !on_b.allFinite() || !(len > 0.0)) return false;
  Contact<T> k;
  k.body_a = id_a;
  k.body_b = id_b;
  k.point_world = (0.5 * (on_a + on_b)).cast<T>();
  k.normal_world = (diff / len).cast<T>();
  k.depth = T(0);
  k.separation = T((on_a - on_b).dot(diff / len));
  out.push_back(k);
  return true;
}

/// The Euclidean distance between two separated shapes, or a value <= 0 if they overlap
/// (then it is not a penetration depth). Returns NaN if FCL produced nothing usable.
template <Scalar T>
[[nodiscard]] double fcl_distance(const Collider<T>& a, const Pose<T>& pa, const Collider<T>& b, const Pose<T>& pb) {
  if (a.compound() || b.compound()) {  // the union's distance: the least of its children's
    const bool on_a = a.compound();
    double d = std::numeric_limits<double>::infinity();
    for (const ChildCollider<T>& c : (on_a ? a : b).children()) {
      const Pose<T> pc = c.pose.moved_by(on_a ? pa : pb);
      const double dc = on_a ? fcl_distance(c.collider, pc, b, pb) : fcl_distance(a, pa, c.collider, pc);
      if (std::isnan(dc)) return dc;
      d = std::min(d, dc);
    }
    return d;
  }
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd result;
  const double d = fcl::distance(a.geometry().get(), to_fcl(pa), b.geometry().get(), to_fcl(pb), request, result);
  return std::isfinite(d) ? d : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace detail
}  // namespace rigid
