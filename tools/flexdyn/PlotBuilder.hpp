#pragma once
// The figures of a results file's time histories (flexdyn plot, flexdyn report): interaction
// and section loads with both methods, /states histories by kind, control systems, any dataset;
// each a named gnuplot Plot against /time, axes labelled with the file's units.

#include "Gnuplot.hpp"

#include "solve/ResultsReader.hpp"

#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace flexdyn::cli {

struct NamedPlot {
  std::string stem; // output file name without extension, unique among a builder's figures
  Plot plot;
};

/// Interface and section loads: one figure per component (force x .. moment z, the methods as
/// two curves), or one per interface or cut with the six components as panels (force on the
/// left, moment on the right).
enum class LoadLayout { Separate, Panels };

/// "a_b.c" for "/a/b.c": a path as a file name.
std::string fileStem(const std::string& path);

class PlotBuilder {
public:
  /// `tool` names the command in notes on stderr ("flexdyn plot: note: ...").
  PlotBuilder(const solve::ResultsReader& r, std::string tool);

  /// The /states keys of a kind: "attitude", "hinges" or "modes" (a dataset is of the kind
  /// when its name holds one of them).
  static const std::vector<std::string>& stateKeys(const std::string& kind);

  std::vector<NamedPlot> figures;

  /// Interaction and section loads, both methods; returns the number of figures added.
  size_t loads(LoadLayout layout);
  /// Every /states dataset whose path has one of `keys` and is not in `taken` (then added to
  /// it); each becomes one or more figures. Returns the number added.
  size_t states(const std::vector<std::string>& keys, std::set<std::string>& taken);
  /// One figure per control system, /control/<system>/... (a panel per unit), and each history
  /// directly under /control (the loop's torque); /control/events is no history.
  size_t control();
  /// One figure of the histories at `paths` ([nt] or [nt,k], in the file), a panel each, its
  /// columns as curves; nothing when none is there. Returns the number of figures added.
  size_t panels(const std::string& stem, const std::string& label,
                const std::vector<std::string>& paths);
  /// One dataset (with an optional 0-based index selection of its trailing dimensions).
  void dataset(solve::ResultsSeries s, const std::vector<std::uint64_t>& select);

private:
  void wrenchPlots(LoadLayout layout, const std::string& label, const std::string& stem,
                   const std::string& byAcceleration, const std::string& byDisplacement);
  std::optional<solve::ResultsSeries> history(const std::string& path) const;
  void requireTime(const solve::ResultsSeries& s) const;
  std::string unitLabel(const std::string& units, const std::string& what);
  void add(NamedPlot f);

  const solve::ResultsReader& r_;
  std::string tool_, timeLabel_, title_;
  std::set<std::string> noted_, stems_;
};

} // namespace flexdyn::cli
