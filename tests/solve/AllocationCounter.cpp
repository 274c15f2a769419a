// The process's C allocation functions, counting into flexdyn::test::allocations
// (AllocationCounter.hpp): glibc's __libc_* do the work; operator new and Eigen's aligned
// allocations go through malloc.
#include "tests/solve/AllocationCounter.hpp"

#include <cstddef>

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
