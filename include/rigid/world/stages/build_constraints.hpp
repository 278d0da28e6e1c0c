#pragma once
/// @file
/// Stage 2 of the step: this step's contact constraints from the narrow phase's contacts,
/// each anchored on its bodies and given the impulses of its match in last step's constraints
/// (warm starting), and the static friction anchors of the pairs that stick.
///
/// In:  the contacts (stages/narrow_phase.hpp), the bodies, last step's constraints (cache()).
/// Out: constraints(), in the contacts' order (sorted by pair), impulses inherited; after the
///      solve, commit() makes them the cache the next step matches against.
///
/// Matching is by pair, then by the narrow phase's feature key (Contact::feature: the same
/// pair of features, a persistent manifold point), or for an unkeyed point by distance (the
/// first unused point of the pair whose anchor on A lies within warm_start_distance), with a
/// normal within 26 degrees; friction belongs to the pair and goes to its first constraint.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/collision/manifold.hpp"
#include "rigid/inlining.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/response/material.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/executor.hpp"
#include "rigid/world/settings.hpp"

namespace rigid::stages {

/// Stage 2 (the file comment): this step's constraints and the cache of last step's.
template <Scalar T>
class ContactCache {
 public:
  /// Room for this many contacts, so that a step does not allocate.
  void reserve(std::size_t contacts) {
    constraints_.reserve(contacts);
    cache_.reserve(contacts);
  }

  /// This step's constraints from the contacts `found` (sorted by pair), each anchored on its
  /// bodies and inheriting the impulses of its match in last step's constraints.
  /// The pairs are shared out on ex in ranges of whole pairs (a pair's points share its cached
  /// points): the constraints are the same for any split.
  void build(const std::vector<Contact<T>>& found, const BodyStore<T>& store, const WorldSettings<T>& settings,
             const ExecutorRef& ex = {}) {
    // Not cleared first: a constraint kept from two steps ago is overwritten field by field in
    // build_point, where value-initialising ~1 kB a point cost ~5 % of an awake box pile's step.
    constraints_.resize(found.size());
    used_.assign(cache_.size(), 0);
    const auto same_pair = [&](std::size_t i, std::size_t j) {
      return found[i].body_a == found[j].body_a && found[i].body_b == found[j].body_b;
    };
    detail::for_each_range(ex, found.size(), 256, [&](std::size_t first, std::size_t last) {
      // The range takes the pairs that start in it, whole.
      while (first > 0 && first < found.size() && same_pair(first, first - 1)) ++first;
      while (last < found.size() && same_pair(last, last - 1)) ++last;
      if (first >= last) return;
      // cache_ is sorted by pair: the first cached point of the range's first pair.
      std::size_t old = std::size_t(
          std::lower_bound(cache_.begin(), cache_.end(), found[first],
                           [](const ContactConstraint<T>& c, const Contact<T>& k) {
                             return c.a < k.body_a || (c.a == k.body_a && c.b < k.body_b);
                           }) -
          cache_.begin());
      for (std::size_t i = first; i < last; ++i) build_point(found, i, old, store, settings);
    });
  }

 private:
  // Constraint i from contact i; `old` walks the cache along with the contacts.
  RIGID_KERNEL void build_point(const std::vector<Contact<T>>& found, std::size_t i, std::size_t& old, const BodyStore<T>& store,
                   const WorldSettings<T>& settings) {
    {
      const Contact<T>& k = found[i];
      ContactConstraint<T>& c = constraints_[i];
      c.a = k.body_a;
      c.b = k.body_b;
      c.n = k.normal_world;
      c.feature = k.feature;
      // The two surface points, s/2 either side of the midpoint along n (s = -d when they
      // overlap: A's deepest point lies d/2 behind the midpoint). A detector that fills in only
      // the depth gets s = -depth.
      const T sep = k.depth > T(0) ? -k.depth : k.separation;
      c.separation = sep;
      const Vec3<T> pa = k.point_world + T(0.5) * sep * k.normal_world;
      const Vec3<T> pb = k.point_world - T(0.5) * sep * k.normal_world;
      anchor(store, c.a, pa, Vec3<T>(-k.normal_world), c.local_a, c.round_a, c.rim_a);
      anchor(store, c.b, pb, k.normal_world, c.local_b, c.round_b, c.rim_b);
      c.friction = combine_friction(store.records[c.a].material, store.records[c.b].material);
      c.restitution = combine_restitution(store.records[c.a].material, store.records[c.b].material);
      // What the match below and the solver's prepare passes do not always write: the impulses
      // start at 0, the pair unanchored with no friction target. The rest is written by
      // ContactSolver::prepare_point and prepare_friction for every point.
      c.impulse_n = c.impulse_t1 = c.impulse_t2 = c.impulse_twist = T(0);
      c.bias_t1 = c.bias_t2 = T(0);
      c.anchored = false;
      if (settings.warm_starting) {
        // cache_ and contacts_ are both sorted by pair: walk them together.
        while (old < cache_.size() && (cache_[old].a < c.a || (cache_[old].a == c.a && cache_[old].b < c.b))) ++old;
        // A point the narrow phase keys by its features inherits from last step's point of the
        // same key, however far the features carried it; an unkeyed point (0: FCL's paths, a
        // mesh) from the first unused one within warm_start_distance.
        const T r2 = settings.warm_start_distance * settings.warm_start_distance;
        for (std::size_t j = old; j < cache_.size() && cache_[j].a == c.a && cache_[j].b == c.b; ++j) {
          if (used_[j] || !(cache_[j].n.dot(c.n) > T(0.9))) continue;
          const bool same = c.feature != 0 ? cache_[j].feature == c.feature
                                           : cache_[j].feature == 0 && (cache_[j].local_a - c.local_a).squaredNorm() <= r2;
          if (same) {
            used_[j] = 1;
            c.impulse_n = cache_[j].impulse_n;
            break;
          }
        }
        // Friction belongs to the pair, not to a point: a manifold carries it on whichever
        // constraint comes first in its run (prepare_friction), and the narrow phase need not
        // list the points in last step's order. The first constraint of the run inherits the
        // pair's whole friction impulse, the others none.
        const bool first_of_pair = i == 0 || found[i - 1].body_a != c.a || found[i - 1].body_b != c.b;
        if (first_of_pair && c.friction > T(0)) {
          T normal_sum = 0;
          for (std::size_t j = old; j < cache_.size() && cache_[j].a == c.a && cache_[j].b == c.b; ++j) {
            normal_sum += cache_[j].impulse_n;
            if (cache_[j].n.dot(c.n) > T(0.9)) {
              c.impulse_t1 += cache_[j].impulse_t1;
              c.impulse_t2 += cache_[j].impulse_t2;
              c.impulse_twist += cache_[j].impulse_twist;
            }
          }
          // The anchor survives while the pair stuck last step: the friction of last step's
          // carrier (the pair's first constraint) inside the disc, with a 5 % band so that
          // round-off at the edge does not count as sticking.
          if (old < cache_.size() && cache_[old].a == c.a && cache_[old].b == c.b && cache_[old].anchored &&
              std::hypot(cache_[old].impulse_t1, cache_[old].impulse_t2) < T(0.95) * c.friction * normal_sum) {
            c.anchored = true;
            c.anchor_a = cache_[old].anchor_a;
            c.anchor_b = cache_[old].anchor_b;
          }
        }
      }
    }
  }

 public:
  /// The friction rows' targets from the static friction anchors (WorldSettings::
  /// friction_anchor_distance), on the constraint that carries each pair's friction (`starts`:
  /// the manifolds' first constraints); a pair without a live anchor gets one at its friction
  /// point, target 0. Call after ContactSolver::prepare_friction.
  RIGID_KERNEL void anchor_friction(const std::vector<SolverBody<T>>& bodies, const std::vector<std::uint32_t>& starts,
                      const WorldSettings<T>& settings, T h) {
    if (!(settings.friction_anchor_distance > T(0))) return;
    const T rate = settings.solver.baumgarte / h;
    for (std::size_t m = 0; m + 1 < starts.size(); ++m) {
      ContactConstraint<T>& c = constraints_[starts[m]];
      if (!(c.friction > T(0))) continue;
      const SolverBody<T>& A = bodies[c.a];
      const SolverBody<T>& B = bodies[c.b];
      const Vec3<T> p = A.x + (c.central ? c.rca : c.ra);
      const Vec3<T> on_a = A.R.transpose() * (p - A.x), on_b = B.R.transpose() * (p - B.x);
      // A single contact point (a round body) keeps its anchor while the material points stay
      // under it: a rolling body moves the contact across both surfaces without slip, and its
      // anchor must go. A manifold's friction point jumps when its points change (a point
      // turns speculative, the clipped polygon gains a vertex), so there only the offset
      // counts; a box that tips moves its anchor sideways and loses it that way.
      const T limit2 = settings.friction_anchor_distance * settings.friction_anchor_distance;
      // A round surface's manifold (a cylinder or a capsule lying on its side) rolls as a
      // single point does.
      const bool rolls = !c.central || c.round_a > T(0) || c.round_b > T(0);
      const bool rolled = rolls && ((on_a - c.anchor_a).squaredNorm() > limit2 ||
                                    (on_b - c.anchor_b).squaredNorm() > limit2);
      if (c.anchored && !rolled) {
        const Vec3<T> d = (A.x + A.R * c.anchor_a) - (B.x + B.R * c.anchor_b);
        const Vec3<T> dt = d - c.n.dot(d) * c.n;
        if (dt.squaredNorm() <= limit2) {
          c.bias_t1 = -rate * dt.dot(c.t1);
          c.bias_t2 = -rate * dt.dot(c.t2);
          continue;
        }
      }
      c.anchored = true;
      c.anchor_a = on_a;
      c.anchor_b = on_b;
      c.bias_t1 = c.bias_t2 = T(0);
    }
  }

  /// After a body is moved, its velocity set or its material changed by hand, its pairs start
  /// sticking afresh.
  void drop_anchors(BodyIndex id) {
    for (auto& c : cache_)
      if (c.a == id || c.b == id) c.anchored = false;
  }

  /// A contact's anchor on body i (see ContactConstraint::local_a): the surface point itself,
  /// or for a round surface, whose points under a rolling contact change every step, the core
  /// point under it and the radius: a sphere's centre, a capsule's axis point; a cylinder's axis
  /// point for a contact on its side (the outward normal `out`, from i towards the other body,
  /// orthogonal to the axis) and a cap's centre for one on a rim (out tilted against the axis;
  /// rim = true). A cap lying flat keeps its material points: a flat face does not roll.
  /// Anchored on its material rim points a rolling cylinder measured the lift of the point that
  /// had rolled up, r (1 - cos(w h)), and kept that much penetration under the point that had
  /// rolled down.
  static void anchor(const BodyStore<T>& store, BodyIndex i, const Vec3<T>& surface_world, const Vec3<T>& out, Vec3<T>& local, T& round, bool& rim) {
    const auto& s = store.states[i];
    local = s.orientation.transpose() * (surface_world - s.x_world);
    round = T(0);
    rim = false;
    const auto& shape = store.records[i].shape;
    if (!shape) return;
    if (const auto* sphere = std::get_if<Sphere<T>>(&*shape)) {
      local.setZero();
      round = sphere->radius;
    } else if (const auto* capsule = std::get_if<Capsule<T>>(&*shape)) {
      const T half = T(0.5) * capsule->cylinder_height;  // the axis segment, body z
      local = Vec3<T>(T(0), T(0), std::clamp(local.z(), -half, half));
      round = capsule->radius;
    } else if (const auto* cylinder = std::get_if<Cylinder<T>>(&*shape)) {
      const Vec3<T> out_body = s.orientation.transpose() * out;
      const T half = T(0.5) * cylinder->height;
      const T radial = std::hypot(local.x(), local.y());
      // Only points on the round surface (within round-off of the radius) are re-anchored.
      const T tol = T(1e-6) * (cylinder->radius + half) + T(64) * std::numeric_limits<T>::epsilon() * s.x_world.norm();
      if (!(std::abs(radial - cylinder->radius) <= tol)) return;
      const T sin_tol = detail::feature_sin_tolerance<T>();  // the narrow phase's: a face or a side within it
      const T along = std::abs(out_body.z());
      const T out_radial = std::hypot(out_body.x(), out_body.y());
      const T cos_tol = T(1) - sin_tol * sin_tol / T(2);
      if (along >= cos_tol || !(out_radial > T(0))) return;  // a cap facing the other body
      // A point of the rim polygon the narrow phase adds for a cap (manifold.hpp) is a material
      // point of the cap: only the support point along `out` is the round surface's.
      if ((local.x() * out_body.x() + local.y() * out_body.y()) / (radial * out_radial) < cos_tol) return;
      if (along < sin_tol) {
        local = Vec3<T>(T(0), T(0), std::clamp(local.z(), -half, half));
        round = cylinder->radius;
      } else if (std::abs(std::abs(local.z()) - half) <= tol) {
        local = Vec3<T>(T(0), T(0), local.z() > T(0) ? half : -half);
        round = cylinder->radius;
        rim = true;
      }
    }
  }

  /// Drops every cached constraint of body i (removed: a body that takes its slot must not
  /// inherit its impulses).
  void forget(BodyIndex i) {
    cache_.erase(std::remove_if(cache_.begin(), cache_.end(), [i](const ContactConstraint<T>& c) { return c.a == i || c.b == i; }),
                 cache_.end());
  }

  /// This step's constraints become the cache the next step matches against.
  void commit() { cache_.swap(constraints_); }

  /// This step's constraints (the solver's working set).
  [[nodiscard]] std::vector<ContactConstraint<T>>& constraints() { return constraints_; }
  /// Last step's constraints, with their accumulated impulses (after commit: this step's).
  [[nodiscard]] const std::vector<ContactConstraint<T>>& cache() const { return cache_; }

 private:
  std::vector<ContactConstraint<T>> constraints_, cache_;
  std::vector<unsigned char> used_;
};

}  // namespace rigid::stages
