#include "SweepReport.hpp"

#include "PeakFinder.hpp"
#include "ReportFigures.hpp"
#include "SweepFigures.hpp"

#include <algorithm>
#include <cmath>

namespace flexdyn::cli {

namespace {

HtmlCell label(const std::string& s) {
  return {s, ""};
}
/// A number, or "-" for the NaN of a case that did not run.
HtmlCell value(double v) {
  if (std::isnan(v)) return label("-");
  return {brief(v), exact(v)};
}
HtmlCell whole(std::int64_t v) {
  return {std::to_string(v), std::to_string(v)};
}

void casesTable(HtmlPage& page, const solve::SweepTable& t) {
  HtmlTable table;
  table.id = "cases";
  table.caption = "Each case's inputs and how it ended";
  table.header = {"case", "status", "message"};
  for (const solve::SweepInput& in : t.inputs) table.header.push_back(withUnits(in.name, in.units));
  table.header.push_back("attitude error [rad]");
  for (std::size_t i = 0; i < t.index.size(); ++i) {
    std::vector<HtmlCell> row{whole(t.index[i]), label(t.status[i]), label(t.message[i])};
    for (const solve::SweepInput& in : t.inputs) row.push_back(value(in.values[i]));
    row.push_back(value(t.attitudeErrorPeak[i]));
    table.rows.push_back(std::move(row));
  }
  page.table(table);
}

void envelopeTable(HtmlPage& page, const AppendageLoads& a, const std::string& timeUnits) {
  HtmlTable table;
  table.id = "envelope-" + a.name;
  table.caption = a.name + ": the largest interface load over the cases (station axes, moment "
                           "about the interface point), by each method, and the case of each";
  const std::string t = "t [" + timeUnits + "]";
  table.header = {"load",    "units",   "MA peak", "MA " + t,
                  "MA case", "MD peak", "MD " + t, "MD case"};
  for (int q = 0; q < 2; ++q)
    for (std::size_t c = 0; c < 3; ++c) {
      const solve::SweepPeaks &ma = *a.of[0][q], &md = *a.of[1][q];
      table.rows.push_back({label((q == 0 ? "F" : "M") + ma.columns[c]), label(ma.units),
                            value(ma.envelopeSigned[c]), value(ma.envelopeTime[c]),
                            whole(ma.envelopeCase[c]), value(md.envelopeSigned[c]),
                            value(md.envelopeTime[c]), whole(md.envelopeCase[c])});
    }
  page.table(table);
}

void otherEnvelopes(HtmlPage& page, const solve::SweepTable& t,
                    const std::vector<const solve::SweepPeaks*>& rest) {
  HtmlTable table;
  table.id = "envelope-other";
  table.caption = "The largest attitude error and the other tabulated peaks over the cases";
  table.header = {"quantity", "column", "units", "peak", "t [" + t.attribute("units_time") + "]",
                  "case"};
  table.rows.push_back({label("attitude error (" + t.attitudeErrorSource + ")"), label("-"),
                        label("rad"), value(t.envelopeAttitudeError),
                        value(t.envelopeAttitudeErrorTime), whole(t.envelopeAttitudeErrorCase)});
  for (const solve::SweepPeaks* p : rest)
    for (std::size_t c = 0; c < p->columns.size(); ++c)
      table.rows.push_back({label(p->path), label(p->columns[c]), label(p->units),
                            value(p->envelopeSigned[c]), value(p->envelopeTime[c]),
                            whole(p->envelopeCase[c])});
  page.table(table);
}

} // namespace

HtmlPage sweepReport(const solve::SweepTable& t, const std::string& command,
                     const std::filesystem::path& gnuplot) {
  const std::string name = t.file.filename().string();
  HtmlPage page("flexdyn report: " + name);
  page.heading(1, "Sweep report: " + name);
  const std::int64_t failed = t.counts.at("failed"), ok = t.counts.at("ok");
  if (t.attribute("status") != "complete")
    page.banner("warning", "The sweep is " + t.attribute("status") + ": " +
                               std::to_string(t.counts.at("interrupted")) + " cases interrupted, " +
                               std::to_string(t.counts.at("not_run")) + " not run.");
  if (failed > 0) {
    std::string which;
    for (std::size_t i = 0; i < t.status.size(); ++i)
      if (t.status[i] == "failed")
        which += (which.empty() ? "" : "; ") + std::to_string(t.index[i]) + ": " + t.message[i];
    page.banner("error", std::to_string(failed) + " of " + std::to_string(t.counts.at("cases")) +
                             " cases failed (" + which + ").");
  }
  HtmlTable provenance;
  provenance.id = "provenance";
  provenance.header = {"item", "value"};
  std::string units;
  for (const char* u : {"length", "mass", "time", "force"})
    units +=
        std::string(units.empty() ? "" : ", ") + u + " " + t.attribute(std::string("units_") + u);
  provenance.rows = {
      {label("sweep table"), label(t.file.string())},
      {label("status"), label(t.attribute("status"))},
      {label("cases"),
       label(std::to_string(t.counts.at("cases")) + ": " + std::to_string(ok) + " ok, " +
             std::to_string(failed) + " failed, " + std::to_string(t.counts.at("interrupted")) +
             " interrupted, " + std::to_string(t.counts.at("not_run")) + " not run")},
      {label("sweep file"), label(t.attribute("sweep_file"))},
      {label("base scenario"), label(t.attribute("scenario_file"))},
      {label("units"), label(units)},
      {label("written by"), label(t.attribute("tool_version"))},
      {label("its command"), label(t.attribute("command"))},
      {label("report by"), label("flexdyn " FLEXDYN_VERSION)},
      {label("report command"), label(command)}};
  page.table(provenance);

  page.heading(2, "Cases", "cases");
  page.paragraph("One row per case, in case order: the value each varied parameter took, how "
                 "the case ended and, for a case that is not ok, why; its largest attitude "
                 "error. Each case's scenario and results are in the sweep's cases/NNNN folder.");
  casesTable(page, t);

  const SweepLoads loads = sweepLoads(t);
  page.heading(2, "Envelope of the peak interface loads", "envelope");
  page.paragraph("Over the ok cases, per appendage and component: the value at the largest "
                 "|load| of any case, when it occurs in that case's run and which case it is, "
                 "by the modal-acceleration (MA) and the modal-displacement (MD) method.");
  if (ok == 0) page.paragraph("No case is ok: there is no envelope.");
  for (const AppendageLoads& a : loads.appendages)
    envelopeTable(page, a, t.attribute("units_time"));
  otherEnvelopes(page, t, loads.rest);

  page.heading(2, "Peaks against the parameters", "parameters");
  page.paragraph("Each case's peak |load| at each interface (both methods), its attitude error "
                 "and the other tabulated peaks, against each varied parameter; one marker per "
                 "ok case.");
  const SweepFigures figures(t);
  if (t.inputs.empty()) page.paragraph("The sweep varies no parameter.");
  addFigures(page, figures.figures, gnuplot);

  page.heading(2, "Sweep file", "sweep");
  page.preformatted(t.attribute("sweep"));
  return page;
}

} // namespace flexdyn::cli
