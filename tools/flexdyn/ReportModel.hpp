#pragma once
// The report's model section: where a `flexdyn simulate` results file came from (scenario,
// databases, integrator, units) and its components with the modes kept, their frequencies and
// interface participation from the modal databases the scenario names, when those are there.

#include "HtmlPage.hpp"

#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"

#include <optional>

namespace flexdyn::cli {

/// Adds the section to `page`. Without a scenario (the file records none, or it does not
/// parse: `why`), only what the results file holds.
void addModelSection(HtmlPage& page, const solve::ResultsReader& r,
                     const std::optional<solve::Scenario>& scenario, const std::string& why);

} // namespace flexdyn::cli
