#pragma once
// The report's Figure 6 summary listing (solve/SummaryListing.hpp) at chosen output times of a
// `flexdyn simulate` results file: the scenario it records is set up again (its databases must
// be where it names them), and each chosen output's state y and snapshot are read back from the
// file's series, the inverse of solve::simulationSeriesDefinitions.

#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace flexdyn::cli {

/// The listing's blocks at the outputs `rows` (indices into r.time()), in that order. Throws
/// solve::ScenarioError when the scenario cannot be set up, std::runtime_error when the file
/// does not hold a series the listing needs.
std::string summaryListing(const solve::ResultsReader& r, const solve::Scenario& scenario,
                           const std::vector<std::size_t>& rows);

/// The times of `--listing-times T1,T2,..`; UsageError for an item that is not a finite number
/// or an empty list.
std::vector<double> parseListingTimes(const std::string& list);

} // namespace flexdyn::cli
