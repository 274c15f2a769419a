#include "ReportModel.hpp"

#include "PeakFinder.hpp"

#include "synth/ModalDatabase.hpp"
#include "synth/Participation.hpp"

#include <filesystem>

namespace flexdyn::cli {

namespace {

HtmlCell text(const std::string& s) {
  return {s, ""};
}
HtmlCell number(double v) {
  return {brief(v), exact(v)};
}

/// Columns of the modal coordinates of `body` in the results (modes, or a spinning appendage's
/// pairs), 0 when it has none.
std::uint64_t modesInResults(const solve::ResultsReader& r, const std::string& body) {
  for (const char* leaf : {"/modes", "/modal_z1"})
    if (const std::string p = "/states/" + body + leaf; r.hasDataset(p)) {
      const solve::ResultsSeries s = r.read(p);
      return s.dims.size() == 2 ? s.dims[1] : 1;
    }
  return 0;
}

/// The 0-based modes a component reference keeps (solve's mode choice: rigid-body modes never).
std::vector<std::int64_t> keptModes(const solve::ComponentRef& ref,
                                    const synth::ComponentModes& c) {
  std::vector<std::int64_t> out;
  switch (ref.modes.kind) {
  case solve::ModeChoice::Kind::All:
    return synth::elasticModes(c);
  case solve::ModeChoice::Kind::Selected:
    if (c.selection)
      for (std::int64_t m : c.selection->modes)
        if (m >= 0 && m < c.shapes.cols() && synth::isElasticMode(c, m)) out.push_back(m);
    return out;
  case solve::ModeChoice::Kind::List:
    for (std::int64_t k : ref.modes.numbers) out.push_back(k - 1);
    return out;
  }
  return out;
}

std::string modeChoice(const solve::ModeChoice& m) {
  if (m.kind == solve::ModeChoice::Kind::All) return "all elastic modes";
  if (m.kind == solve::ModeChoice::Kind::Selected) return "the stored selection";
  std::string s;
  for (std::int64_t k : m.numbers) s += (s.empty() ? "" : ", ") + std::to_string(k);
  return "modes " + s;
}

/// The kept modes of one component: frequency, generalized mass and, when the database holds
/// participation, MPF per direction with their sums; or why not.
void modeTable(HtmlPage& page, const std::string& body, const solve::ComponentRef& ref,
               std::uint64_t inResults) {
  const std::string where = ref.database.string() + ", component " + ref.component;
  if (!std::filesystem::is_regular_file(ref.database)) {
    page.paragraph(body + ": the modal database " + ref.database.string() +
                   " is not there: frequencies and participation not available.");
    return;
  }
  synth::ComponentModes c;
  try {
    const synth::ModalDatabase db = synth::ModalDatabase::open(ref.database);
    c = db.readComponent(ref.component);
  } catch (const std::exception& e) {
    page.paragraph(body + ": " + where + " cannot be read (" + e.what() +
                   "): frequencies and participation not available.");
    return;
  }
  if (c.complexModes) {
    page.paragraph(body + ": complex (spinning) modes of " + where + " at " +
                   brief(c.complexModes->spinRate) + " rad/" + c.units.time + ": " +
                   std::to_string(inResults) + " pairs kept of " +
                   std::to_string(c.complexModes->frequencyHz.size()) + ".");
    return;
  }
  const std::vector<std::int64_t> kept = keptModes(ref, c);
  HtmlTable t;
  t.id = "modes-" + body;
  t.caption = body + ": " + std::to_string(kept.size()) + " modes kept of " + where;
  t.header = {"mode", "frequency [Hz]", "generalized mass [" + c.units.mass + "]"};
  const bool mpf = c.participation.has_value();
  static const char* kDirections[] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  if (mpf)
    for (const char* d : kDirections) t.header.push_back(std::string("MPF ") + d);
  Eigen::Matrix<double, 1, 6> sum = Eigen::Matrix<double, 1, 6>::Zero();
  for (std::int64_t m : kept) {
    if (m < 0 || m >= c.frequencyHz.size()) continue;
    std::vector<HtmlCell> row{text(std::to_string(m + 1)), number(c.frequencyHz[m]),
                              number(c.generalizedMass[m])};
    if (mpf)
      for (int d = 0; d < 6; ++d) {
        row.push_back(number(c.participation->mpf(m, d)));
        sum[d] += c.participation->mpf(m, d);
      }
    t.rows.push_back(std::move(row));
  }
  if (mpf) {
    std::vector<HtmlCell> row{text("sum"), text(""), text("")};
    for (int d = 0; d < 6; ++d) row.push_back(number(sum[d]));
    t.rows.push_back(std::move(row));
  }
  page.table(t);
  if (!mpf)
    page.paragraph(body + ": " + where +
                   " holds no participation (flexdyn select writes it): MPF not available.");
  if (kept.size() != inResults)
    page.banner("warning", body + ": the database now gives " + std::to_string(kept.size()) +
                               " modes, the results hold " + std::to_string(inResults) +
                               ": the database changed after the run.");
}

} // namespace

void addModelSection(HtmlPage& page, const solve::ResultsReader& r,
                     const std::optional<solve::Scenario>& scenario, const std::string& why) {
  page.heading(2, "Model", "model");
  HtmlTable run;
  run.id = "run";
  run.header = {"item", "value"};
  for (const auto& [label, attribute] :
       std::vector<std::pair<std::string, std::string>>{{"scenario file", "scenario_file"},
                                                        {"databases", "databases"},
                                                        {"analysis", "analysis"},
                                                        {"integrator", "integrator"},
                                                        {"forces", "forces"},
                                                        {"load axes", "load_axes"}})
    run.rows.push_back({text(label), text(r.rootAttribute(attribute).value_or("-"))});
  std::string units;
  for (const char* u : {"length", "mass", "time", "force"})
    units += std::string(units.empty() ? "" : ", ") + u + " " +
             r.rootAttribute(std::string("units_") + u).value_or("-");
  run.rows.push_back({text("units"), text(units)});
  run.rows.push_back({text("outputs"), text(std::to_string(r.time().size()) +
                                            " from t = " + brief(r.time().front()) + " to " +
                                            brief(r.time().back()) + " " + r.timeUnits())});
  page.table(run);
  if (!scenario) {
    page.paragraph("The components are not known: " + why);
    return;
  }
  HtmlTable parts;
  parts.id = "components";
  parts.header = {"component",  "role",       "database",    "database component",
                  "attachment", "hinge axes", "modes asked", "modal coordinates in the results"};
  const solve::StationSpec& st = scenario->station;
  std::string stationDb = "-", stationComponent = "-", stationModes = "rigid";
  if (st.flexible) {
    stationDb = st.flexible->database.string();
    stationComponent = st.flexible->component;
    stationModes = modeChoice(st.flexible->modes);
  } else if (st.rigid) {
    stationModes = "rigid, mass " + brief(st.rigid->mass) + " " + scenario->units.mass;
  }
  parts.rows.push_back({text(st.name), text("station"), text(stationDb), text(stationComponent),
                        text("-"), text("-"), text(stationModes),
                        text(std::to_string(modesInResults(r, st.name)))});
  for (const solve::AppendageSpec& a : scenario->appendages) {
    const std::string attach = a.attachGrid ? "station grid " + std::to_string(*a.attachGrid)
                                            : "point (" + brief(a.attachPoint.x()) + ", " +
                                                  brief(a.attachPoint.y()) + ", " +
                                                  brief(a.attachPoint.z()) + ")";
    parts.rows.push_back({text(a.name), text("appendage"), text(a.ref.database.string()),
                          text(a.ref.component), text(attach),
                          text(std::to_string(a.hingeAxes.size())), text(modeChoice(a.ref.modes)),
                          text(std::to_string(modesInResults(r, a.name)))});
  }
  page.table(parts);
  if (st.flexible) modeTable(page, st.name, *st.flexible, modesInResults(r, st.name));
  for (const solve::AppendageSpec& a : scenario->appendages)
    modeTable(page, a.name, a.ref, modesInResults(r, a.name));
}

} // namespace flexdyn::cli
