#pragma once
/// @file
/// Local numbers 0 .. m-1 for the m bodies a pass of the step reaches, in the order it reaches
/// them, so that its arrays are sized by what it touches, not by the world (contact levels,
/// sleep islands). A rule shared by stages/contact_levels.hpp and stages/sleep.hpp.

#include <cstdint>
#include <vector>

#include "rigid/collision/contact.hpp"

namespace rigid::stages {

/// The numbering: begin(), number() each body reached, then clear() before the next pass.
class LocalNumbers {
 public:
  static constexpr std::uint32_t none = 0xffffffffu;  ///< a body not reached

  /// A pass over a world of `slots` body slots begins (nothing numbered).
  void begin(std::size_t slots) {
    if (local_.size() < slots) local_.resize(slots, none);
  }
  /// Body i's local number, given it now if it has none.
  std::uint32_t number(BodyIndex i) {
    if (local_[i] == none) {
      local_[i] = static_cast<std::uint32_t>(bodies_.size());
      bodies_.push_back(i);
    }
    return local_[i];
  }
  /// Body i's local number (it was numbered).
  [[nodiscard]] std::uint32_t operator[](BodyIndex i) const { return local_[i]; }
  /// The bodies by local number.
  [[nodiscard]] const std::vector<BodyIndex>& bodies() const { return bodies_; }
  /// How many bodies are numbered.
  [[nodiscard]] std::size_t size() const { return bodies_.size(); }
  /// Forgets the numbers (O(bodies numbered)).
  void clear() {
    for (const BodyIndex i : bodies_) local_[i] = none;
    bodies_.clear();
  }

 private:
  std::vector<std::uint32_t> local_;  // by body index
  std::vector<BodyIndex> bodies_;     // by local number
};

}  // namespace rigid::stages
