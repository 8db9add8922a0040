#pragma once
// Counts malloc calls in a test binary (glibc symbol interposition), so a test
// can check that a hot path does not allocate: read g_malloc_calls before and
// after. Include it in exactly ONE translation unit of the binary (it defines
// malloc). Off under AddressSanitizer, which owns malloc:
// AUTOMOMA_COUNT_MALLOC is 0 there and tests should skip the check.
//
// The definition in the executable catches every malloc of the process: the
// statically linked engine objects, and operator new (libstdc++ allocates
// with malloc), so a binary needs neither a replaced operator new nor
// -Wl,--wrap=malloc.

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define AUTOMOMA_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AUTOMOMA_COUNT_MALLOC 0
#endif
#endif
#ifndef AUTOMOMA_COUNT_MALLOC
#define AUTOMOMA_COUNT_MALLOC 1
#endif

#if AUTOMOMA_COUNT_MALLOC
inline std::atomic<long> g_malloc_calls{0};
extern "C" void* __libc_malloc(size_t size);
extern "C" void* malloc(size_t size) {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif
