#include "SweepFigures.hpp"

#include <algorithm>

namespace flexdyn::cli {

std::string withUnits(const std::string& name, const std::string& units) {
  return units.empty() ? name : name + " [" + units + "]";
}

namespace {

constexpr const char* kMethods[] = {"modal_acceleration", "modal_displacement"};
constexpr const char* kQuantities[] = {"force", "moment"};

/// The figures of each peak against one input, over the ok cases in the input's order.
class ParameterFigures {
public:
  ParameterFigures(const solve::SweepTable& t, const solve::SweepInput& in, std::vector<double>& x)
      : in_(in), x_(x) {
    for (std::size_t i = 0; i < t.status.size(); ++i)
      if (t.status[i] == "ok") cases_.push_back(i);
    std::stable_sort(cases_.begin(), cases_.end(),
                     [&](std::size_t a, std::size_t b) { return in.values[a] < in.values[b]; });
    for (std::size_t i : cases_) x_.push_back(in.values[i]);
    xlabel_ = withUnits(in.name, in.units);
  }
  bool empty() const { return cases_.empty(); }

  /// Six panels, F left and M right, each with both methods.
  NamedPlot loads(const AppendageLoads& a) const {
    NamedPlot f{stem("loads_" + fileStem(a.name)),
                figure(a.name + ": peak interface loads against " + in_.name)};
    f.plot.columns = 2;
    for (int q = 0; q < 2; ++q)
      for (std::size_t c = 0; c < 3; ++c) {
        const solve::SweepPeaks& ma = *a.of[0][q];
        PlotPanel panel{
            withUnits("peak " + std::string(kQuantities[q]) + " " + ma.columns[c], ma.units),
            {column("modal acceleration", ma, c), column("modal displacement", *a.of[1][q], c)},
            std::string(kQuantities[q]) + " " + ma.columns[c]};
        f.plot.panels.push_back(std::move(panel));
      }
    return f;
  }

  /// The attitude error and each other tabulated dataset, a panel each.
  NamedPlot others(const solve::SweepTable& t,
                   const std::vector<const solve::SweepPeaks*>& rest) const {
    NamedPlot f{stem("attitude_and_other_peaks"),
                figure("attitude error and other peaks against " + in_.name)};
    PlotCurve error{"attitude error (" + t.attitudeErrorSource + ")", {}};
    for (std::size_t i : cases_) error.y.push_back(t.attitudeErrorPeak[i]);
    f.plot.panels.push_back({"peak attitude error [rad]", {error}, "attitude error"});
    for (const solve::SweepPeaks* p : rest) {
      PlotPanel panel{withUnits("peak", p->units), {}, p->path};
      for (std::size_t c = 0; c < p->columns.size(); ++c)
        panel.curves.push_back(column(p->columns[c], *p, c));
      f.plot.panels.push_back(std::move(panel));
    }
    return f;
  }

private:
  /// The file name of DIR/plots (docs/sweep.md "Outputs"): what it shows, then the input's name.
  std::string stem(const std::string& what) const { return what + "__" + fileStem("/" + in_.name); }
  Plot figure(const std::string& title) const {
    Plot p;
    p.title = title;
    p.xlabel = xlabel_;
    p.x = &x_;
    p.points = true;
    return p;
  }
  PlotCurve column(const std::string& title, const solve::SweepPeaks& p, std::size_t c) const {
    PlotCurve curve{title, {}};
    for (std::size_t i : cases_) curve.y.push_back(p.peak[i * p.columns.size() + c]);
    return curve;
  }

  const solve::SweepInput& in_;
  std::vector<std::size_t> cases_;
  std::vector<double>& x_;
  std::string xlabel_;
};

} // namespace

SweepLoads sweepLoads(const solve::SweepTable& t) {
  SweepLoads loads;
  std::vector<AppendageLoads>& out = loads.appendages;
  for (const solve::SweepPeaks& p : t.peaks) {
    const std::string prefix = "/loads/";
    const auto slash = p.path.find('/', prefix.size());
    bool placed = false;
    if (p.path.rfind(prefix, 0) == 0 && slash != std::string::npos && p.columns.size() == 3) {
      const std::string J = p.path.substr(prefix.size(), slash - prefix.size());
      for (int m = 0; m < 2; ++m)
        for (int q = 0; q < 2; ++q)
          if (p.path == prefix + J + "/" + kMethods[m] + "/" + kQuantities[q]) {
            auto it = std::find_if(out.begin(), out.end(),
                                   [&](const AppendageLoads& a) { return a.name == J; });
            if (it == out.end()) it = out.insert(out.end(), AppendageLoads{J});
            it->of[m][q] = &p;
            placed = true;
          }
    }
    if (!placed) loads.rest.push_back(&p);
  }
  std::erase_if(out, [](const AppendageLoads& a) {
    return !a.of[0][0] || !a.of[0][1] || !a.of[1][0] || !a.of[1][1];
  });
  return loads;
}

SweepFigures::SweepFigures(const solve::SweepTable& t) {
  const SweepLoads loads = sweepLoads(t);
  for (const solve::SweepInput& in : t.inputs) {
    const ParameterFigures b(t, in, xs_.emplace_back());
    if (b.empty()) continue;
    for (const AppendageLoads& a : loads.appendages) figures.push_back(b.loads(a));
    figures.push_back(b.others(t, loads.rest));
  }
}

} // namespace flexdyn::cli
