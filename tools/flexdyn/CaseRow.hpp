#pragma once
// A sweep case's row from its results file (docs/schema.md "Sweep table"): the peaks of the
// interface loads of every appendage by both methods and of the sweep's `peaks` paths, by
// PeakFinder (flexdyn peaks' numbers over the whole run), and the largest attitude error.

#include "solve/SweepTableWriter.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace flexdyn::cli {

/// The results datasets a sweep tabulates first: per appendage, the interface force and
/// moment by modal acceleration, then by modal displacement.
std::vector<std::string> interfaceLoadPaths(const std::vector<std::string>& appendages);

/// Fills `row`'s peaks and attitude error from `results`; throws std::runtime_error (naming
/// the file and dataset) for a missing path or a non-finite value.
void readCaseRow(const std::filesystem::path& results, const std::vector<std::string>& appendages,
                 const std::vector<std::string>& peaks, solve::CaseRow& row);

} // namespace flexdyn::cli
