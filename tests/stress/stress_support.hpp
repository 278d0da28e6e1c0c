#pragma once
// What the stress scenarios share: how much work they do in this build, and the one-line
// summary each prints of the figure it measured against its criterion.
//
// The release build runs every scenario at the size its criterion is stated for. An
// unoptimised build (the -O0 AddressSanitizer + UBSan one is ~30x slower) runs the same
// scenarios with the same criteria on fewer steps: there the point is memory and
// undefined-behaviour checking of the same code paths, and the CI budget would not hold the
// full runs. Each summary line says which size it ran.

#include <cstdio>
#include <string>

namespace rigid::stress {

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

// "[stress] <scenario>: <figure> (criterion: <criterion>) [full|reduced size]" on stdout, so
// `ctest -L stress -V` (or the test log) shows every measured figure next to its bound.
inline void summary(const std::string& scenario, const std::string& figure, const std::string& criterion) {
  std::printf("[stress] %s: %s (criterion: %s) [%s size]\n", scenario.c_str(), figure.c_str(), criterion.c_str(),
              full_size ? "full" : "reduced");
  std::fflush(stdout);
}

// A number for a summary line, in %.3g.
inline std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace rigid::stress
