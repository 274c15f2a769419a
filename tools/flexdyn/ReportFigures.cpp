#include "ReportFigures.hpp"

#include <fstream>
#include <sstream>

namespace flexdyn::cli {

void addFigures(HtmlPage& page, const std::vector<NamedPlot>& figures,
                const std::filesystem::path& gnuplot) {
  const WorkDirectory work;
  for (const NamedPlot& f : figures) {
    const std::filesystem::path png = work.path() / (f.stem + ".png");
    renderPlot(f.plot, PlotFormat::Png, png, gnuplot, work.path(), f.stem);
    std::ifstream in(png, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    page.png(bytes.str(), f.plot.title);
  }
}

} // namespace flexdyn::cli
