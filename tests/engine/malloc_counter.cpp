#include "malloc_counter.hpp"

#include <cstddef>

namespace {
std::atomic<long> g_mallocs{0};
}  // namespace

namespace bopbop::test {
long malloc_count() { return g_mallocs.load(std::memory_order_relaxed); }
}  // namespace bopbop::test

#if defined(__GLIBC__) && !defined(BOPBOP_ASAN)
extern "C" void* __libc_malloc(std::size_t size);  // NOLINT: glibc's own allocator, by its name
extern "C" void* malloc(std::size_t size) noexcept {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif
