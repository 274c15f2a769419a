#pragma once
// Counts every malloc/calloc/realloc of the process (glibc's __libc_* do the work; operator new
// and Eigen's aligned allocations go through malloc), so a test can assert that a code path
// allocates nothing: compare allocationCount() before and after it. This header defines the C
// allocation functions: include it in exactly one source file of a test executable.
#include <atomic>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace flexdyn::test {
inline std::atomic<long> allocations{0};
/// Allocations so far in this process.
inline long allocationCount() {
  return allocations.load();
}
} // namespace flexdyn::test

extern "C" {
void* malloc(std::size_t n) {
  ++flexdyn::test::allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  ++flexdyn::test::allocations;
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  ++flexdyn::test::allocations;
  return __libc_realloc(p, n);
}
void free(void* p) {
  __libc_free(p);
}
}
