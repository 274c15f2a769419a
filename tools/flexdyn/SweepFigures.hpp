#pragma once
// The figures of a sweep table (solve/SweepTableReader.hpp): for each varied parameter, one
// six-panel figure per appendage of each ok case's peak interface loads by both methods against
// the parameter's value (force left, moment right), and one of the attitude error and the other
// tabulated peaks, markers for the cases. flexdyn report of a sweep embeds them.

#include "PlotBuilder.hpp"

#include "solve/SweepTableReader.hpp"

#include <deque>
#include <string>
#include <vector>

namespace flexdyn::cli {

/// "name [units]", or the name alone without units.
std::string withUnits(const std::string& name, const std::string& units);

/// The interface loads of one appendage in the table: P for each method and quantity.
struct AppendageLoads {
  std::string name;
  const solve::SweepPeaks* of[2][2] = {{nullptr, nullptr}, {nullptr, nullptr}}; // [MA|MD][F|M]
};

/// The appendages whose four interface-load datasets the table holds, in its order, and the
/// other tabulated datasets.
struct SweepLoads {
  std::vector<AppendageLoads> appendages;
  std::vector<const solve::SweepPeaks*> rest;
};
SweepLoads sweepLoads(const solve::SweepTable& t);

/// The figures of `t` (which must outlive them), with the x values they point at. Each
/// figure's stem is its file name in a sweep's plots folder: loads_<J>__<parameter>,
/// attitude_and_other_peaks__<parameter>.
class SweepFigures {
public:
  explicit SweepFigures(const solve::SweepTable& t);
  SweepFigures(const SweepFigures&) = delete;
  SweepFigures& operator=(const SweepFigures&) = delete;

  std::vector<NamedPlot> figures;

private:
  std::deque<std::vector<double>> xs_;
};

} // namespace flexdyn::cli
