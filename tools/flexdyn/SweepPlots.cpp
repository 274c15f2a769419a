#include "SweepPlots.hpp"

#include "AtomicOutput.hpp"
#include "Gnuplot.hpp"
#include "PlotBuilder.hpp"

#include <cmath>

namespace flexdyn::cli {

namespace {

std::string labelled(const std::string& name, const std::string& units) {
  return units.empty() ? name : name + " [" + units + "]";
}

} // namespace

std::vector<std::filesystem::path> writeSweepPlots(const solve::SweepDefinition& d,
                                                   const std::vector<solve::SweepCase>& cases,
                                                   const solve::SweepTableWriter& table,
                                                   const std::filesystem::path& dir) {
  const std::filesystem::path gnuplot = findGnuplot();
  std::filesystem::create_directories(dir);
  const WorkDirectory work;
  std::vector<std::filesystem::path> written;
  std::vector<std::size_t> ok; // rows of the ok cases
  for (std::size_t i = 0; i < table.rows().size(); ++i)
    if (table.rows()[i].status == solve::CaseStatus::Ok) ok.push_back(i);
  if (ok.empty()) return written;

  const auto render = [&](Plot& plot, const std::string& stem) {
    const std::filesystem::path out = dir / (stem + ".png");
    writeAtomically(out, [&](const std::filesystem::path& tmp) {
      renderPlot(plot, PlotFormat::Png, tmp, gnuplot, work.path(), stem);
    });
    written.push_back(out);
  };
  for (std::size_t j = 0; j < d.parameters.size(); ++j) {
    const solve::SweepParameter& p = d.parameters[j];
    std::vector<double> x;
    for (std::size_t i : ok) x.push_back(cases[i].inputs[j]);
    const std::string xlabel = labelled(p.name, p.unit), of = "__" + fileStem("/" + p.name);
    for (std::size_t k = 0; k < table.datasets().size(); ++k) {
      const solve::SweepTableWriter::Dataset& ds = table.datasets()[k];
      Plot plot;
      plot.title = ds.path + ": peak |value| against " + p.name;
      plot.xlabel = xlabel;
      plot.x = &x;
      for (std::size_t c = 0; c < ds.columns.size(); ++c) {
        PlotCurve curve{ds.columns[c], {}};
        for (std::size_t i : ok) {
          const solve::CasePeak* v = table.peak(i, k, c);
          curve.y.push_back(v ? v->peak : std::nan(""));
        }
        const std::string y = labelled(ds.columns[c], ds.units);
        if (c == 0) {
          plot.ylabel = y;
          plot.curves.push_back(std::move(curve));
        } else {
          plot.panels.push_back({y, {std::move(curve)}, ""});
        }
      }
      render(plot, fileStem(ds.path) + of);
    }
    Plot plot;
    plot.title = "largest attitude error against " + p.name;
    plot.xlabel = xlabel;
    plot.ylabel = "attitude error [rad]";
    plot.x = &x;
    PlotCurve curve{"attitude error", {}};
    for (std::size_t i : ok) curve.y.push_back(table.rows()[i].attitudeError);
    plot.curves.push_back(std::move(curve));
    render(plot, "attitude_error" + of);
  }
  return written;
}

} // namespace flexdyn::cli
