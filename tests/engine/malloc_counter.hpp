#pragma once
// Counts the program's heap allocations, to show that a hot loop makes none. With glibc the
// program's own malloc (malloc_counter.cpp) replaces the C library's for every caller, and both
// operator new and Eigen's aligned_malloc go through malloc; it forwards to glibc's allocator,
// so free, realloc and calloc stay glibc's. AddressSanitizer owns malloc itself: there
// kCanCountMallocs is false and the tests that need it skip.
#include <atomic>

// GCC says AddressSanitizer with __SANITIZE_ADDRESS__, clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define BOPBOP_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BOPBOP_ASAN 1
#endif
#endif

namespace bopbop::test {

#if defined(__GLIBC__) && !defined(BOPBOP_ASAN)
constexpr bool kCanCountMallocs = true;
#else
constexpr bool kCanCountMallocs = false;
#endif

long malloc_count();

}  // namespace bopbop::test
