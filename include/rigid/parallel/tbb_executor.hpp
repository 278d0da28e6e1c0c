#pragma once
/// @file
/// An Executor (rigid/world/executor.hpp) on oneTBB: the world's tasks run in a task arena of a
/// fixed number of threads. Needs the rigid::parallel target (oneTBB, Debian: libtbb-dev).
///
///     rigid::TbbExecutor pool(4);   // at most 4 threads, the caller's among them
///     world.set_executor(pool);     // pool must outlive the world's use of it
///
/// The results do not depend on the thread count (the world's promise, executor.hpp); the
/// arena only bounds how many threads share the work.

#include <cstddef>
#include <stdexcept>
#include <string>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "rigid/error.hpp"
#include "rigid/world/executor.hpp"

namespace rigid {

/// The Executor concept on a oneTBB task arena of `threads` threads.
class TbbExecutor {
 public:
  /// As many threads as oneTBB finds cores for.
  TbbExecutor() : TbbExecutor(static_cast<std::size_t>(oneapi::tbb::info::default_concurrency())) {}
  /// At most `threads` threads (>= 1; InvalidArgument otherwise, naming the value).
  explicit TbbExecutor(std::size_t threads) : arena_(checked(threads)), threads_(threads) {}

  /// The arena's thread count.
  [[nodiscard]] std::size_t concurrency() const noexcept { return threads_; }

  /// task(k) for k in [0, n) on the arena's threads; returns when all have returned.
  void run(std::size_t n, TaskRef task) {
    if (n == 0) return;
    if (n == 1 || threads_ == 1) {
      SerialExecutor::run(n, task);
      return;
    }
    arena_.execute([&] {
      oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, n, 1),
                                [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t k = r.begin(); k != r.end(); ++k) task(k);
                                });
    });
  }

 private:
  static int checked(std::size_t threads) {
    if (threads < 1 || threads > 4096)
      throw InvalidArgument("TbbExecutor: the thread count must be in [1, 4096], got " + std::to_string(threads));
    return static_cast<int>(threads);
  }

  oneapi::tbb::task_arena arena_;
  std::size_t threads_;
};

static_assert(Executor<TbbExecutor>);

}  // namespace rigid
