#pragma once
/// @file
/// A stable sort by a small integer key (a contact level, a colour) in linear time: what the
/// solver uses to lay out manifolds level by level without a comparison sort.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rigid {

/// Writes to `out` the items item(0), ..., item(n - 1) whose key(item) is >= 0, ordered by key
/// and in their given order within a key: what a stable sort by key of the kept items gives.
/// Keys are small integers (the passes cost n and the largest key); a negative key leaves the
/// item out. `counts` is scratch; neither vector allocates once it has grown.
template <typename Item, typename Key>
void stable_counting_sort(std::size_t n, Item&& item, Key&& key, std::vector<std::uint32_t>& counts,
                          std::vector<std::uint32_t>& out) {
  int largest = -1;
  for (std::size_t i = 0; i < n; ++i) largest = std::max(largest, static_cast<int>(key(item(i))));
  counts.assign(static_cast<std::size_t>(largest + 2), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int k = key(item(i));
    if (k >= 0) ++counts[static_cast<std::size_t>(k) + 1];
  }
  for (std::size_t k = 1; k < counts.size(); ++k) counts[k] += counts[k - 1];
  out.resize(counts.back());
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = item(i);
    const int k = key(x);
    if (k >= 0) out[counts[static_cast<std::size_t>(k)]++] = static_cast<std::uint32_t>(x);
  }
}

}  // namespace rigid
