#include "SweepPlots.hpp"

#include "AtomicOutput.hpp"
#include "Gnuplot.hpp"
#include "SweepFigures.hpp"

#include "solve/SweepTableReader.hpp"

#include <string>

namespace flexdyn::cli {

std::vector<std::filesystem::path> writeSweepPlots(const std::filesystem::path& table,
                                                   const std::filesystem::path& dir) {
  const solve::SweepTable t = solve::readSweepTable(table);
  const SweepFigures figures(t);
  std::vector<std::filesystem::path> written;
  if (figures.figures.empty()) return written;
  const std::filesystem::path gnuplot = findGnuplot();
  std::filesystem::create_directories(dir);
  const WorkDirectory work;
  for (const NamedPlot& f : figures.figures) {
    // The figure's stem is "sweep_<input index>_<appendage or other>": the file is named after
    // what it shows and the input's name.
    const std::size_t number = std::stoul(f.stem.substr(6)), rest = f.stem.find('_', 6) + 1;
    const std::string what = f.stem.substr(rest);
    const std::filesystem::path out =
        dir / ((what == "other" ? std::string("attitude_and_other_peaks") : "loads_" + what) +
               "__" + fileStem("/" + t.inputs.at(number).name) + ".png");
    writeAtomically(out, [&](const std::filesystem::path& tmp) {
      renderPlot(f.plot, PlotFormat::Png, tmp, gnuplot, work.path(), f.stem);
    });
    written.push_back(out);
  }
  return written;
}

} // namespace flexdyn::cli
