#pragma once
// A fixed pool of std::threads that models rigid's Executor concept: what an application that
// owns its threads plugs into World::set_executor. The tests run the world on it (and under
// ThreadSanitizer) without oneTBB. The caller's thread takes tasks too, so a pool of n uses
// n - 1 workers.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

#include "rigid/world/executor.hpp"

namespace rigid::testing {

class ThreadPool {
 public:
  explicit ThreadPool(std::size_t threads) : threads_(threads < 1 ? 1 : threads) {
    for (std::size_t k = 1; k < threads_; ++k) workers_.emplace_back([this] { work(); });
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }

  [[nodiscard]] std::size_t concurrency() const { return threads_; }

  void run(std::size_t n, TaskRef task) {
    if (n == 0) return;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      task_ = &task;
      count_ = n;
      next_.store(0);
      unfinished_ = n;
      ++generation_;
    }
    wake_.notify_all();
    count_off(take(task, n), false);
    std::unique_lock<std::mutex> lock(mutex_);
    // A worker that picked this batch up holds it (active_) until it leaves take(): the next
    // batch must not reset the counter under it.
    done_.wait(lock, [&] { return unfinished_ == 0 && active_ == 0; });
    task_ = nullptr;
  }

 private:
  // Runs tasks of the current batch until none is left; counts them off.
  std::size_t take(const TaskRef& task, std::size_t n) {
    std::size_t finished = 0;
    for (std::size_t k = next_.fetch_add(1); k < n; k = next_.fetch_add(1)) {
      task(k);
      ++finished;
    }
    return finished;
  }
  void count_off(std::size_t finished, bool worker) {
    const std::lock_guard<std::mutex> lock(mutex_);
    unfinished_ -= finished;
    active_ -= worker ? 1 : 0;
    if (unfinished_ == 0 && active_ == 0) done_.notify_all();
  }

  void work() {
    std::size_t seen = 0;
    for (;;) {
      const TaskRef* task = nullptr;
      std::size_t n = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || (generation_ != seen && task_ != nullptr); });
        if (stopping_) return;
        seen = generation_;
        task = task_;
        n = count_;
        ++active_;
      }
      count_off(take(*task, n), true);
    }
  }

  std::size_t threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const TaskRef* task_ = nullptr;
  std::size_t count_ = 0, unfinished_ = 0, generation_ = 0, active_ = 0;
  std::atomic<std::size_t> next_{0};
  bool stopping_ = false;
};

static_assert(Executor<ThreadPool>);

}  // namespace rigid::testing
