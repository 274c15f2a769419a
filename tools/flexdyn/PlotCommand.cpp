// flexdyn plot RESULTS.h5 [--what ...] [--datasets ...] --out DIR [--format ...]: time
// histories of a results file as PNG and SVG through gnuplot.
//
//   loads     /loads/<J>/{modal_acceleration,modal_displacement}/{force,moment} [nt,3] and
//             /loads/<J>/sections/<cut>/[modal_displacement/]{force,moment}: one plot per
//             component with both methods
//   attitude  /states/... whose name has "attitude", "quaternion", "euler" or "rate"
//   hinges    /states/... whose name has "hinge" or "theta"
//   modes     /states/... whose name has "mode", "modal" or "xi"
//   control   one figure per control system (/control/<system>/...: its signals against time,
//             a panel per unit), and /control/torque (not /control/events)
//   --datasets /a,/b   any [nt] or [nt,k] dataset; /a[i] one column, /a[i,j] a [nt,m,n] slice
//   campbell  a modal database's campbell/ tables: frequency against spin rate, with the
//             1x and 2x spin lines (flexdyn modes --spin-rates)
#include "AtomicOutput.hpp"
#include "Gnuplot.hpp"
#include "Options.hpp"

#include "solve/ResultsReader.hpp"
#include "synth/ModalDatabase.hpp"

#include <algorithm>
#include <cctype>
#include <deque>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

namespace flexdyn::cli {

namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxCurves = 8; // wider datasets are split over several plots

struct Named {
  std::string stem; // output file name without extension
  Plot plot;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string fileStem(const std::string& path) {
  std::string s;
  for (char c : path.substr(path.find_first_not_of('/')))
    s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return s;
}

/// "[units]", or "[-]" with a note on stderr when the file does not say.
std::string unitLabel(const std::string& units, const std::string& what,
                      std::set<std::string>& noted) {
  if (!units.empty()) return "[" + units + "]";
  if (noted.insert(what).second)
    std::cerr << "flexdyn plot: note: " << what << " has no units attribute; labelled '-'\n";
  return "[-]";
}

/// Parses "/path", "/path[i]" or "/path[i,j,...]" (0-based trailing indices).
std::pair<std::string, std::vector<std::uint64_t>> parseSelector(const std::string& spec) {
  const auto open = spec.find('[');
  if (open == std::string::npos) return {spec, {}};
  if (spec.back() != ']') throw UsageError{"--datasets: malformed selector '" + spec + "'"};
  std::vector<std::uint64_t> idx;
  std::stringstream ss(spec.substr(open + 1, spec.size() - open - 2));
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty() || item.find_first_not_of("0123456789 ") != std::string::npos)
      throw UsageError{"--datasets: index '" + item + "' in '" + spec + "' is not a number >= 0"};
    idx.push_back(std::stoull(item));
  }
  return {spec.substr(0, open), idx};
}

class PlotBuilder {
public:
  explicit PlotBuilder(const solve::ResultsReader& r) : r_(r) {
    timeLabel_ = "time " + unitLabel(r.timeUnits(), "/time", noted_);
    title_ = r.file().filename().string();
  }

  std::vector<Named> figures;

  /// Interaction loads and section loads, both methods on one plot per component. Returns the
  /// number of plots added.
  size_t loads() {
    const size_t before = figures.size();
    for (const std::string& J : r_.groups("/loads")) {
      const std::string base = "/loads/" + J;
      wrenchPlots(J + " interaction", "loads_" + fileStem(J), base + "/modal_acceleration",
                  base + "/modal_displacement");
      for (const std::string& cut : r_.groups(base + "/sections"))
        wrenchPlots(J + " section " + cut, "loads_" + fileStem(J) + "_section_" + fileStem(cut),
                    base + "/sections/" + cut, base + "/sections/" + cut + "/modal_displacement");
    }
    return figures.size() - before;
  }

  /// One plot per component of {acceleration, displacement}/{force, moment} [nt,3], the two
  /// methods as two curves; nothing if neither group has the quantity.
  void wrenchPlots(const std::string& label, const std::string& stem,
                   const std::string& byAcceleration, const std::string& byDisplacement) {
    const std::string force = r_.rootAttribute("units_force").value_or(""),
                      length = r_.rootAttribute("units_length").value_or("");
    for (const std::string q : {"force", "moment"}) {
      std::vector<std::pair<std::string, solve::ResultsSeries>> methods;
      for (const auto& [name, group] :
           {std::pair<std::string, std::string>{"modal acceleration", byAcceleration},
            {"modal displacement", byDisplacement}}) {
        const std::string path = group + "/" + q;
        if (!r_.hasDataset(path)) continue;
        solve::ResultsSeries s = r_.read(path);
        requireTime(s);
        if (s.dims.size() != 2 || s.dims[1] != 3)
          throw std::runtime_error(r_.file().string() + ": " + path + ": expected [nt,3]");
        if (s.units.empty() && !force.empty())
          s.units = q == "force" ? force : length.empty() ? "" : force + "*" + length;
        methods.emplace_back(name, std::move(s));
      }
      if (methods.empty()) continue;
      for (int c = 0; c < 3; ++c) {
        const std::string axis(1, static_cast<char>('x' + c));
        Named f;
        f.stem = stem + "_" + q + "_" + axis;
        f.plot.title = title_ + ": " + label + " " + q + " " + axis;
        f.plot.ylabel = q + " " + axis + " " +
                        unitLabel(methods.front().second.units, byAcceleration + "/" + q, noted_);
        for (const auto& [name, s] : methods) {
          PlotCurve curve;
          curve.title = name;
          for (size_t i = 0; i < r_.time().size(); ++i) curve.y.push_back(s.values[3 * i + c]);
          f.plot.curves.push_back(std::move(curve));
        }
        add(std::move(f));
      }
    }
  }

  /// Every /states dataset whose path has one of `keys`; each becomes one or more plots.
  size_t states(const std::vector<std::string>& keys, std::set<std::string>& taken) {
    const size_t before = figures.size();
    for (const std::string& path : r_.datasets("/states")) {
      const std::string name = lower(path.substr(std::string("/states/").size()));
      if (taken.count(path) || std::none_of(keys.begin(), keys.end(), [&](const std::string& k) {
            return name.find(k) != std::string::npos;
          }))
        continue;
      auto s = history(path);
      if (!s) continue;
      taken.insert(path);
      dataset(std::move(*s), {});
    }
    return figures.size() - before;
  }

  /// One figure per control system, /control/<system>/... (a panel per unit), and each history
  /// directly under /control (the loop's torque); /control/events is no history.
  size_t control() {
    const size_t before = figures.size();
    for (const std::string& path : r_.datasets("/control"))
      if (path.find('/', std::string("/control/").size()) == std::string::npos &&
          path != "/control/events")
        if (auto s = history(path)) dataset(std::move(*s), {});
    for (const std::string& system : r_.groups("/control")) {
      Named f;
      f.stem = "control_" + fileStem(system);
      f.plot.title = title_ + ": control system " + system;
      std::map<std::string, size_t> panelOfUnits;
      for (const std::string& path : r_.datasets("/control/" + system)) {
        const auto s = history(path);
        if (!s) continue;
        const std::string units = unitLabel(s->units, path, noted_);
        const auto [it, fresh] = panelOfUnits.emplace(units, f.plot.panels.size());
        if (fresh) f.plot.panels.push_back({units, {}});
        const std::string name = path.substr(path.rfind('/') + 1);
        const std::uint64_t k = s->dims.size() == 2 ? s->dims[1] : 1;
        for (std::uint64_t c = 0; c < k; ++c) {
          PlotCurve curve;
          curve.title =
              k == 1 ? name
                     : name + " " + (s->columns.size() == k ? s->columns[c] : std::to_string(c));
          for (size_t i = 0; i < r_.time().size(); ++i) curve.y.push_back(s->values[i * k + c]);
          f.plot.panels[it->second].curves.push_back(std::move(curve));
        }
      }
      if (!f.plot.panels.empty()) add(std::move(f));
    }
    return figures.size() - before;
  }

  /// The dataset at `path` if it is a history ([nt] or [nt,k]).
  std::optional<solve::ResultsSeries> history(const std::string& path) const {
    solve::ResultsSeries s = r_.read(path);
    if (s.dims.empty() || s.dims[0] != r_.time().size() || s.dims.size() > 2) return std::nullopt;
    return s;
  }

  /// One dataset (with an optional index selection) against /time.
  void dataset(solve::ResultsSeries s, const std::vector<std::uint64_t>& select) {
    requireTime(s);
    const std::string where = r_.file().string() + ": " + s.path;
    std::vector<std::uint64_t> trailing(s.dims.begin() + 1, s.dims.end());
    const std::uint64_t stride = [&] {
      std::uint64_t n = 1;
      for (auto d : trailing) n *= d;
      return n;
    }();
    std::vector<std::pair<std::string, std::uint64_t>> columns; // title, offset in a row
    if (!select.empty()) {
      if (select.size() != trailing.size())
        throw std::runtime_error(where + ": " + std::to_string(select.size()) +
                                 " indices given for a dataset of rank " +
                                 std::to_string(s.dims.size()));
      std::uint64_t off = 0;
      std::string label;
      for (size_t k = 0; k < select.size(); ++k) {
        if (select[k] >= trailing[k])
          throw std::runtime_error(where + ": index " + std::to_string(select[k]) +
                                   " out of range (dimension " + std::to_string(k + 1) + " has " +
                                   std::to_string(trailing[k]) + ")");
        off = off * trailing[k] + select[k];
        label += (k ? "," : "") + std::to_string(select[k]);
      }
      const std::uint64_t last = select.back();
      columns.push_back(
          {s.columns.size() == trailing.back() ? s.columns[last] : "[" + label + "]", off});
    } else if (trailing.empty()) {
      columns.push_back({s.path.substr(s.path.rfind('/') + 1), 0});
    } else if (trailing.size() == 1) {
      for (std::uint64_t k = 0; k < trailing[0]; ++k)
        columns.push_back({s.columns.size() == trailing[0] ? s.columns[k] : std::to_string(k), k});
    } else {
      throw std::runtime_error(where + ": rank " + std::to_string(s.dims.size()) +
                               " dataset: select a column with " + s.path + "[i,j]");
    }
    const std::string ylabel =
        s.path.substr(s.path.rfind('/') + 1) + " " + unitLabel(s.units, s.path, noted_);
    for (size_t first = 0; first < columns.size(); first += kMaxCurves) {
      Named f;
      std::string suffix;
      if (!select.empty()) {
        suffix = "";
        for (auto i : select) suffix += "_" + std::to_string(i);
      } else if (columns.size() > kMaxCurves) {
        suffix = "_" + std::to_string(first / kMaxCurves + 1);
      }
      f.stem = fileStem(s.path) + suffix;
      f.plot.title =
          title_ + ": " + s.path + (select.empty() ? "" : "[" + columns.front().first + "]");
      f.plot.ylabel = ylabel;
      for (size_t c = first; c < std::min(columns.size(), first + kMaxCurves); ++c) {
        PlotCurve curve;
        curve.title = columns[c].first;
        for (size_t i = 0; i < r_.time().size(); ++i)
          curve.y.push_back(s.values[i * stride + columns[c].second]);
        f.plot.curves.push_back(std::move(curve));
      }
      add(std::move(f));
    }
  }

private:
  void requireTime(const solve::ResultsSeries& s) const {
    if (s.dims.empty() || s.dims[0] != r_.time().size())
      throw std::runtime_error(
          r_.file().string() + ": " + s.path + ": " +
          (s.dims.empty() ? std::string("scalar") : std::to_string(s.dims[0]) + " rows") +
          ", /time has " + std::to_string(r_.time().size()) + " samples");
  }

  void add(Named f) {
    f.plot.xlabel = timeLabel_;
    f.plot.x = &r_.time();
    std::string stem = f.stem;
    for (int k = 2; stems_.count(stem); ++k) stem = f.stem + "-" + std::to_string(k);
    stems_.insert(stem);
    f.stem = stem;
    figures.push_back(std::move(f));
  }

  const solve::ResultsReader& r_;
  std::string timeLabel_, title_;
  std::set<std::string> noted_, stems_;
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> items;
  std::string cur;
  int depth = 0; // commas inside [..] belong to a selector
  for (char c : s) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      if (!cur.empty()) items.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) items.push_back(cur);
  return items;
}

/// Writes every figure into `outDir` (created; removed again if this run created it and a plot
/// fails) in the chosen formats.
int renderFigures(const std::vector<Named>& figures, const std::string& outDir,
                  const std::string& format, const fs::path& gnuplot) {
  const fs::path out = outDir;
  std::error_code ec;
  const bool created = fs::create_directories(out, ec);
  if (ec) throw std::runtime_error(out.string() + ": cannot create directory: " + ec.message());
  // A directory this run created is removed again if a plot fails (it holds only our files).
  struct RemoveOnFailure {
    fs::path dir;
    bool armed;
    ~RemoveOnFailure() {
      std::error_code e;
      if (armed) fs::remove_all(dir, e);
    }
  } guard{out, created};
  const WorkDirectory work;
  std::vector<std::pair<PlotFormat, std::string>> formats;
  if (format != "svg") formats.push_back({PlotFormat::Png, ".png"});
  if (format != "png") formats.push_back({PlotFormat::Svg, ".svg"});
  size_t written = 0;
  for (const Named& f : figures)
    for (const auto& [fmt, ext] : formats) {
      writeAtomically(out / (f.stem + ext), [&](const fs::path& tmp) {
        renderPlot(f.plot, fmt, tmp, gnuplot, work.path(), f.stem);
      });
      ++written;
    }
  guard.armed = false;
  std::cerr << "flexdyn plot: wrote " << written << " files into " << out.string() << '\n';
  return 0;
}

/// Campbell diagrams of a modal database: x axis and curves stored in `xs` / the figures.
struct CampbellFigures {
  std::deque<std::vector<double>> xs;
  std::vector<Named> figures;
};

void campbellFigures(const std::string& path, const std::optional<std::string>& component,
                     CampbellFigures& out) {
  const synth::ModalDatabase db = synth::ModalDatabase::open(path);
  const bool seconds = db.units().time == "s";
  std::vector<std::string> names = db.listComponents();
  if (component) {
    if (!db.hasComponent(*component))
      throw std::runtime_error(path + ": no component '" + *component + "'");
    names = {*component};
  }
  for (const std::string& name : names) {
    const synth::ComponentModes c = db.readComponent(name);
    if (!c.campbell) continue;
    const synth::CampbellTable& t = *c.campbell;
    const double toX = seconds ? 60 / (2 * std::numbers::pi) : 1.0; // rpm, or rad per time
    std::vector<double>& x = out.xs.emplace_back();
    for (Eigen::Index r = 0; r < t.spinRates.size(); ++r) x.push_back(t.spinRates[r] * toX);
    Named f;
    f.stem = fileStem(name) + "_campbell";
    f.plot.title = name + ": Campbell diagram (flexdyn modes --spin-rates)";
    f.plot.xlabel = seconds ? "spin rate [rpm]" : "spin rate [rad/" + db.units().time + "]";
    f.plot.ylabel = seconds ? "frequency [Hz]" : "frequency [1/" + db.units().time + "]";
    f.plot.x = &x;
    for (Eigen::Index j = 0; j < t.frequencyHz.cols(); ++j) {
      PlotCurve curve{"pair " + std::to_string(j + 1), {}};
      for (Eigen::Index r = 0; r < t.spinRates.size(); ++r) curve.y.push_back(t.frequencyHz(r, j));
      f.plot.curves.push_back(std::move(curve));
    }
    for (int k : {1, 2}) { // engine-order lines f = k Omega / 2 pi
      PlotCurve line{std::to_string(k) + "x spin", {}};
      for (Eigen::Index r = 0; r < t.spinRates.size(); ++r)
        line.y.push_back(k * t.spinRates[r] / (2 * std::numbers::pi));
      f.plot.curves.push_back(std::move(line));
    }
    out.figures.push_back(std::move(f));
  }
  if (out.figures.empty())
    throw std::runtime_error(path + ": no Campbell table (write one with flexdyn modes "
                                    "--spin-rates)");
}

} // namespace

int runPlot(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("results", po::value<std::string>()->required(), "results file (HDF5)")(
      "out", po::value<std::string>()->required(), "directory for the plots (created)")(
      "what", po::value<std::string>(),
      "loads | attitude | hinges | modes | control | all (default: all, or none with --datasets); "
      "campbell for a modal database")("component", po::value<std::string>(),
                                       "campbell: only this component")(
      "datasets", po::value<std::string>(),
      "comma-separated datasets against /time: /a ([nt] or [nt,k]), /a[i], /a[i,j]")(
      "format", po::value<std::string>()->default_value("both"), "png | svg | both");
  po::positional_options_description pos;
  pos.add("results", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn plot RESULTS.h5 [--what loads|attitude|hinges|modes|control|all] "
                    "[--datasets /a,/b] --out DIR [--format png|svg|both]\n"
                    "       flexdyn plot DB.h5 --what campbell [--component NAME] --out DIR",
                    desc, pos, args, vm))
    return 0;

  const std::string format = vm["format"].as<std::string>();
  if (format != "png" && format != "svg" && format != "both")
    throw UsageError{"--format must be png, svg or both, not '" + format + "'"};
  std::string what =
      vm.count("what") ? vm["what"].as<std::string>() : (vm.count("datasets") ? "" : "all");
  static const std::map<std::string, std::vector<std::string>> kStateKeys = {
      {"attitude", {"attitude", "quaternion", "euler", "rate"}},
      {"hinges", {"hinge", "theta"}},
      {"modes", {"mode", "modal", "xi"}}};
  if (!what.empty() && what != "all" && what != "loads" && what != "control" &&
      what != "campbell" && !kStateKeys.count(what))
    throw UsageError{
        "--what must be loads, attitude, hinges, modes, control, all or campbell, not '" + what +
        "'"};
  if (what == "campbell" && vm.count("datasets"))
    throw UsageError{"--datasets plots a results file, not a Campbell table"};

  // Everything is read and checked before gnuplot runs or the directory is created.
  const fs::path gnuplot = findGnuplot();
  CampbellFigures campbell;
  if (what == "campbell") {
    std::optional<std::string> component;
    if (vm.count("component")) component = vm["component"].as<std::string>();
    campbellFigures(vm["results"].as<std::string>(), component, campbell);
    return renderFigures(campbell.figures, vm["out"].as<std::string>(), format, gnuplot);
  }
  const solve::ResultsReader reader(vm["results"].as<std::string>());
  if (const std::string w = reader.incompleteWarning(); !w.empty())
    std::cerr << "warning: " << w << "\n";
  PlotBuilder b(reader);
  const std::string file = reader.file().string();
  if (what == "loads" || what == "all")
    if (b.loads() == 0 && what == "loads")
      throw std::runtime_error(file + ": no interaction loads (/loads/<J>/modal_*/force|moment)");
  std::set<std::string> taken;
  for (const std::string kind : {"attitude", "hinges", "modes"})
    if (what == kind || what == "all")
      if (b.states(kStateKeys.at(kind), taken) == 0 && what == kind)
        throw std::runtime_error(file + ": no " + kind + " histories under /states");
  if (what == "control" || what == "all")
    if (b.control() == 0 && what == "control")
      throw std::runtime_error(file + ": no control-system histories under /control");
  if (vm.count("datasets")) {
    const std::vector<std::string> items = splitList(vm["datasets"].as<std::string>());
    if (items.empty()) throw UsageError{"--datasets: empty list"};
    for (const std::string& item : items) {
      auto [path, select] = parseSelector(item);
      if (path.empty() || path.front() != '/') path.insert(path.begin(), '/');
      if (!reader.hasDataset(path))
        throw std::runtime_error(file + ": " + path + ": no such dataset");
      b.dataset(reader.read(path), select);
    }
  }
  if (b.figures.empty())
    throw std::runtime_error(file + ": nothing to plot (no /loads or /states histories; name "
                                    "datasets with --datasets)");

  return renderFigures(b.figures, vm["out"].as<std::string>(), format, gnuplot);
}

} // namespace flexdyn::cli
