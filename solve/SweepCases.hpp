#pragma once
// The cases of a sweep (docs/sweep.md "Cases"): every combination of its list and grid
// parameters (the Cartesian product, the first parameter varying slowest, as nested loops in
// the file's order; a parameter with `zip` takes the value of the same index as the one it
// names instead of adding a dimension), each repeated [monte_carlo] cases times with fresh
// draws of the distribution parameters. The draws come from one RandomDraws(seed) in case
// order, then parameter order: case k's draws do not depend on how the cases are run.

#include "solve/SweepDefinition.hpp"

#include <cstddef>
#include <vector>

namespace flexdyn::solve {

struct SweepCase {
  std::size_t index = 0;      // 1-based
  std::vector<double> inputs; // one per SweepDefinition::parameters
};

/// Throws ScenarioError (at [monte_carlo] or the first parameter) when the product exceeds
/// 10^7 cases.
std::vector<SweepCase> sweepCases(const SweepDefinition& d);

} // namespace flexdyn::solve
