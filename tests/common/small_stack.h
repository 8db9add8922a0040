#pragma once
// RunOnSmallStack: runs a function on a thread with a small stack, as the
// threads of a gRPC server may have, so that a parser that recurses once per
// nesting level crashes the test (SIGSEGV) instead of passing on the main
// thread's 8 MiB.

#include <gtest/gtest.h>
#include <pthread.h>

#include <cstddef>
#include <functional>

namespace automoma::testing {

/// 256 KiB: a small thread stack (gRPC and other thread pools may set one; glibc's default is 8 MiB).
inline constexpr size_t kSmallStackBytes = size_t{256} << 10;

/// Runs `fn` on a new thread with a `stack_bytes` stack and waits for it.
inline void RunOnSmallStack(const std::function<void()>& fn,
                            size_t stack_bytes = kSmallStackBytes) {
  pthread_attr_t attr;
  ASSERT_EQ(pthread_attr_init(&attr), 0);
  ASSERT_EQ(pthread_attr_setstacksize(&attr, stack_bytes), 0);
  pthread_t thread;
  auto body = [](void* arg) -> void* {
    (*static_cast<const std::function<void()>*>(arg))();
    return nullptr;
  };
  const int created = pthread_create(&thread, &attr, body, const_cast<std::function<void()>*>(&fn));
  pthread_attr_destroy(&attr);
  ASSERT_EQ(created, 0);
  ASSERT_EQ(pthread_join(thread, nullptr), 0);
}

}  // namespace automoma::testing
