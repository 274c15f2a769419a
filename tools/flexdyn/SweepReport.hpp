#pragma once
// flexdyn report of a sweep table (flexdyn sweep's sweep.h5): one self-contained HTML page with
// the cases (inputs, status, errors), the envelope of the peak interface loads by both methods
// with the case of each, and each peak against each varied parameter.

#include "HtmlPage.hpp"

#include "solve/SweepTableReader.hpp"

#include <filesystem>
#include <string>

namespace flexdyn::cli {

/// The page of `table`; `command` is the report's own command line. Renders the plots through
/// `gnuplot`.
HtmlPage sweepReport(const solve::SweepTable& table, const std::string& command,
                     const std::filesystem::path& gnuplot);

} // namespace flexdyn::cli
