#pragma once
// A sweep's plots (docs/sweep.md "Outputs"), for each varied parameter, through gnuplot into
// DIR/plots: per appendage one PNG of its peak interface loads in each ok case against the
// parameter's value (force components left, moment right, a panel each, both methods), one per
// other tabulated dataset (a panel per column) and one of the attitude error.

#include "solve/SweepCases.hpp"
#include "solve/SweepDefinition.hpp"
#include "solve/SweepTableWriter.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace flexdyn::cli {

/// Writes the plots into `dir` (made when missing); returns their paths. GnuplotError when
/// gnuplot is missing or fails.
std::vector<std::filesystem::path> writeSweepPlots(const solve::SweepDefinition& d,
                                                   const std::vector<solve::SweepCase>& cases,
                                                   const solve::SweepTableWriter& table,
                                                   const std::filesystem::path& dir);

} // namespace flexdyn::cli
