// Interposes glibc's allocator entry points in the benchmark executable and
// forwards to the __libc_* implementations. A thread-local counter (initial-
// exec TLS of the executable, so reading it never allocates) and a relaxed
// process-wide atomic are bumped per call.
#include "alloc_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>

// Sanitizers interpose the allocator themselves: no hook there (counts stay 0).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RT_ALLOC_HOOK 0
#else
#define RT_ALLOC_HOOK 1
#endif

#if RT_ALLOC_HOOK
// glibc's own allocator entry points, which the counting functions below forward to.
// NOLINTBEGIN(bugprone-reserved-identifier): these are glibc's names.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}
// NOLINTEND(bugprone-reserved-identifier)
#endif

namespace {
thread_local std::uint64_t t_count = 0;
std::atomic<std::uint64_t> g_count{0};

inline void count() noexcept {
  ++t_count;
  g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace rt::bench {
bool allocation_hook_active() noexcept { return RT_ALLOC_HOOK != 0; }
std::uint64_t thread_allocations() noexcept { return t_count; }
std::uint64_t process_allocations() noexcept { return g_count.load(std::memory_order_relaxed); }
}  // namespace rt::bench

#if RT_ALLOC_HOOK
extern "C" {
void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t nmemb, std::size_t size) noexcept {
  count();
  return __libc_calloc(nmemb, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  count();
  return __libc_realloc(ptr, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** memptr, std::size_t alignment, std::size_t size) noexcept {
  count();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *memptr = p;
  return 0;
}
}
#endif
