// TbbExecutor (rigid::parallel, oneTBB) against the Executor contract.
#include <catch2/catch.hpp>

#include <cstddef>

#include "executor_checks.hpp"
#include "rigid/error.hpp"
#include "rigid/parallel/tbb_executor.hpp"

using namespace rigid;

static_assert(Executor<TbbExecutor>);

TEST_CASE("TbbExecutor of 1, 2 or 4 threads runs every task once", "[executor][tbb]") {
  for (const std::size_t threads : {1, 2, 4}) {
    CAPTURE(threads);
    TbbExecutor pool(threads);
    CHECK(pool.concurrency() == threads);
    rigid::testing::check_every_task_runs_once(pool);
    ExecutorRef ref(pool);
    CHECK(ref.concurrency() == threads);
    rigid::testing::check_every_task_runs_once(ref);
  }
}

TEST_CASE("TbbExecutor's default has at least one thread and runs every task once", "[executor][tbb]") {
  TbbExecutor pool;
  CHECK(pool.concurrency() >= 1);
  rigid::testing::check_every_task_runs_once(pool);
}

TEST_CASE("for_each_range on TbbExecutor covers every item once and rethrows the lowest failure", "[executor][tbb]") {
  for (const std::size_t threads : {1, 2, 4}) {
    TbbExecutor pool(threads);
    rigid::testing::check_ranges_cover(ExecutorRef(pool));
    rigid::testing::check_lowest_failure_rethrown(ExecutorRef(pool));
  }
}

TEST_CASE("TbbExecutor refuses 0 threads, naming the value", "[executor][tbb]") {
  CHECK_THROWS_AS(TbbExecutor(0), InvalidArgument);
  CHECK_THROWS_WITH(TbbExecutor(0), Catch::Contains("got 0"));
  CHECK_THROWS_AS(TbbExecutor(100000), InvalidArgument);
  CHECK_NOTHROW(TbbExecutor(1));
}
