// Replaces the global operator new and delete with counting ones. Include it
// in exactly one translation unit of an executable (the allocation tests, the
// benchmark); AllocationCount() then counts every heap allocation made.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace octoguard::testing {
inline std::atomic<long>& AllocationCount() {
  static std::atomic<long> count{0};
  return count;
}
}  // namespace octoguard::testing

void* operator new(std::size_t n) {
  ++octoguard::testing::AllocationCount();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++octoguard::testing::AllocationCount();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// noinline: inlined into a caller, free() after new looks mismatched to GCC's
// -Wmismatched-new-delete.
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
