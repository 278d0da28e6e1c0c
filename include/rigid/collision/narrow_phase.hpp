#pragma once
/// @file
/// The narrow phase: the full contact set of two shapes at two poses, in the convention of
/// docs/conventions.md ("The contact convention"): unit normal from B towards A, depth >= 0.
///
/// Where each pair goes:
///   analytic here   sphere-sphere, sphere-box, sphere-capsule, capsule-capsule, sphere against
///                   a hull or convex mesh, and every bounded shape against a half-space (FCL
///                   gives one point for a box lying flat; here every corner / rim point /
///                   vertex below the plane is a contact); box-box by the separating axes and
///                   face clipping (box_box.hpp), except boxes apart within the margin whose
///                   nearest features are not a face over a face or two edges (to FCL then)
///   FCL, GST_LIBCCD the other convex pairs (collider.hpp converts the convention, once).
///                   Boxes, capsules, cylinders, hulls and convex meshes get a manifold clipped
///                   around FCL's normal (manifold.hpp), because FCL's own box-box manifold
///                   keeps only the overlapping points: a box tilted by 1e-6 rad on another
///                   then rests on one edge.
///
/// Compounds: child pair by child pair, in compound_contacts.hpp.
///
/// Contact::feature: box-box and the analytic kernels give each point a key of the features
/// that produced it (see contact.hpp); the FCL paths and mesh faces give 0.
///                   If FCL reports nothing but GJK puts them within the margin (or exactly
///                   touching), one depth-0 contact from the nearest points, then clipped too.
///   non-convex mesh FCL's BVH finds the triangles in contact; the contacts are then computed
///                   here against each triangle's own plane (sphere: closest point on the
///                   triangle; others: feature clipping), because FCL's per-triangle EPA gives
///                   sideways normals and depths up to a triangle's size (measured). Known gap:
///                   FCL's BVH does not report a round end (capsule tip) exactly touching a
///                   triangle, so the margin is not honoured there.
///
/// Where a contact point is: midway between the two surfaces along the normal, so it does not
/// depend on which body is A. Points closer than `merge_distance` are merged (the deepest
/// kept); FCL's mesh contacts otherwise repeat a corner once per triangle pair.
///
/// Surfaces within `margin` of each other count as touching and give contacts of depth 0, so
/// that a body resting exactly on another is seen (and round-off does not make contacts
/// flicker). With a `manifold_reach`, a pair that touches also reports the other points of its
/// touching features (a face's corners, a clipped polygon's vertices) up to that far apart,
/// with their gap as the separation: the world's speculative contacts for resting faces.
///
/// This header is the dispatch: which routine a pair goes to, the FCL paths, and what every
/// path ends with. The routines of the shape pairs are in headers of their own, included here:
/// primitive_contacts.hpp (the round shapes, sphere-box, sphere-polyhedron),
/// half_space_contacts.hpp, mesh_contacts.hpp (non-convex meshes), and box_box.hpp; the options
/// are in contact_options.hpp, the Sink the routines write through in contact_sink.hpp.

#include <algorithm>
#include <cmath>
#include <vector>

#include "rigid/collision/box_box.hpp"
#include "rigid/collision/collider.hpp"
#include "rigid/collision/contact_options.hpp"
#include "rigid/collision/contact_sink.hpp"
#include "rigid/collision/half_space_contacts.hpp"
#include "rigid/collision/manifold.hpp"
#include "rigid/collision/mesh_contacts.hpp"
#include "rigid/collision/primitive_contacts.hpp"

namespace rigid {

namespace detail {

// Merges the contacts out[first..] closer than tol to each other (keeps the deepest).
template <Scalar T>
void merge_close(std::vector<Contact<T>>& out, std::size_t first, T tol) {
  const T tol2 = tol * tol;
  std::size_t kept = first;
  for (std::size_t i = first; i < out.size(); ++i) {
    bool merged = false;
    for (std::size_t j = first; j < kept; ++j) {
      if ((out[j].point_world - out[i].point_world).squaredNorm() <= tol2) {
        if (out[i].depth > out[j].depth) out[j] = out[i];
        merged = true;
        break;
      }
    }
    if (!merged) out[kept++] = out[i];
  }
  out.resize(kept);
}

// Kernels written for (X, Y); tries (A, B), then (B, A) with the sink flipped.
template <Scalar T>
bool analytic(const Shape<T>& a, const Pose<T>& pa, const Shape<T>& b, const Pose<T>& pb, bool convex_b,
              int rim_points, Sink<T>& sink) {
  if (const auto* hb = std::get_if<HalfSpace<T>>(&b)) {
    if (std::holds_alternative<HalfSpace<T>>(a)) return true;  // two static infinite solids: nothing
    against_half_space(a, pa, *hb, pb, rim_points, sink);
    return true;
  }
  const auto* sa = std::get_if<Sphere<T>>(&a);
  const auto* ca = std::get_if<Capsule<T>>(&a);
  if (sa) {
    if (const auto* sb = std::get_if<Sphere<T>>(&b)) return balls(pa.position, sa->radius, pb.position, sb->radius, sink), true;
    if (const auto* bb = std::get_if<Box<T>>(&b)) return sphere_box(*sa, pa, *bb, pb, sink), true;
    if (const auto* cb = std::get_if<Capsule<T>>(&b)) return sphere_capsule(*sa, pa, *cb, pb, sink), true;
    if (const auto* hb = std::get_if<ConvexHull<T>>(&b))
      return sphere_polyhedron(*sa, pa, hb->data->vertices, hb->data->triangles, pb, sink), true;
    if (const auto* mb = std::get_if<Mesh<T>>(&b); mb && convex_b)
      return sphere_polyhedron(*sa, pa, mb->data->vertices, mb->data->triangles, pb, sink), true;
  }
  if (ca) {
    if (const auto* cb = std::get_if<Capsule<T>>(&b)) return capsule_capsule(*ca, pa, *cb, pb, sink), true;
  }
  return false;
}

// A convex pair through FCL (GJK/EPA, libccd; FCL's own box-box): FCL's deepest normal, or the
// nearest points' direction when FCL reports nothing but GJK puts them within the margin, then
// the manifold clipped around it (manifold.hpp) in place of FCL's points.
template <Scalar T>
void fcl_convex_contacts(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b, const Pose<T>& pb,
                         BodyIndex id_b, std::vector<Contact<T>>& out, const ContactOptions<T>& options, Sink<T>& sink) {
  const std::size_t first = out.size();
  if (fcl_contacts(a, pa, id_a, b, pb, id_b, out) == 0 && options.margin > T(0) && a.convex() && b.convex())
    fcl_margin_contact(a, pa, id_a, b, pb, id_b, double(options.margin), out);
  const ShapeKind ka = a.kind(), kb = b.kind();
  if (out.size() > first && a.convex() && b.convex() && ka != ShapeKind::sphere && kb != ShapeKind::sphere) {
    // Replace GJK/EPA's single point by the clipped manifold around its normal.
    const auto deepest = std::max_element(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                                          [](const Contact<T>& x, const Contact<T>& y) { return x.depth < y.depth; });
    const Contact<T> reference = *deepest;
    const std::size_t fcl_end = out.size();
    sink.flip = false;
    const bool clipped = clip_manifold(a.shape(), pa, b.shape(), pb, reference.normal_world, options.margin,
                                       options.manifold_reach, options.cylinder_rim_points, [&](const Vec3<T>& p, T depth) {
                                         sink.emit(p, reference.normal_world, depth);
                                       });
    if (clipped) out.erase(out.begin() + static_cast<std::ptrdiff_t>(first), out.begin() + static_cast<std::ptrdiff_t>(fcl_end));
    else out.resize(fcl_end);
  }
}

// Box A against box B in closed form (box_box.hpp); false when it leaves the pair to FCL (boxes
// apart within the margin whose nearest features are not a face over a face or crossing edges).
template <Scalar T>
bool box_box(const Box<T>& a, const Pose<T>& pa, const Box<T>& b, const Pose<T>& pb, Sink<T>& sink) {
  BoxBoxManifold<T> m;
  const BoxBoxStatus status = box_box_manifold(a, pa, b, pb, sink.margin, sink.reach, m);
  if (status == BoxBoxStatus::undecided) return false;
  sink.flip = false;
  for (int i = 0; i < m.count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    sink.emit(m.points[k], m.normal, -m.separations[k], m.features[k]);
  }
  return true;
}

// What every path ends with: nothing non-finite leaves the narrow phase, whatever the source,
// and contacts closer than the merge distance are one.
template <Scalar T>
std::size_t finish_contacts(std::vector<Contact<T>>& out, std::size_t first, const ContactOptions<T>& options) {
  out.erase(std::remove_if(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                           [](const Contact<T>& c) {
                             return !c.point_world.allFinite() || !c.normal_world.allFinite() || !std::isfinite(c.depth);
                           }),
            out.end());
  merge_close(out, first, options.merge_distance);
  return out.size() - first;
}

/// The narrow phase of a convex pair through FCL and the clipped manifold, as box-box went
/// before box_box.hpp: kept for the benchmark and the tests that compare the two. Poses valid.
template <Scalar T>
std::size_t append_contacts_fcl(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                                const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                                const ContactOptions<T>& options = {}) {
  require_valid(options);
  const std::size_t first = out.size();
  Sink<T> sink{out, id_a, id_b, options.margin, options.manifold_reach};
  fcl_convex_contacts(a, pa, id_a, b, pb, id_b, out, options, sink);
  return finish_contacts(out, first, options);
}

// The narrow phase of a compound pair (compound_contacts.hpp, included at the end).
template <Scalar T>
std::size_t compound_contacts(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                              const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                              const ContactOptions<T>& options);

}  // namespace detail

/// append_contacts for a caller whose poses are valid by construction (the world's: its states
/// are checked when set and after every step): the two pose checks, 5 % of a 1 000-sphere pile's
/// step, become debug asserts. Ids and options are still checked.
template <Scalar T>
std::size_t append_contacts_at_valid_poses(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                                           const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                                           const ContactOptions<T>& options = {}) {
  if (id_a == id_b) throw InvalidArgument(detail::concat("contacts of body ", id_a, " with itself were asked for"));
  RIGID_ASSERT(pa.all_finite() && orthonormality_error(pa.rotation) <= T(1e-3));
  RIGID_ASSERT(pb.all_finite() && orthonormality_error(pb.rotation) <= T(1e-3));
  require_valid(options);
  if (a.compound() || b.compound()) return detail::compound_contacts(a, pa, id_a, b, pb, id_b, out, options);
  const std::size_t first = out.size();
  detail::Sink<T> sink{out, id_a, id_b, options.margin, options.manifold_reach};
  const auto* box_a = std::get_if<Box<T>>(&a.shape());
  const auto* box_b = std::get_if<Box<T>>(&b.shape());
  bool done = box_a && box_b && detail::box_box(*box_a, pa, *box_b, pb, sink);
  if (!done) done = detail::analytic(a.shape(), pa, b.shape(), pb, b.convex(), options.cylinder_rim_points, sink);
  if (!done) {
    sink.flip = true;
    done = detail::analytic(b.shape(), pb, a.shape(), pa, a.convex(), options.cylinder_rim_points, sink);
  }
  const auto* sphere_a = std::get_if<Sphere<T>>(&a.shape());
  const auto* sphere_b = std::get_if<Sphere<T>>(&b.shape());
  const auto* mesh_a = std::get_if<Mesh<T>>(&a.shape());
  const auto* mesh_b = std::get_if<Mesh<T>>(&b.shape());
  if (!done && ((sphere_a && mesh_b && !b.convex()) || (sphere_b && mesh_a && !a.convex()))) {
    // FCL's BVH finds the triangles; the contacts are computed here.
    thread_local std::vector<std::pair<int, int>> pairs;
    thread_local std::vector<std::uint32_t> triangles;
    pairs.clear();
    triangles.clear();
    detail::fcl_primitive_pairs(a, pa, b, pb, pairs);
    for (const auto& [ta, tb] : pairs) {
      const int t = sphere_a ? tb : ta;
      if (t >= 0) triangles.push_back(static_cast<std::uint32_t>(t));
    }
    sink.flip = sphere_b != nullptr;
    if (sphere_a) detail::sphere_mesh(*sphere_a, pa, *mesh_b, pb, triangles, sink);
    else detail::sphere_mesh(*sphere_b, pb, *mesh_a, pa, triangles, sink);
    done = true;
  }
  if (!done && (!a.convex() || !b.convex())) {
    // A non-convex mesh: contacts triangle by triangle, against each triangle's own plane.
    thread_local std::vector<std::pair<int, int>> pairs;
    pairs.clear();
    // FCL's BVH: the triangles that cross the other body (or, for two meshes, the
    // triangle pairs that cross each other).
    detail::fcl_primitive_pairs(a, pa, b, pb, pairs);
    if (a.convex() || b.convex()) {
      // Widen by the triangles around each crossing one (see Collider::neighbours).
      const Collider<T>& m = a.convex() ? b : a;
      thread_local std::vector<int> triangles;
      triangles.clear();
      for (const auto& [ia, ib] : pairs) {
        const int t = a.convex() ? ib : ia;
        if (t < 0) continue;
        const auto [first_n, last_n] = m.neighbours(t);
        triangles.insert(triangles.end(), first_n, last_n);
      }
      std::sort(triangles.begin(), triangles.end());
      triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
      pairs.clear();
      for (const int t : triangles) pairs.emplace_back(a.convex() ? -1 : t, a.convex() ? t : -1);
    }
    detail::mesh_contacts(a, pa, b, pb, pairs, options, sink);
    done = true;
  }
  if (!done) detail::fcl_convex_contacts(a, pa, id_a, b, pb, id_b, out, options, sink);
  return detail::finish_contacts(out, first, options);
}

/// Appends the contacts of body A (collider a at pose pa, world frame) with body B to `out`
/// (normal_world from B towards A, depth >= 0) and returns how many it appended. `out` is the
/// caller's, reused across calls: nothing is allocated once it has grown. Throws
/// InvalidArgument for A == B, a non-finite or non-rotation pose, or a negative or non-finite
/// margin or merge distance, before anything is appended.
template <Scalar T>
std::size_t append_contacts(const Collider<T>& a, const Pose<T>& pa, BodyIndex id_a, const Collider<T>& b,
                            const Pose<T>& pb, BodyIndex id_b, std::vector<Contact<T>>& out,
                            const ContactOptions<T>& options = {}) {
  if (id_a == id_b) throw InvalidArgument(detail::concat("contacts of body ", id_a, " with itself were asked for"));
  require_valid_pose(pa, "pose of body A");
  require_valid_pose(pb, "pose of body B");
  return append_contacts_at_valid_poses(a, pa, id_a, b, pb, id_b, out, options);
}

/// Convenience: the contact set as a new vector (allocates; for tests and one-off queries).
template <Scalar T>
[[nodiscard]] std::vector<Contact<T>> contacts(const Collider<T>& a, const Pose<T>& pa, const Collider<T>& b,
                                               const Pose<T>& pb, BodyIndex id_a = 0, BodyIndex id_b = 1,
                                               const ContactOptions<T>& options = {}) {
  std::vector<Contact<T>> out;
  append_contacts(a, pa, id_a, b, pb, id_b, out, options);
  return out;
}

}  // namespace rigid

#include "rigid/collision/compound_contacts.hpp"  // after append_contacts_at_valid_poses, which it calls
