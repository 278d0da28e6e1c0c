#pragma once
/// @file
/// The library's exceptions and its three tiers of checks:
///   RIGID_ASSERT  internal invariants, debug builds only;
///   RIGID_CHECK   cheap checks of states that cannot happen, always on (throws LogicError);
///   throw InvalidArgument / NumericalError  for bad user input and blown-up states.
/// Every message names the value that was wrong.

#include <cassert>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rigid {

/// The base of everything rigid throws, so a caller can catch the library's errors alone.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A caller passed something unusable: a non-positive mass, a step h <= 0, a mesh with a hole.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A computation produced a non-finite value; the state it would have changed is untouched.
class NumericalError : public Error {
 public:
  using Error::Error;
};

/// An internal invariant failed: a bug in rigid, not in the caller's input.
class LogicError : public Error {
 public:
  using Error::Error;
};

namespace detail {
template <typename... Parts>
[[nodiscard]] std::string concat(const Parts&... parts) {
  std::ostringstream out;
  out.precision(17);
  (out << ... << parts);
  return out.str();
}
}  // namespace detail

}  // namespace rigid

/// An internal invariant, checked in debug builds only (assert).
#define RIGID_ASSERT(condition) assert(condition)

/// @def RIGID_COLD
/// On a function that only runs when something went wrong (it builds a message and throws):
/// kept out of line, so the check that calls it stays small enough to inline into a step.
#if defined(__GNUC__) || defined(__clang__)
#define RIGID_COLD __attribute__((cold, noinline))
#else
#define RIGID_COLD
#endif

/// A cheap check of a state that cannot happen, always on: throws LogicError naming the
/// condition and the values given after it.
#define RIGID_CHECK(condition, ...)                                                    \
  do {                                                                                 \
    if (!(condition))                                                                  \
      throw ::rigid::LogicError(::rigid::detail::concat("rigid internal check failed: ", \
                                                        #condition, ": ", __VA_ARGS__)); \
  } while (false)
