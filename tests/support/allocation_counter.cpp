// Counting heap allocations. Normally by replacing the global operator new (in its own
// translation unit: inlined into the caller, GCC 12 pairs it with the library's sized delete
// and warns of a mismatch that is not one). Under AddressSanitizer and ThreadSanitizer the
// runtime owns operator new (ASan would see our delete as a mismatched free; TSan's runtime
// defines it, and the link fails), so there the sanitizer's own allocation hook counts
// instead; it sees every malloc, and so every new, on every thread.
#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>

namespace {
std::atomic<long long> count{0};
}

long long rigid::testing::heap_allocations() { return count.load(std::memory_order_relaxed); }

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RIGID_TESTING_SANITIZER_OWNS_NEW 1  // clang's spelling
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(RIGID_TESTING_SANITIZER_OWNS_NEW)
// Declared here: both runtimes provide the function, but Debian ships its header only with
// clang (sanitizer/allocator_interface.h).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void*, std::size_t) { count.fetch_add(1, std::memory_order_relaxed); }
void on_free(const volatile void*) {}
const int hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace

#else
#include <cstdlib>
#include <new>

void* operator new(std::size_t size) {
  count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif
