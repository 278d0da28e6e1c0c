#pragma once
// How much work a long-running test does in this build. The release build runs every test at
// the size its criterion is stated for. An unoptimised build (the -O0 AddressSanitizer + UBSan
// one is ~30x slower) runs the same code paths with the same criteria on fewer steps: there
// the point is memory and undefined-behaviour checking, and the CI budget would not hold the
// full runs; so does the ThreadSanitizer build. A test that scales itself says so in its output or its CAPTURE.

namespace rigid::testing {

// GCC names the sanitizers by macros, clang by __has_feature (clang 14 has no
// __SANITIZE_THREAD__); ThreadSanitizer's build (-O1) is some 10x slower than release.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RIGID_TESTS_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RIGID_TESTS_SANITIZED 1
#endif
#endif

#if defined(__OPTIMIZE__) && !defined(RIGID_TESTS_SANITIZED)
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
