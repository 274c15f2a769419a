#include "PlotBuilder.hpp"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>

namespace flexdyn::cli {

namespace {

constexpr size_t kMaxCurves = 8; // wider datasets are split over several plots

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

} // namespace

std::string fileStem(const std::string& path) {
  std::string s;
  for (char c : path.substr(path.find_first_not_of('/')))
    s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return s;
}

PlotBuilder::PlotBuilder(const solve::ResultsReader& r, std::string tool)
    : r_(r), tool_(std::move(tool)) {
  timeLabel_ = "time " + unitLabel(r.timeUnits(), "/time");
  title_ = r.file().filename().string();
}

const std::vector<std::string>& PlotBuilder::stateKeys(const std::string& kind) {
  static const std::map<std::string, std::vector<std::string>> kKeys = {
      {"attitude", {"attitude", "quaternion", "euler", "rate"}},
      {"hinges", {"hinge", "theta"}},
      {"modes", {"mode", "modal", "xi"}}};
  return kKeys.at(kind);
}

/// "[units]", or "[-]" with a note on stderr when the file does not say.
std::string PlotBuilder::unitLabel(const std::string& units, const std::string& what) {
  if (!units.empty()) return "[" + units + "]";
  if (noted_.insert(what).second)
    std::cerr << "flexdyn " << tool_ << ": note: " << what
              << " has no units attribute; labelled '-'\n";
  return "[-]";
}

size_t PlotBuilder::loads(LoadLayout layout) {
  const size_t before = figures.size();
  for (const std::string& J : r_.groups("/loads")) {
    const std::string base = "/loads/" + J;
    wrenchPlots(layout, J + " interaction", "loads_" + fileStem(J), base + "/modal_acceleration",
                base + "/modal_displacement");
    for (const std::string& cut : r_.groups(base + "/sections"))
      wrenchPlots(layout, J + " section " + cut,
                  "loads_" + fileStem(J) + "_section_" + fileStem(cut), base + "/sections/" + cut,
                  base + "/sections/" + cut + "/modal_displacement");
  }
  return figures.size() - before;
}

/// {acceleration, displacement}/{force, moment} [nt,3], the two methods as two curves of each
/// component; nothing if neither group has the quantity.
void PlotBuilder::wrenchPlots(LoadLayout layout, const std::string& label, const std::string& stem,
                              const std::string& byAcceleration,
                              const std::string& byDisplacement) {
  const std::string force = r_.rootAttribute("units_force").value_or(""),
                    length = r_.rootAttribute("units_length").value_or("");
  NamedPlot panels; // LoadLayout::Panels: the whole interface
  panels.stem = stem;
  panels.plot.title = title_ + ": " + label + " loads";
  panels.plot.columns = 2;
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
      PlotPanel p;
      p.title = q + " " + axis;
      p.ylabel =
          q + " " + axis + " " + unitLabel(methods.front().second.units, byAcceleration + "/" + q);
      for (const auto& [name, s] : methods) {
        PlotCurve curve;
        curve.title = name;
        for (size_t i = 0; i < r_.time().size(); ++i) curve.y.push_back(s.values[3 * i + c]);
        p.curves.push_back(std::move(curve));
      }
      if (layout == LoadLayout::Panels) {
        panels.plot.panels.push_back(std::move(p));
        continue;
      }
      NamedPlot f;
      f.stem = stem + "_" + q + "_" + axis;
      f.plot.title = title_ + ": " + label + " " + p.title;
      f.plot.ylabel = p.ylabel;
      f.plot.curves = std::move(p.curves);
      add(std::move(f));
    }
  }
  if (!panels.plot.panels.empty()) add(std::move(panels));
}

size_t PlotBuilder::states(const std::vector<std::string>& keys, std::set<std::string>& taken) {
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

size_t PlotBuilder::control() {
  const size_t before = figures.size();
  for (const std::string& path : r_.datasets("/control"))
    if (path.find('/', std::string("/control/").size()) == std::string::npos &&
        path != "/control/events")
      if (auto s = history(path)) dataset(std::move(*s), {});
  for (const std::string& system : r_.groups("/control")) {
    NamedPlot f;
    f.stem = "control_" + fileStem(system);
    f.plot.title = title_ + ": control system " + system;
    std::map<std::string, size_t> panelOfUnits;
    for (const std::string& path : r_.datasets("/control/" + system)) {
      const auto s = history(path);
      if (!s) continue;
      const std::string units = unitLabel(s->units, path);
      const auto [it, fresh] = panelOfUnits.emplace(units, f.plot.panels.size());
      if (fresh) f.plot.panels.push_back({units, {}, ""});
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

size_t PlotBuilder::panels(const std::string& stem, const std::string& label,
                           const std::vector<std::string>& paths) {
  NamedPlot f;
  f.stem = stem;
  f.plot.title = title_ + ": " + label;
  for (const std::string& path : paths) {
    const auto s = r_.hasDataset(path) ? history(path) : std::nullopt;
    if (!s) continue;
    const std::string name = path.substr(path.rfind('/') + 1);
    const std::uint64_t k = s->dims.size() == 2 ? s->dims[1] : 1;
    PlotPanel p{name + " " + unitLabel(s->units, path), {}, path};
    for (std::uint64_t c = 0; c < k; ++c) {
      PlotCurve curve{s->columns.size() == k ? s->columns[c] : std::to_string(c), {}};
      for (size_t i = 0; i < r_.time().size(); ++i) curve.y.push_back(s->values[i * k + c]);
      p.curves.push_back(std::move(curve));
    }
    f.plot.panels.push_back(std::move(p));
  }
  if (f.plot.panels.empty()) return 0;
  add(std::move(f));
  return 1;
}

/// The dataset at `path` if it is a history ([nt] or [nt,k]).
std::optional<solve::ResultsSeries> PlotBuilder::history(const std::string& path) const {
  solve::ResultsSeries s = r_.read(path);
  if (s.dims.empty() || s.dims[0] != r_.time().size() || s.dims.size() > 2) return std::nullopt;
  return s;
}

void PlotBuilder::dataset(solve::ResultsSeries s, const std::vector<std::uint64_t>& select) {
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
      s.path.substr(s.path.rfind('/') + 1) + " " + unitLabel(s.units, s.path);
  for (size_t first = 0; first < columns.size(); first += kMaxCurves) {
    NamedPlot f;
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

void PlotBuilder::requireTime(const solve::ResultsSeries& s) const {
  if (s.dims.empty() || s.dims[0] != r_.time().size())
    throw std::runtime_error(
        r_.file().string() + ": " + s.path + ": " +
        (s.dims.empty() ? std::string("scalar") : std::to_string(s.dims[0]) + " rows") +
        ", /time has " + std::to_string(r_.time().size()) + " samples");
}

void PlotBuilder::add(NamedPlot f) {
  f.plot.xlabel = timeLabel_;
  f.plot.x = &r_.time();
  std::string stem = f.stem;
  for (int k = 2; stems_.count(stem); ++k) stem = f.stem + "-" + std::to_string(k);
  stems_.insert(stem);
  f.stem = stem;
  figures.push_back(std::move(f));
}

} // namespace flexdyn::cli
