#pragma once
// Figures rendered through gnuplot as PNG and embedded in a report's page.

#include "HtmlPage.hpp"
#include "PlotBuilder.hpp"

#include <filesystem>
#include <vector>

namespace flexdyn::cli {

/// Each figure as an image of `page` (its title the alt text), rendered in a work directory.
void addFigures(HtmlPage& page, const std::vector<NamedPlot>& figures,
                const std::filesystem::path& gnuplot);

} // namespace flexdyn::cli
