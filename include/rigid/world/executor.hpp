#pragma once
/// @file
/// The task-runner seam of the step: a world hands its parallel stages to an executor, which
/// runs N independent tasks and returns when every one has. rigid owns no thread: the default
/// is SerialExecutor (the tasks in order on the calling thread, no cost beyond a loop), an
/// application plugs in its own pool through the Executor concept, and rigid/parallel/
/// tbb_executor.hpp (target rigid::parallel) adapts oneTBB.
///
/// What the world promises an executor (so an adapter needs no more than a fork and a join):
///   - run(n, task) is called from one thread at a time, never from inside a task;
///   - task(k) for k in [0, n) are independent: any order, any thread, concurrently;
///   - a task does not throw (the world catches inside it and rethrows after run() returns,
///     the error of the lowest-numbered failing item, so a failure is the same for any
///     thread count).
/// What the world promises its users: the state after a step is bit-identical whatever the
/// executor and its number of threads. Every task writes only its own items' slots, and every
/// sum or concatenation over tasks is done afterwards in item order.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <concepts>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace rigid {

/// A non-owning reference to a callable void(std::size_t): the task an executor runs (valid
/// for the duration of the run() call it is passed to).
class TaskRef {
 public:
  /// Refers to f, which must outlive the reference.
  template <typename F>
    requires(!std::same_as<std::remove_cvref_t<F>, TaskRef> && std::invocable<F&, std::size_t>)
  TaskRef(F& f) noexcept  // NOLINT(google-explicit-constructor): passed where a task is wanted
      // F may be const (a const lambda): the pointer is stored without const and cast back to F*.
      : object_(const_cast<void*>(static_cast<const void*>(std::addressof(f)))), call_([](void* o, std::size_t k) { (*static_cast<F*>(o))(k); }) {}
  /// Runs task k.
  void operator()(std::size_t k) const { call_(object_, k); }

 private:
  void* object_;
  void (*call_)(void*, std::size_t);
};

/// Runs tasks: run(n, task) calls task(k) once for each k in [0, n), on any threads in any
/// order, and returns when all have returned; concurrency() is how many threads it may use at
/// once (>= 1), which the world uses only to decide how finely to split work, never to decide
/// what is computed.
template <typename E>
concept Executor = requires(E& e, std::size_t n, TaskRef task) {
  { e.concurrency() } -> std::convertible_to<std::size_t>;
  e.run(n, task);
};

/// The default executor: every task in order on the calling thread.
struct SerialExecutor {
  /// One thread: the caller's.
  [[nodiscard]] static constexpr std::size_t concurrency() noexcept { return 1; }
  /// task(0), ..., task(n - 1), in order.
  static void run(std::size_t n, TaskRef task) {
    for (std::size_t k = 0; k < n; ++k) task(k);
  }
};
static_assert(Executor<SerialExecutor>);

/// A type-erased reference to an Executor (the world keeps one; the executor must outlive it
/// or be replaced first). Default-constructed, it is the serial executor.
class ExecutorRef {
 public:
  /// The serial executor.
  ExecutorRef() = default;
  /// Refers to e.
  template <Executor E>
    requires(!std::same_as<std::remove_cvref_t<E>, ExecutorRef>)
  explicit ExecutorRef(E& e)
      : object_(static_cast<void*>(std::addressof(e))),
        run_([](void* o, std::size_t n, TaskRef task) { static_cast<E*>(o)->run(n, task); }),
        concurrency_(std::max<std::size_t>(1, static_cast<std::size_t>(e.concurrency()))) {}

  /// The threads the executor may use (1 for the serial one).
  [[nodiscard]] std::size_t concurrency() const noexcept { return concurrency_; }
  /// True for the serial executor, default-constructed or one of concurrency 1.
  [[nodiscard]] bool serial() const noexcept { return run_ == nullptr || concurrency_ == 1; }
  /// Runs task(k) for k in [0, n) (the Executor concept).
  void run(std::size_t n, TaskRef task) const {
    if (run_ == nullptr) SerialExecutor::run(n, task);
    else run_(object_, n, task);
  }

 private:
  void* object_ = nullptr;
  void (*run_)(void*, std::size_t, TaskRef) = nullptr;
  std::size_t concurrency_ = 1;
};

namespace detail {

/// f(begin, end) over consecutive ranges covering [0, n), each of at least `grain` items but
/// the last, as tasks of ex; inline in one call when ex is serial or n is at most one grain.
/// The split depends on ex's concurrency, so f must give each item a result that does not
/// depend on which range holds it. A throw from f is rethrown after all tasks have returned:
/// that of the range with the lowest start, which is the lowest item that failed (each range
/// stops at its first failure, and no range before it failed).
[[nodiscard]] inline std::size_t range_count(const ExecutorRef& ex, std::size_t n, std::size_t grain);

template <typename F>
void for_each_range(const ExecutorRef& ex, std::size_t n, std::size_t grain, F&& f) {
  const std::size_t ranges = range_count(ex, n, grain);
  if (ranges <= 1) {
    if (n > 0) f(std::size_t(0), n);
    return;
  }
  std::mutex failure_mutex;
  std::size_t failed_at = n;
  std::exception_ptr failure;
  auto task = [&](std::size_t k) {
    const std::size_t begin = n * k / ranges, end = n * (k + 1) / ranges;
    try {
      f(begin, end);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (begin < failed_at) failed_at = begin, failure = std::current_exception();
    }
  };
  ex.run(ranges, TaskRef(task));
  if (failure) std::rethrow_exception(failure);
}

/// The number of ranges for_each_range splits n items of `grain` into on ex (one, inline, when
/// ex is serial or n is at most a grain), for callers that keep one output buffer a range
/// (then merged in range order). A few ranges a thread, so that a thread held up by another
/// program still has work taken from it; never more ranges than whole grains (n / grain, not
/// rounded up: ceil(n / grain) ranges of n / ranges items would be shorter than a grain, 7
/// items of grain 3 as 2, 2, 3).
[[nodiscard]] inline std::size_t range_count(const ExecutorRef& ex, std::size_t n, std::size_t grain) {
  grain = std::max<std::size_t>(grain, 1);
  if (ex.serial() || n <= grain) return n > 0 ? 1 : 0;
  return std::min(n / grain, 4 * ex.concurrency());
}

/// As for_each_range, f(range, begin, end) with the range's number in [0, range_count()).
template <typename F>
void for_each_numbered_range(const ExecutorRef& ex, std::size_t n, std::size_t grain, F&& f) {
  const std::size_t ranges = range_count(ex, n, grain);
  if (ranges <= 1) {
    if (n > 0) f(std::size_t(0), std::size_t(0), n);
    return;
  }
  // for_each_range makes the same split: ranges of n / ranges items.
  for_each_range(ex, ranges, 1, [&](std::size_t first, std::size_t last) {
    for (std::size_t k = first; k < last; ++k) f(k, n * k / ranges, n * (k + 1) / ranges);
  });
}

/// Appends to `out` what f(part, begin, end) appends to `part` for consecutive ranges
/// covering [0, n), the ranges' parts in range order: the same items in the same order as
/// one call f(out, 0, n), which is what runs when ex is serial or n is one grain. `parts`
/// (one buffer a range) is kept by the caller, so that once grown a step does not allocate.
template <typename Item, typename F>
void gather(const ExecutorRef& ex, std::size_t n, std::size_t grain, std::vector<std::vector<Item>>& parts,
            std::vector<Item>& out, F&& f) {
  const std::size_t ranges = range_count(ex, n, grain);
  if (ranges <= 1) {
    if (n > 0) f(out, std::size_t(0), n);
    return;
  }
  if (parts.size() < ranges) parts.resize(ranges);
  for_each_numbered_range(ex, n, grain, [&](std::size_t k, std::size_t begin, std::size_t end) {
    parts[k].clear();
    f(parts[k], begin, end);
  });
  std::size_t total = out.size();
  for (std::size_t k = 0; k < ranges; ++k) total += parts[k].size();
  out.reserve(total);
  for (std::size_t k = 0; k < ranges; ++k) out.insert(out.end(), parts[k].begin(), parts[k].end());
}

/// The most stages run_stages takes in one call.
inline constexpr std::size_t max_stages = 4096;

/// Runs stages 0, 1, ..., stages - 1 in order, stage s as blocks(s) blocks work(s, b) that may
/// run concurrently, every block of a stage finished before any of the next begins: one call
/// of ex.run() for all of them (Box2D v3's solver stages), where a task a stage would cost a
/// wake-up of the pool's threads per colour and iteration. Every task claims blocks of the
/// current stage (an atomic counter) and the one that finishes a stage's last block opens the
/// next; a task with nothing left to claim waits for the stage to close. A task that starts
/// late joins at the stage open then, and one task alone runs everything, so an executor that
/// runs its tasks one after the other (or fewer at once than asked) still finishes: nothing
/// waits for a task that has not started. Which thread runs a block never changes what it
/// computes: the blocks of a stage must be independent. work must not throw.
template <typename Blocks, typename Work>
void run_stages(const ExecutorRef& ex, std::size_t stages, Blocks&& blocks, Work&& work) {
  if (stages == 0) return;
  std::size_t total = 0;
  for (std::size_t s = 0; s < stages; ++s) total += blocks(s);
  if (ex.serial() || total <= 1) {
    for (std::size_t s = 0; s < stages; ++s)
      for (std::size_t b = 0, n = blocks(s); b < n; ++b) work(s, b);
    return;
  }
  // The claim word: the open stage in the high 32 bits, its next unclaimed block in the low.
  std::atomic<std::uint64_t> claim{0};
  std::atomic<std::size_t> finished{0};  // blocks of the open stage finished
  const auto first_from = [&](std::size_t s) {
    while (s < stages && blocks(s) == 0) ++s;
    return s;
  };
  claim.store(std::uint64_t(first_from(0)) << 32, std::memory_order_release);
  auto task = [&](std::size_t) {
    std::uint32_t spins = 0;
    for (;;) {
      std::uint64_t word = claim.load(std::memory_order_acquire);
      const std::size_t s = std::size_t(word >> 32);
      if (s >= stages) return;
      const std::size_t n = blocks(s), b = std::size_t(word & 0xffffffffu);
      if (b < n) {
        if (!claim.compare_exchange_weak(word, word + 1, std::memory_order_acq_rel)) continue;
        work(s, b);
        if (finished.fetch_add(1, std::memory_order_acq_rel) + 1 == n) {
          finished.store(0, std::memory_order_relaxed);
          claim.store(std::uint64_t(first_from(s + 1)) << 32, std::memory_order_release);
        }
        spins = 0;
        continue;
      }
      // Every block of stage s is claimed: wait for their owners to finish them.
      if (++spins > 64) std::this_thread::yield();
    }
  };
  ex.run(std::min(ex.concurrency(), total), TaskRef(task));
}

}  // namespace detail
}  // namespace rigid
