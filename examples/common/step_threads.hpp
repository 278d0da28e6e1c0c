#pragma once
// --threads N of the examples that step a world (pile, stack, bounce): the option, the refusal
// of N > 1 in a build without oneTBB (no rigid::parallel), and the TbbExecutor the world runs on.

#include <cstddef>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#ifdef RIGID_EXAMPLES_HAVE_TBB
#include "rigid/parallel/tbb_executor.hpp"
#endif

namespace rigid::examples {

// Adds --threads (1..256, default 1) bound to `threads`.
inline void add_threads_option(CLI::App& app, int& threads) {
  app.add_option("--threads", threads, "threads of the step (default 1; above 1 needs oneTBB)")->check(CLI::Range(1, 256));
}

// False (after saying why on stderr) when `threads` > 1 cannot run in this build.
inline bool threads_available(const std::string& program, int threads) {
#ifndef RIGID_EXAMPLES_HAVE_TBB
  if (threads > 1) {
    std::cerr << program << ": --threads " << threads << " needs oneTBB, and this " << program
              << " was built without it (no rigid::parallel; Debian: libtbb-dev); only --threads 1 runs\n";
    return false;
  }
#else
  (void)program, (void)threads;
#endif
  return true;
}

// The pool of --threads N (none for 1: the world's serial default). Make it before the world
// and keep it while the world steps.
class StepThreads {
 public:
  explicit StepThreads(int threads) {
#ifdef RIGID_EXAMPLES_HAVE_TBB
    if (threads > 1) pool_.emplace(static_cast<std::size_t>(threads));
#else
    (void)threads;
#endif
  }
  // Hands the world the pool, if there is one.
  template <typename W>
  void use(W& world) {
#ifdef RIGID_EXAMPLES_HAVE_TBB
    if (pool_) world.set_executor(*pool_);
#else
    (void)world;
#endif
  }

 private:
#ifdef RIGID_EXAMPLES_HAVE_TBB
  std::optional<TbbExecutor> pool_;
#endif
};

}  // namespace rigid::examples
