#pragma once
/// @file
/// The collision-enabled detector: the narrow phase of rigid/collision (analytic kernels for
/// spheres, boxes and half-spaces, FCL/libccd for the rest), one Collider per body built once
/// when the body is added. Needs the rigid::collision target. The world does its own broad
/// phase (a dynamic AABB tree, collision/aabb_tree.hpp, with the bodies' filters), so this is only the
/// pair query. The poses it is given are the world's, valid by construction (the world checks
/// states when they are set and after every step), so it skips the narrow phase's pose checks.

#include <memory>
#include <vector>

#include "rigid/collision/narrow_phase.hpp"

namespace rigid {

/// The world's detector with contacts (World's D parameter; the detector interface is in
/// no_contacts.hpp).
template <Scalar T>
class FclDetector {
 public:
  static constexpr bool enabled = true;  ///< true: the world runs detection
  /// true: append() may run for several pairs at once (the colliders are read-only, the narrow
  /// phase's scratch is per thread)
  static constexpr bool concurrent = true;
  /// The narrow phase's default ContactOptions.
  FclDetector() = default;
  /// The narrow phase with these options (the world sets margin and manifold reach per pair).
  explicit FclDetector(ContactOptions<T> options) : options_(options) {}

  /// Builds body id's Collider for its shape (body frame), replacing any it had.
  void add(BodyIndex id, const Shape<T>& shape) {
    if (colliders_.size() <= id) colliders_.resize(id + 1);
    colliders_[id] = std::make_shared<const Collider<T>>(shape);
  }

  /// Frees body id's collider (the body was removed; a body added in its slot brings its own).
  void remove(BodyIndex id) {
    if (id < colliders_.size()) colliders_[id].reset();
  }

  /// Appends the contacts of bodies a and b at poses pa, pb (world) to out, normal from b towards
  /// a, with the options' margin; returns how many.
  std::size_t append(BodyIndex a, const Pose<T>& pa, BodyIndex b, const Pose<T>& pb, std::vector<Contact<T>>& out) {
    return append_contacts_at_valid_poses(*colliders_[a], pa, a, *colliders_[b], pb, b, out, options_);
  }
  /// The same with the pair's own contact margin (the world's speculative distance, m) and
  /// manifold reach (ContactOptions::manifold_reach, m).
  std::size_t append(BodyIndex a, const Pose<T>& pa, BodyIndex b, const Pose<T>& pb, std::vector<Contact<T>>& out, T margin,
                     T reach = T(0)) {
    ContactOptions<T> o = options_;
    o.margin = margin;
    o.manifold_reach = reach;
    return append_contacts_at_valid_poses(*colliders_[a], pa, a, *colliders_[b], pb, b, out, o);
  }

  /// The options every pair is queried with (bar margin and reach).
  [[nodiscard]] const ContactOptions<T>& options() const { return options_; }
  /// Sets the world's WorldSettings::cylinder_rim_points (validated there, 3 to 32).
  void set_cylinder_rim_points(int n) { options_.cylinder_rim_points = n; }

 private:
  ContactOptions<T> options_{};
  std::vector<std::shared_ptr<const Collider<T>>> colliders_;  // by body id
};

}  // namespace rigid
