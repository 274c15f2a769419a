#pragma once
// Peaks of a results file's time histories (flexdyn peaks, flexdyn report): the largest |value|
// of each column over a time window, its signed value, the time it first occurs and the units.

#include "solve/ResultsReader.hpp"

#include <set>
#include <string>
#include <vector>

namespace flexdyn::cli {

struct Peak {
  std::string path, column, units;
  double peak = 0, value = 0, time = 0;
};

/// v as "%.6g".
std::string brief(double v);
/// The shortest text that reads back as exactly v.
std::string exact(double v);

class PeakFinder {
public:
  /// The window [from, to] (inclusive) of r's /time; throws if it holds no sample.
  PeakFinder(const solve::ResultsReader& r, double from, double to);

  size_t first() const { return first_; }
  size_t last() const { return last_; }

  /// Peaks of the dataset or of every time history under the group `path`, appended to
  /// `peaks`; throws if there are none, or for a NaN or infinite value in the window. A dataset
  /// seen before is skipped.
  void add(const std::string& path);

  std::vector<Peak> peaks;

private:
  bool isHistory(const solve::ResultsSeries& s) const;
  void addSeries(const solve::ResultsSeries& s);

  const solve::ResultsReader& r_;
  size_t first_ = 0, last_ = 0; // the window's samples [first_, last_)
  std::set<std::string> seen_;
};

} // namespace flexdyn::cli
