#pragma once
// A sweep's plots (docs/sweep.md "Outputs"): the figures of the table it has written
// (SweepFigures over solve::readSweepTable, the figures flexdyn report of a sweep embeds) as
// PNG files in DIR/plots: for each varied parameter, loads_<J>__<parameter>.png per appendage
// (its six interface-load components' peaks in each ok case, both methods) and
// attitude_and_other_peaks__<parameter>.png.

#include <filesystem>
#include <vector>

namespace flexdyn::cli {

/// Draws the figures of the sweep table `table` (sweep.h5) into `dir` (made when missing);
/// returns their paths. GnuplotError when gnuplot is missing or fails.
std::vector<std::filesystem::path> writeSweepPlots(const std::filesystem::path& table,
                                                   const std::filesystem::path& dir);

} // namespace flexdyn::cli
