// The process's allocations, counted into flexdyn::test::allocations (AllocationCounter.hpp).
// Plain builds replace the C allocation functions (glibc's __libc_* do the work; operator new
// and Eigen's aligned allocations go through malloc). Under AddressSanitizer, whose allocator
// serves malloc and operator new alike and which would be bypassed by such a malloc, the
// sanitizer's allocation hook counts instead.
#include "tests/solve/AllocationCounter.hpp"

#include <cstddef>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FLEXDYN_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define FLEXDYN_TEST_ASAN 1
#endif

#ifdef FLEXDYN_TEST_ASAN
#include <sanitizer/allocator_interface.h>

namespace {
void countAllocation(const volatile void*, std::size_t) {
  ++flexdyn::test::allocations;
}
void ignoreFree(const volatile void*) {}
[[maybe_unused]] const int installed =
    __sanitizer_install_malloc_and_free_hooks(countAllocation, ignoreFree);
} // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);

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
#endif
