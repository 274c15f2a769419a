// flexdyn report RESULTS.h5 [--out REPORT.html] [--listing-times T1,T2,..]: one self-contained
// HTML page of a `flexdyn simulate` results file: the model, the peak interface loads by both
// methods and their difference, a six-panel figure per interface, the attitude and hinge
// histories and the Figure 6 summary listing at chosen times. Of a sweep table (flexdyn sweep's
// sweep.h5): its cases, the envelope and the peaks against each parameter (SweepReport.hpp).
#include "AtomicOutput.hpp"
#include "Gnuplot.hpp"
#include "HtmlPage.hpp"
#include "Options.hpp"
#include "PeakFinder.hpp"
#include "PlotBuilder.hpp"
#include "ReportFigures.hpp"
#include "ReportListing.hpp"
#include "ReportModel.hpp"
#include "SweepReport.hpp"

#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"
#include "solve/SweepTableReader.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace flexdyn::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "flexdyn report RESULTS.h5 [--out REPORT.html] [--listing-times T1,T2,..]\n"
    "       flexdyn report SWEEP_DIR/sweep.h5 [--out REPORT.html]\n\n"
    "One self-contained HTML page (CSS inline, plots as embedded PNG) of a `flexdyn simulate`\n"
    "results file: the scenario and its components with the modes kept (frequencies and\n"
    "participation from the modal databases when they are there), the peak interface loads of\n"
    "each appendage by the modal-acceleration (MA) and modal-displacement (MD) methods with\n"
    "their times and differences (the peaks of flexdyn peaks), a six-panel figure per interface\n"
    "and section cut (both methods), the attitude and hinge histories, and the Figure 6 summary\n"
    "listing at the outputs nearest T1, T2, .. (default: the start, each appendage's force and\n"
    "moment peaks and the end; it sets the scenario up again, so its databases must be there).\n"
    "Of a flexdyn sweep table: the cases (inputs, status, errors), the envelope of the peak\n"
    "interface loads by both methods with the case of each, and each peak against each varied\n"
    "parameter. Needs gnuplot.";

HtmlCell text(const std::string& s) {
  return {s, ""};
}
HtmlCell number(double v) {
  return {brief(v), exact(v)};
}
HtmlCell fraction(double v) {
  if (!std::isfinite(v)) return text("-");
  return {brief(100 * v) + " %", exact(v)};
}

/// The output nearest t; throws for a t outside the file's span (by more than half a step).
std::size_t nearestOutput(const solve::ResultsReader& r, double t) {
  const std::vector<double>& time = r.time();
  const double half = time.size() > 1 ? 0.5 * (time[1] - time[0]) : 0;
  if (t < time.front() - half || t > time.back() + half)
    throw std::runtime_error(r.file().string() + ": --listing-times: t = " + brief(t) +
                             " is outside the results (" + brief(time.front()) + " .. " +
                             brief(time.back()) + ")");
  const auto it = std::lower_bound(time.begin(), time.end(), t);
  if (it == time.end()) return time.size() - 1;
  const auto k = static_cast<std::size_t>(it - time.begin());
  return k > 0 && t - time[k - 1] < *it - t ? k - 1 : k;
}

/// Peaks of one appendage's interface loads by both methods, a row per component.
struct InterfacePeaks {
  std::string appendage;
  std::vector<Peak> byAcceleration, byDisplacement;             // force x y z, moment x y z
  std::vector<double> largestDifference, largestDifferenceTime; // max_t |MA - MD|
};

InterfacePeaks interfacePeaks(const solve::ResultsReader& r, const std::string& J) {
  InterfacePeaks p{J, {}, {}, {}, {}};
  const double inf = std::numeric_limits<double>::infinity();
  for (const std::string q : {"force", "moment"}) {
    const std::string ma = "/loads/" + J + "/modal_acceleration/" + q,
                      md = "/loads/" + J + "/modal_displacement/" + q;
    PeakFinder a(r, -inf, inf), d(r, -inf, inf);
    a.add(ma);
    d.add(md);
    if (a.peaks.size() != 3 || d.peaks.size() != 3)
      throw std::runtime_error(r.file().string() + ": " + ma + ": expected [nt,3]");
    const solve::ResultsSeries sa = r.read(ma), sd = r.read(md);
    for (std::size_t c = 0; c < 3; ++c) {
      double largest = -1, at = 0;
      for (std::size_t i = 0; i < r.time().size(); ++i)
        if (const double v = std::abs(sa.values[3 * i + c] - sd.values[3 * i + c]); v > largest) {
          largest = v;
          at = r.time()[i];
        }
      p.largestDifference.push_back(largest);
      p.largestDifferenceTime.push_back(at);
    }
    p.byAcceleration.insert(p.byAcceleration.end(), a.peaks.begin(), a.peaks.end());
    p.byDisplacement.insert(p.byDisplacement.end(), d.peaks.begin(), d.peaks.end());
  }
  return p;
}

void peakTable(HtmlPage& page, const InterfacePeaks& p, const std::string& timeUnits) {
  const std::string t = "t [" + timeUnits + "]";
  HtmlTable table;
  table.id = "peaks-" + p.appendage;
  table.caption = p.appendage + ": interface loads on the station (station axes, moment about "
                                "the interface point)";
  table.header = {"load",
                  "units",
                  "MA peak",
                  "MA " + t,
                  "MD peak",
                  "MD " + t,
                  "|MD| - |MA|",
                  "(|MD| - |MA|) / |MA|",
                  "max |MA - MD|",
                  "at " + t,
                  "max |MA - MD| / |MA|"};
  for (std::size_t k = 0; k < 6; ++k) {
    const Peak &a = p.byAcceleration[k], &d = p.byDisplacement[k];
    const double diff = d.peak - a.peak;
    table.rows.push_back({text((k < 3 ? "F" : "M") + a.column), text(a.units), number(a.value),
                          number(a.time), number(d.value), number(d.time), number(diff),
                          fraction(a.peak > 0 ? diff / a.peak : NAN),
                          number(p.largestDifference[k]), number(p.largestDifferenceTime[k]),
                          fraction(a.peak > 0 ? p.largestDifference[k] / a.peak : NAN)});
  }
  page.table(table);
}

/// The outputs of the default listing: the first, the peaks of each appendage's MA force and
/// moment (the largest component of each) and the last.
std::vector<std::size_t> defaultListing(const solve::ResultsReader& r,
                                        const std::vector<InterfacePeaks>& peaks) {
  std::vector<std::size_t> rows{0, r.time().size() - 1};
  for (const InterfacePeaks& p : peaks)
    for (std::size_t first : {0, 3}) {
      const auto top =
          std::max_element(p.byAcceleration.begin() + first, p.byAcceleration.begin() + first + 3,
                           [](const Peak& x, const Peak& y) { return x.peak < y.peak; });
      rows.push_back(nearestOutput(r, top->time));
    }
  return rows;
}

/// The page, written atomically, said on stderr.
void writePage(const fs::path& out, const std::string& html) {
  writeTextAtomically(out, html);
  std::cerr << "flexdyn report: wrote " << out.string() << " (" << html.size() / 1024 << " KiB)\n";
}

} // namespace

int runReport(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("results", po::value<std::string>()->required(),
                     "results file of flexdyn simulate, or sweep table of flexdyn sweep (HDF5)")(
      "out", po::value<std::string>(), "the HTML page to write (default: RESULTS with .html)")(
      "listing-times", po::value<std::string>(),
      "comma-separated times of the summary listing's blocks (the nearest outputs)");
  po::positional_options_description pos;
  pos.add("results", 1);
  po::variables_map vm;
  if (!parseOptions(kUsage, desc, pos, args, vm)) return 0;
  std::optional<std::vector<double>> times;
  if (vm.count("listing-times")) times = parseListingTimes(vm["listing-times"].as<std::string>());

  const fs::path gnuplot = findGnuplot();
  std::string command = "flexdyn report";
  for (const std::string& a : args) command += " " + a;
  if (const fs::path table = vm["results"].as<std::string>(); solve::isSweepTable(table)) {
    if (times) throw UsageError{"--listing-times: a sweep table has no listing"};
    const fs::path out = vm.count("out") ? fs::path(vm["out"].as<std::string>())
                                         : fs::path(table).replace_extension(".html");
    writePage(out, sweepReport(solve::readSweepTable(table), command, gnuplot).text());
    return 0;
  }
  const solve::ResultsReader reader(vm["results"].as<std::string>());
  const std::string file = reader.file().string();
  const std::string kind = reader.rootAttribute("kind").value_or("");
  if (kind != "simulate")
    throw std::runtime_error(file + ": not a flexdyn simulate results file (kind " +
                             (kind.empty() ? std::string("not recorded") : "'" + kind + "'") +
                             "): flexdyn report reads those");
  if (const std::string w = reader.incompleteWarning(); !w.empty())
    std::cerr << "warning: " << w << "\n";
  const fs::path out = vm.count("out") ? fs::path(vm["out"].as<std::string>())
                                       : fs::path(reader.file()).replace_extension(".html");
  std::vector<std::size_t> listed;
  if (times)
    for (double t : *times) listed.push_back(nearestOutput(reader, t));

  std::optional<solve::Scenario> scenario;
  std::string noScenario = "the results file records no scenario";
  if (const auto text = reader.rootAttribute("scenario")) try {
      scenario = solve::parseScenario(*text, reader.rootAttribute("scenario_file").value_or(""));
    } catch (const solve::ScenarioError& e) {
      noScenario = std::string("its scenario does not read: ") + e.what();
    }

  HtmlPage page("flexdyn report: " + reader.file().filename().string());
  page.heading(1, "Loads report: " + reader.file().filename().string());
  if (reader.status() != "complete")
    page.banner(reader.status() == "failed" ? "error" : "warning",
                "The run is " + reader.status() + ": " + reader.incompleteWarning());
  HtmlTable provenance;
  provenance.id = "provenance";
  provenance.header = {"item", "value"};
  provenance.rows = {{text("results file"), text(file)},
                     {text("status"), text(reader.status())},
                     {text("written by"), text(reader.rootAttribute("tool_version").value_or("-"))},
                     {text("its command"), text(reader.rootAttribute("command").value_or("-"))},
                     {text("report by"), text("flexdyn " FLEXDYN_VERSION)},
                     {text("report command"), text(command)}};
  page.table(provenance);
  addModelSection(page, reader, scenario, noScenario);

  page.heading(2, "Peak interface loads", "peaks");
  page.paragraph("Per appendage and component: the value at the largest |load| over the whole "
                 "run and the time it first occurs, by the modal-acceleration (MA) and the "
                 "modal-displacement (MD) method; the difference of the two peaks, and the "
                 "largest difference of the two histories, each also relative to the MA peak.");
  std::vector<InterfacePeaks> peaks;
  for (const std::string& J : reader.groups("/loads"))
    if (reader.hasDataset("/loads/" + J + "/modal_acceleration/force")) {
      peaks.push_back(interfacePeaks(reader, J));
      peakTable(page, peaks.back(), reader.timeUnits());
    }
  if (peaks.empty()) page.paragraph("The results hold no interface loads.");

  PlotBuilder loads(reader, "report");
  loads.loads(LoadLayout::Panels);
  page.heading(2, "Interface and section loads", "loads");
  addFigures(page, loads.figures, gnuplot);

  page.heading(2, "Attitude and hinges", "attitude");
  PlotBuilder motion(reader, "report");
  motion.panels("attitude", "station attitude and rate",
                {"/states/attitude_euler_321_deg", "/states/attitude", "/states/rate"});
  for (const std::string& J : reader.groups("/states"))
    motion.panels("hinges_" + fileStem(J), J + " hinges",
                  {"/states/" + J + "/hinge_angles", "/states/" + J + "/hinge_rates",
                   "/loads/" + J + "/hinge_torque"});
  if (motion.figures.size() < 2) page.paragraph("The results hold no hinge histories.");
  addFigures(page, motion.figures, gnuplot);

  page.heading(2, "Summary listing (Figure 6)", "listing");
  if (!times) listed = defaultListing(reader, peaks);
  std::sort(listed.begin(), listed.end());
  listed.erase(std::unique(listed.begin(), listed.end()), listed.end());
  std::string at;
  for (std::size_t k : listed) at += (at.empty() ? "" : ", ") + brief(reader.time()[k]);
  if (!scenario) {
    page.paragraph("Not available: " + noScenario + ".");
  } else {
    try {
      const std::string listing = summaryListing(reader, *scenario, listed);
      page.paragraph("At t = " + at + " " + reader.timeUnits() + ".");
      page.preformatted(listing);
    } catch (const std::exception& e) {
      page.paragraph(std::string("Not available: the scenario cannot be set up again (") +
                     e.what() + ").");
    }
  }

  writePage(out, page.text());
  return 0;
}

} // namespace flexdyn::cli
