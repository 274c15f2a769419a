#pragma once
// Counts every malloc/calloc/realloc of the process, so a test can assert that a code path
// allocates nothing: compare allocationCount() before and after it. The counting allocation
// functions are AllocationCounter.cpp's, linked into the test programs that include this.
#include <atomic>

namespace flexdyn::test {
inline std::atomic<long> allocations{0};
/// Allocations so far in this process.
inline long allocationCount() {
  return allocations.load();
}
} // namespace flexdyn::test
