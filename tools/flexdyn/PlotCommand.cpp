// flexdyn plot RESULTS.h5 [--what ...] [--datasets ...] --out DIR [--format ...]: time
// histories of a results file as PNG and SVG through gnuplot.
//
//   loads     /loads/<J>/{modal_acceleration,modal_displacement}/{force,moment} [nt,3] and
//             /loads/<J>/sections/<cut>/[modal_displacement/]{force,moment}: one plot per
//             component with both methods; --layout panels: one plot per interface or cut,
//             its six components as panels (force left, moment right)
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
#include "PlotBuilder.hpp"

#include "solve/ResultsReader.hpp"
#include "synth/ModalDatabase.hpp"

#include <algorithm>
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
int renderFigures(const std::vector<NamedPlot>& figures, const std::string& outDir,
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
  for (const NamedPlot& f : figures)
    for (const auto& [fmt, ext] : formats) {
      writeAtomically(out / (f.stem + ext), [&, fmt = fmt](const fs::path& tmp) {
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
  std::vector<NamedPlot> figures;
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
    NamedPlot f;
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
      "format", po::value<std::string>()->default_value("both"), "png | svg | both")(
      "layout", po::value<std::string>()->default_value("separate"),
      "loads: separate (a plot per component) | panels (a plot per interface, six panels)");
  po::positional_options_description pos;
  pos.add("results", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn plot RESULTS.h5 [--what loads|attitude|hinges|modes|control|all] "
                    "[--datasets /a,/b] --out DIR [--format png|svg|both] "
                    "[--layout separate|panels]\n"
                    "       flexdyn plot DB.h5 --what campbell [--component NAME] --out DIR",
                    desc, pos, args, vm))
    return 0;

  const std::string format = vm["format"].as<std::string>();
  if (format != "png" && format != "svg" && format != "both")
    throw UsageError{"--format must be png, svg or both, not '" + format + "'"};
  const std::string layoutName = vm["layout"].as<std::string>();
  if (layoutName != "separate" && layoutName != "panels")
    throw UsageError{"--layout must be separate or panels, not '" + layoutName + "'"};
  const LoadLayout layout = layoutName == "panels" ? LoadLayout::Panels : LoadLayout::Separate;
  std::string what =
      vm.count("what") ? vm["what"].as<std::string>() : (vm.count("datasets") ? "" : "all");
  if (!what.empty() && what != "all" && what != "loads" && what != "control" &&
      what != "campbell" && what != "attitude" && what != "hinges" && what != "modes")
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
  PlotBuilder b(reader, "plot");
  const std::string file = reader.file().string();
  if (what == "loads" || what == "all")
    if (b.loads(layout) == 0 && what == "loads")
      throw std::runtime_error(file + ": no interaction loads (/loads/<J>/modal_*/force|moment)");
  std::set<std::string> taken;
  for (const std::string kind : {"attitude", "hinges", "modes"})
    if (what == kind || what == "all")
      if (b.states(PlotBuilder::stateKeys(kind), taken) == 0 && what == kind)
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
