#pragma once
// How much work a long-running test does in this build. The release build runs every test at
// the size its criterion is stated for. An unoptimised build (the -O0 AddressSanitizer + UBSan
// one is ~30x slower) runs the same code paths with the same criteria on fewer steps: there
// the point is memory and undefined-behaviour checking, and the CI budget would not hold the
// full runs. A test that scales itself says so in its output or its CAPTURE.

namespace rigid::testing {

#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
inline constexpr bool full_size = true;
#else
inline constexpr bool full_size = false;
#endif

// n in an optimised build, the reduced n otherwise.
template <typename N>
constexpr N scaled(N full, N reduced) {
  return full_size ? full : reduced;
}

}  // namespace rigid::testing
