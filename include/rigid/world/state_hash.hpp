#pragma once
/// @file
/// A fingerprint of a world's state, to show two runs are bit-identical (determinism across
/// runs, builds or thread counts) without comparing every number.

#include <cstdint>
#include <cstring>
#include <string>

#include "rigid/collision/contact.hpp"

namespace rigid {

/// The 64-bit FNV-1a hash of the bytes of every body's x_world, R_wb (row-major), p_world and
/// L_world, each component converted to `double`, in body id order (world.for_each_body).
/// Equal states hash equal; a change of one bit in any component changes the hash (up to FNV's
/// collisions). Works for any world type with for_each_body(f) and state(id).
template <typename W>
[[nodiscard]] std::uint64_t state_hash(const W& world) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64-bit offset basis
  const auto add = [&h](double value) {
    unsigned char bytes[sizeof(double)];
    std::memcpy(bytes, &value, sizeof(double));
    for (const unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;  // FNV-1a 64-bit prime
  };
  world.for_each_body([&](const auto id) {
    const auto& s = world.state(id);
    for (int k = 0; k < 3; ++k) add(static_cast<double>(s.x_world[k]));
    const auto& R = s.orientation;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) add(static_cast<double>(R(r, c)));
    for (int k = 0; k < 3; ++k) add(static_cast<double>(s.p_world[k]));
    for (int k = 0; k < 3; ++k) add(static_cast<double>(s.L_world[k]));
  });
  return h;
}

/// h as 16 lower-case hexadecimal digits, zero-padded (the examples' `state_hash` key).
[[nodiscard]] inline std::string hex16(std::uint64_t h) {
  static constexpr char digits[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = digits[h & 0xf];
  return out;
}

}  // namespace rigid
