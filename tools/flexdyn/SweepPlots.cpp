#include "SweepPlots.hpp"

#include "AtomicOutput.hpp"
#include "Gnuplot.hpp"
#include "SweepFigures.hpp"

#include "solve/SweepTableReader.hpp"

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
    const std::filesystem::path out = dir / (f.stem + ".png");
    writeAtomically(out, [&](const std::filesystem::path& tmp) {
      renderPlot(f.plot, PlotFormat::Png, tmp, gnuplot, work.path(), f.stem);
    });
    written.push_back(out);
  }
  return written;
}

} // namespace flexdyn::cli
