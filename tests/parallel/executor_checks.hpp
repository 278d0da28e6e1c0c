#pragma once
// Checks of the Executor contract (rigid/world/executor.hpp) that every executor must pass,
// shared by parallel_executors (the serial one, ExecutorRef, a std::thread pool) and
// parallel_tbb (TbbExecutor).

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rigid/world/executor.hpp"

namespace rigid::testing {

// The task counts every test runs: none, one, fewer than, about and far more than the threads.
inline const std::vector<std::size_t> task_counts{0, 1, 2, 7, 1000};

// run(n, task) calls task(k) exactly once for each k in [0, n), never with k >= n, and has
// returned only once every call has (each call is counted before run() returns).
template <typename E>
void check_every_task_runs_once(E& ex) {
  for (const std::size_t n : task_counts) {
    CAPTURE(n);
    std::vector<std::atomic<int>> runs(n);
    std::atomic<std::size_t> out_of_range{0}, calls{0};
    auto task = [&](std::size_t k) {
      if (k >= n) {
        out_of_range.fetch_add(1);
        return;
      }
      runs[k].fetch_add(1);
      calls.fetch_add(1);
    };
    ex.run(n, TaskRef(task));
    CHECK(out_of_range.load() == 0);
    CHECK(calls.load() == n);
    std::size_t wrong = 0;
    for (std::size_t k = 0; k < n; ++k) wrong += runs[k].load() == 1 ? 0 : 1;
    CHECK(wrong == 0);
    // Twice in a row on the same executor: a second batch must not see the first's state.
    for (auto& r : runs) r.store(0);
    calls.store(0);
    ex.run(n, TaskRef(task));
    CHECK(calls.load() == n);
    wrong = 0;
    for (std::size_t k = 0; k < n; ++k) wrong += runs[k].load() == 1 ? 0 : 1;
    CHECK(wrong == 0);
  }
}

// Two tasks that each wait (up to `patience`) for the other to have started: both see the
// other only if they ran at the same time. Serialized, the first gives up after `patience` and
// the check fails instead of the test hanging.
template <typename E>
void check_two_tasks_run_at_once(E& ex, std::chrono::seconds patience = std::chrono::seconds(20)) {
  std::mutex m;
  std::condition_variable cv;
  int started = 0;
  std::atomic<int> met{0};
  auto task = [&](std::size_t) {
    std::unique_lock<std::mutex> lock(m);
    ++started;
    cv.notify_all();
    if (cv.wait_for(lock, patience, [&] { return started == 2; })) met.fetch_add(1);
  };
  ex.run(2, TaskRef(task));
  CHECK(started == 2);
  CHECK(met.load() == 2);
}

// detail::for_each_range on ex: [0, n) covered exactly once by consecutive ranges, every one
// of at least `grain` items but the last, and never more ranges than range_count() says.
inline void check_ranges_cover(const ExecutorRef& ex) {
  for (const std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(7), std::size_t(100),
                              std::size_t(1000), std::size_t(1001)}) {
    for (const std::size_t grain : {std::size_t(0), std::size_t(1), std::size_t(3), std::size_t(16),
                                    std::size_t(64), std::size_t(333), std::size_t(5000)}) {
      CAPTURE(n, grain, ex.concurrency());
      std::mutex m;
      std::vector<std::pair<std::size_t, std::size_t>> ranges;
      std::vector<std::atomic<int>> seen(n);
      detail::for_each_range(ex, n, grain, [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end && k < n; ++k) seen[k].fetch_add(1);
        const std::lock_guard<std::mutex> lock(m);
        ranges.emplace_back(begin, end);
      });
      std::sort(ranges.begin(), ranges.end());
      CHECK(ranges.size() == detail::range_count(ex, n, grain));
      if (n == 0) {
        CHECK(ranges.empty());
        continue;
      }
      REQUIRE(!ranges.empty());
      CHECK(ranges.front().first == 0);
      CHECK(ranges.back().second == n);
      std::size_t gaps = 0, short_ranges = 0;
      for (std::size_t r = 0; r < ranges.size(); ++r) {
        if (r > 0 && ranges[r].first != ranges[r - 1].second) ++gaps;
        if (r + 1 < ranges.size() && ranges[r].second - ranges[r].first < std::max<std::size_t>(grain, 1))
          ++short_ranges;
      }
      CHECK(gaps == 0);
      CHECK(short_ranges == 0);
      std::size_t wrong = 0;
      for (std::size_t k = 0; k < n; ++k) wrong += seen[k].load() == 1 ? 0 : 1;
      CHECK(wrong == 0);
    }
  }
}

// detail::for_each_range rethrows the error of the lowest failing item, whatever the split,
// and only once every range has returned.
inline void check_lowest_failure_rethrown(const ExecutorRef& ex) {
  const std::size_t n = 1000;
  const std::vector<std::vector<std::size_t>> failing{{999}, {0}, {500, 37, 999}, {640, 641, 12}};
  for (const auto& fail : failing) {
    for (const std::size_t grain : {std::size_t(1), std::size_t(10), std::size_t(300)}) {
      const std::size_t lowest = *std::min_element(fail.begin(), fail.end());
      CAPTURE(lowest, grain, ex.concurrency());
      std::atomic<int> running{0};
      std::atomic<int> running_at_catch{-1};
      std::vector<std::atomic<int>> seen(n);
      try {
        detail::for_each_range(ex, n, grain, [&](std::size_t begin, std::size_t end) {
          running.fetch_add(1);
          struct Leave {
            std::atomic<int>& r;
            ~Leave() { r.fetch_sub(1); }
          } leave{running};
          for (std::size_t k = begin; k < end; ++k) {
            seen[k].fetch_add(1);
            if (std::find(fail.begin(), fail.end(), k) != fail.end()) throw std::runtime_error(std::to_string(k));
          }
        });
        FAIL("for_each_range returned although items failed");
      } catch (const std::runtime_error& e) {
        running_at_catch.store(running.load());
        CHECK(std::string(e.what()) == std::to_string(lowest));
      }
      CHECK(running_at_catch.load() == 0);
      // Every item before the lowest failure was done, once.
      std::size_t wrong = 0;
      for (std::size_t k = 0; k <= lowest; ++k) wrong += seen[k].load() == 1 ? 0 : 1;
      CHECK(wrong == 0);
    }
  }
}

}  // namespace rigid::testing
