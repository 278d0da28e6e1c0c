#pragma once
/// @file
/// The order the contact solve visits its manifolds in, and which of them may be solved at the
/// same time: graph colouring of the contact graph (Box2D v3's constraint graph, Jolt's large
/// island splitter). A colour is a set of manifolds no two of which share a body the solve
/// moves; manifolds of one colour are independent, so they can be solved concurrently, and the
/// colours run one after the other in a fixed order. The schedule depends on the contacts
/// alone (never on the thread count), which is what makes a step bit-identical on any number
/// of threads: Gauss-Seidel over colour 0, then colour 1, ..., is one fixed sweep order.
///
///   in pair order  fewer manifolds than SolverSettings::colouring_min_manifolds: one group,
///                  the manifolds in pair order, solved on the calling thread (a small scene
///                  has nothing to share out, and keeps the sweep order of the serial solver);
///   coloured       greedy colouring in pair order, each manifold into the lowest colour
///                  neither of its moving bodies has yet (immovable bodies, fixed, kinematic
///                  or asleep, are only read, so any number of manifolds of one colour share
///                  them); at most max_colours colours, the manifolds left over in a last
///                  group solved in pair order on the calling thread.
///
/// In:  the constraints, their manifolds (runs of one pair), which bodies move.
/// Out: order (manifold numbers, group by group) and the groups' bounds.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/world/executor.hpp"

namespace rigid::stages {

/// The schedule of the file comment.
class SolveSchedule {
 public:
  /// Colours at most (a 64-bit mask a body); a denser graph sends its rest to the last group.
  static constexpr std::uint32_t max_colours = 48;

  /// Clears the schedule; every body slot below `slots` is free of colours.
  void begin(std::size_t slots) {
    order_.clear();
    groups_.assign(1, 0);
    independent_.clear();
    if (masks_.size() < slots) masks_.resize(slots, 0);
  }

  /// Appends the manifolds ms[0..n) as one group in the order given (not shared out).
  void append_in_order(const std::uint32_t* ms, std::size_t n) {
    if (n == 0) return;
    order_.insert(order_.end(), ms, ms + n);
    close_group(false);
  }

  /// Appends the manifolds ms[0..n) coloured (the file comment): a group a colour, then the
  /// overflow. body_a(m), body_b(m) name manifold m's bodies, moves(i) whether body i is moved
  /// by the solve (its mask is used and then cleared).
  template <typename BodyA, typename BodyB, typename Moves>
  void append_coloured(const std::uint32_t* ms, std::size_t n, BodyA&& body_a, BodyB&& body_b, Moves&& moves) {
    if (n == 0) return;
    colour_.resize(n);
    count_.assign(max_colours + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const BodyIndex a = body_a(ms[k]), b = body_b(ms[k]);
      const bool ma = moves(a), mb = moves(b);
      const std::uint64_t used = (ma ? masks_[a] : 0) | (mb ? masks_[b] : 0);
      const std::uint32_t c = static_cast<std::uint32_t>(std::countr_one(used));
      if (c >= max_colours) {
        colour_[k] = max_colours;  // the overflow
      } else {
        colour_[k] = c;
        const std::uint64_t bit = std::uint64_t(1) << c;
        if (ma) masks_[a] |= bit;
        if (mb) masks_[b] |= bit;
      }
      ++count_[colour_[k]];
    }
    for (std::size_t k = 0; k < n; ++k) masks_[body_a(ms[k])] = 0, masks_[body_b(ms[k])] = 0;
    // A counting sort by colour keeps pair order within each colour.
    const std::size_t base = order_.size();
    order_.resize(base + n);
    starts_.assign(max_colours + 2, 0);
    for (std::uint32_t c = 0; c <= max_colours; ++c) starts_[c + 1] = starts_[c] + count_[c];
    fill_.assign(starts_.begin(), starts_.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order_[base + fill_[colour_[k]]++] = ms[k];
    for (std::uint32_t c = 0; c <= max_colours; ++c) {
      if (count_[c] == 0) continue;
      groups_.push_back(static_cast<std::uint32_t>(base + starts_[c + 1]));
      independent_.push_back(c < max_colours);
    }
  }

  /// The manifolds in solve order.
  [[nodiscard]] const std::vector<std::uint32_t>& order() const { return order_; }
  /// The number of groups.
  [[nodiscard]] std::size_t groups() const { return independent_.size(); }
  /// Group g is order()[first(g), last(g)).
  [[nodiscard]] std::uint32_t first(std::size_t g) const { return groups_[g]; }
  /// One past the end of group g in order().
  [[nodiscard]] std::uint32_t last(std::size_t g) const { return groups_[g + 1]; }
  /// True when group g's manifolds share no moving body (a colour).
  [[nodiscard]] bool independent(std::size_t g) const { return independent_[g] != 0; }

  /// f(k) for every position k in order() of groups [g0, g1) (manifold order()[k]), group
  /// after group: a colour's in blocks of `grain` shared out on ex, the other groups in order
  /// as one block; one call of ex.run() for all (detail::run_stages).
  template <typename F>
  void for_each(const ExecutorRef& ex, std::size_t g0, std::size_t g1, std::size_t grain, F&& f) const {
    detail::run_stages(
        ex, g1 - g0, [&](std::size_t s) { return blocks(g0 + s, grain); },
        [&](std::size_t s, std::size_t b) { run_block(g0 + s, b, grain, f); });
  }
  /// f(k) for every position in order(), group after group (for_each over all groups).
  template <typename F>
  void for_each(const ExecutorRef& ex, std::size_t grain, F&& f) const {
    for_each(ex, 0, groups(), grain, f);
  }

  /// The blocks group g is run in, `grain` manifolds each (one for a group in order).
  [[nodiscard]] std::size_t blocks(std::size_t g, std::size_t grain) const {
    const std::size_t n = groups_[g + 1] - groups_[g];
    if (n == 0) return 0;
    return independent(g) ? (n + grain - 1) / grain : 1;
  }
  /// f(k) for the positions of block b of group g (blocks()).
  template <typename F>
  void run_block(std::size_t g, std::size_t b, std::size_t grain, F&& f) const {
    const std::size_t first = groups_[g], last = groups_[g + 1];
    const std::size_t begin = independent(g) ? first + b * grain : first;
    const std::size_t end = independent(g) ? std::min(last, begin + grain) : last;
    for (std::size_t k = begin; k < end; ++k) f(k);
  }

 private:
  void close_group(bool independent) {
    groups_.push_back(static_cast<std::uint32_t>(order_.size()));
    independent_.push_back(independent);
  }

  std::vector<std::uint32_t> order_, groups_{0};
  std::vector<char> independent_;
  std::vector<std::uint64_t> masks_;              // by body slot: the colours it is in (scratch)
  std::vector<std::uint32_t> colour_, count_, starts_, fill_;  // scratch of append_coloured
};

}  // namespace rigid::stages
