#pragma once
/// @file
/// The detector of a world without collision: bodies fly freely. It is the default, so a
/// World<T> compiles and runs with rigid::core alone (no FCL headers anywhere).
///
/// A detector is any type with
///
///     static constexpr bool enabled;                         // false: detection is skipped
///     void add(BodyIndex, const Shape<T>&);                     // a body with a shape was added
///     std::size_t append(BodyIndex a, const Pose<T>& pa, BodyIndex b, const Pose<T>& pb,
///                        std::vector<Contact<T>>& out);      // the pair's contacts, n from b to a
///
/// and, where enabled, the same append with the pair's contact margin and manifold reach (m)
/// after `out` (FclDetector). A detector whose append() may run for several pairs at once
/// (on the world's executor, world/executor.hpp) says so with
///
///     static constexpr bool concurrent = true;               // absent or false: one pair at a time

#include <cstddef>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/collision/shapes.hpp"

namespace rigid {

/// The default detector: no contacts, detection skipped.
template <Scalar T>
struct NoContacts {
  static constexpr bool enabled = false;  ///< false: the world skips detection
  /// Nothing to build for a shape.
  void add(BodyIndex, const Shape<T>&) {}
  /// Nothing to free.
  void remove(BodyIndex) {}
  /// No contacts: appends nothing, returns 0.
  template <typename Pose>
  std::size_t append(BodyIndex, const Pose&, BodyIndex, const Pose&, std::vector<Contact<T>>&) {
    return 0;
  }
};

}  // namespace rigid
