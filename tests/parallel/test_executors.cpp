// The executor seam without oneTBB: SerialExecutor, ExecutorRef, an application's std::thread
// pool (tests/support/thread_pool.hpp), detail::for_each_range, and what the concept refuses.
#include <catch2/catch.hpp>

#include <cstddef>
#include <thread>
#include <vector>

#include "executor_checks.hpp"
#include "rigid/world/executor.hpp"
#include "thread_pool.hpp"

using namespace rigid;
using rigid::testing::ThreadPool;

namespace {

// Types the Executor concept must refuse.
struct NoRun {
  [[nodiscard]] std::size_t concurrency() const { return 1; }
};
struct NoConcurrency {
  void run(std::size_t, TaskRef) {}
};
struct RunTakesNoTask {
  [[nodiscard]] std::size_t concurrency() const { return 1; }
  void run(std::size_t) {}
};
struct ConcurrencyNotANumber {
  struct Nothing {};
  [[nodiscard]] Nothing concurrency() const { return {}; }
  void run(std::size_t, TaskRef) {}
};
struct Fine {
  [[nodiscard]] std::size_t concurrency() const { return 3; }
  void run(std::size_t n, TaskRef task) {
    for (std::size_t k = n; k-- > 0;) task(k);  // backwards: any order is allowed
  }
};

}  // namespace

static_assert(!Executor<NoRun>);
static_assert(!Executor<NoConcurrency>);
static_assert(!Executor<RunTakesNoTask>);
static_assert(!Executor<ConcurrencyNotANumber>);
static_assert(!Executor<int>);
static_assert(Executor<Fine>);
static_assert(Executor<SerialExecutor>);
static_assert(Executor<ExecutorRef>);
static_assert(Executor<ThreadPool>);

TEST_CASE("SerialExecutor runs every task once, in order, on the calling thread", "[executor]") {
  SerialExecutor serial;
  rigid::testing::check_every_task_runs_once(serial);
  std::vector<std::size_t> order;
  std::vector<std::thread::id> threads;
  auto task = [&](std::size_t k) {
    order.push_back(k);
    threads.push_back(std::this_thread::get_id());
  };
  serial.run(5, TaskRef(task));
  CHECK(order == std::vector<std::size_t>{0, 1, 2, 3, 4});
  for (const auto& id : threads) CHECK(id == std::this_thread::get_id());
  CHECK(SerialExecutor::concurrency() == 1);
}

TEST_CASE("ExecutorRef runs every task once, default-constructed and over an executor", "[executor]") {
  ExecutorRef none;
  CHECK(none.serial());
  CHECK(none.concurrency() == 1);
  rigid::testing::check_every_task_runs_once(none);

  Fine fine;
  ExecutorRef to_fine(fine);
  CHECK(!to_fine.serial());
  CHECK(to_fine.concurrency() == 3);
  rigid::testing::check_every_task_runs_once(to_fine);
  // It runs the executor it refers to, not the serial loop: Fine goes backwards.
  std::vector<std::size_t> order;
  auto task = [&](std::size_t k) { order.push_back(k); };
  to_fine.run(3, TaskRef(task));
  CHECK(order == std::vector<std::size_t>{2, 1, 0});

  ThreadPool pool(4);
  ExecutorRef to_pool(pool);
  CHECK(to_pool.concurrency() == 4);
  rigid::testing::check_every_task_runs_once(to_pool);
  ThreadPool one(1);
  CHECK(ExecutorRef(one).serial());
}

TEST_CASE("A std::thread pool of 1, 2, 3, 4 or 8 threads runs every task once", "[executor][pool]") {
  for (const std::size_t threads : {1, 2, 3, 4, 8}) {
    CAPTURE(threads);
    ThreadPool pool(threads);
    CHECK(pool.concurrency() == threads);
    rigid::testing::check_every_task_runs_once(pool);
  }
}

TEST_CASE("A pool of 2 runs two tasks at the same time", "[executor][pool]") {
  ThreadPool pool(2);
  rigid::testing::check_two_tasks_run_at_once(pool);
  ExecutorRef ref(pool);
  rigid::testing::check_two_tasks_run_at_once(ref);
}

TEST_CASE("for_each_range covers every item once in ranges of at least grain items on any thread count",
          "[executor][ranges]") {
  rigid::testing::check_ranges_cover(ExecutorRef{});
  for (const std::size_t threads : {1, 2, 3, 4, 8}) {
    ThreadPool pool(threads);
    rigid::testing::check_ranges_cover(ExecutorRef(pool));
  }
  Fine fine;
  rigid::testing::check_ranges_cover(ExecutorRef(fine));
}

TEST_CASE("for_each_range rethrows the lowest failing item's error on any thread count", "[executor][ranges]") {
  rigid::testing::check_lowest_failure_rethrown(ExecutorRef{});
  for (const std::size_t threads : {1, 2, 3, 4, 8}) {
    ThreadPool pool(threads);
    rigid::testing::check_lowest_failure_rethrown(ExecutorRef(pool));
  }
  Fine fine;  // the ranges in reverse order: the last range's failure comes first
  rigid::testing::check_lowest_failure_rethrown(ExecutorRef(fine));
}

TEST_CASE("for_each_numbered_range numbers the ranges from 0 as range_count counts them", "[executor][ranges]") {
  ThreadPool pool(3);
  const ExecutorRef ex(pool);
  for (const std::size_t n : {std::size_t(0), std::size_t(5), std::size_t(1000)}) {
    CAPTURE(n);
    const std::size_t count = detail::range_count(ex, n, 10);
    std::vector<std::atomic<int>> numbers(count + 1), items(n);
    detail::for_each_numbered_range(ex, n, 10, [&](std::size_t r, std::size_t begin, std::size_t end) {
      numbers[std::min(r, count)].fetch_add(1);
      for (std::size_t k = begin; k < end; ++k) items[k].fetch_add(1);
    });
    std::size_t wrong = 0;
    for (std::size_t r = 0; r < count; ++r) wrong += numbers[r].load() == 1 ? 0 : 1;
    CHECK(wrong == 0);
    CHECK(numbers[count].load() == 0);  // no number out of range
    wrong = 0;
    for (std::size_t k = 0; k < n; ++k) wrong += items[k].load() == 1 ? 0 : 1;
    CHECK(wrong == 0);
  }
}

TEST_CASE("TaskRef refers to a const callable as to a mutable one", "[executor]") {
  // A const lambda is invocable, so the constructor accepts it: it must also compile and run.
  std::vector<std::size_t> seen;
  const auto record = [&seen](std::size_t k) { seen.push_back(k); };
  SerialExecutor::run(3, record);
  auto counted = [&seen](std::size_t k) { seen.push_back(10 + k); };
  const TaskRef ref(counted);
  ref(1);
  CHECK(seen == std::vector<std::size_t>{0, 1, 2, 11});
}
