#pragma once
// What the stress scenarios share: how much work they do in this build, and the one-line
// summary each prints of the figure it measured against its criterion.
//
// Every scenario runs at the size its criterion is stated for in an optimised build and on
// fewer steps in an unoptimised one (run_size.hpp); each summary line says which size it ran.

#include <cstdio>
#include <string>

#include "run_size.hpp"

namespace rigid::stress {

using testing::full_size;
using testing::scaled;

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
