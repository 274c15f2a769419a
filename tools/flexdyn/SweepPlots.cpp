#include "SweepPlots.hpp"

#include "AtomicOutput.hpp"
#include "CaseRow.hpp"
#include "Gnuplot.hpp"
#include "PlotBuilder.hpp"

#include <cmath>
#include <map>
#include <set>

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
  // A dataset's peaks in the ok cases, column c (NaN where a case lacks it).
  const auto peaks = [&](std::size_t k, std::size_t c) {
    PlotCurve curve;
    for (std::size_t i : ok) {
      const solve::CasePeak* v = table.peak(i, k, c);
      curve.y.push_back(v ? v->peak : std::nan(""));
    }
    return curve;
  };
  std::map<std::string, std::size_t> at; // dataset index by path
  for (std::size_t k = 0; k < table.datasets().size(); ++k) at[table.datasets()[k].path] = k;
  std::set<std::string> loads; // the interface loads' paths, drawn per appendage
  for (const std::string& p : interfaceLoadPaths(d.appendages)) loads.insert(p);

  for (std::size_t j = 0; j < d.parameters.size(); ++j) {
    const solve::SweepParameter& p = d.parameters[j];
    std::vector<double> x;
    for (std::size_t i : ok) x.push_back(cases[i].inputs[j]);
    const std::string xlabel = labelled(p.name, p.unit), of = "__" + fileStem("/" + p.name);
    // Each appendage: its interface force (left) and moment (right), a panel per component,
    // the two methods as two curves.
    for (const std::string& a : d.appendages) {
      Plot plot;
      plot.title = a + ": peak interface loads against " + p.name;
      plot.xlabel = xlabel;
      plot.x = &x;
      plot.points = true; // separate runs: markers, no lines
      plot.columns = 2;
      for (const char* q : {"force", "moment"}) {
        const auto acc = at.find("/loads/" + a + "/modal_acceleration/" + q),
                   dis = at.find("/loads/" + a + "/modal_displacement/" + q);
        if (acc == at.end() || dis == at.end()) continue;
        const solve::SweepTableWriter::Dataset& ds = table.datasets()[acc->second];
        for (std::size_t c = 0; c < ds.columns.size(); ++c) {
          PlotPanel panel{labelled(std::string(q) + " " + ds.columns[c], ds.units), {}, ""};
          panel.curves.push_back(peaks(acc->second, c));
          panel.curves.back().title = "modal acceleration";
          panel.curves.push_back(peaks(dis->second, c));
          panel.curves.back().title = "modal displacement";
          if (plot.curves.empty()) {
            plot.ylabel = panel.ylabel;
            plot.curves = std::move(panel.curves);
          } else {
            plot.panels.push_back(std::move(panel));
          }
        }
      }
      if (!plot.curves.empty()) render(plot, "loads_" + fileStem("/" + a) + of);
    }
    // Every other tabulated dataset: a panel per column.
    for (std::size_t k = 0; k < table.datasets().size(); ++k) {
      const solve::SweepTableWriter::Dataset& ds = table.datasets()[k];
      if (loads.count(ds.path)) continue;
      Plot plot;
      plot.title = ds.path + ": peak |value| against " + p.name;
      plot.xlabel = xlabel;
      plot.x = &x;
      plot.points = true;
      for (std::size_t c = 0; c < ds.columns.size(); ++c) {
        PlotCurve curve = peaks(k, c);
        curve.title = ds.columns[c];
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
    plot.points = true;
    PlotCurve curve{"attitude error", {}};
    for (std::size_t i : ok) curve.y.push_back(table.rows()[i].attitudeError);
    plot.curves.push_back(std::move(curve));
    render(plot, "attitude_error" + of);
  }
  return written;
}

} // namespace flexdyn::cli
