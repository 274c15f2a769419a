#pragma once
// The allocations of one evaluation of a control block (tests): ControlBlock's derivatives,
// outputs and switching functions must allocate nothing.

#include "control/ControlBlock.hpp"
#include "tests/solve/AllocationCounter.hpp"

namespace flexdyn::test {

/// Allocations made by the block's derivatives, outputs and switching at (t, x, u), into the
/// caller's xdot, y and g.
inline long evaluationAllocations(const control::ControlBlock& block, double t, const double* x,
                                  const double* u, double* xdot, double* y, double* g) {
  const long before = allocationCount();
  block.derivatives(t, x, u, xdot);
  block.outputs(t, x, u, y);
  block.switching(t, x, u, g);
  return allocationCount() - before;
}

} // namespace flexdyn::test
