#include "PeakFinder.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string_view>

namespace flexdyn::cli {

namespace {

/// Datasets that may have one row per /time sample but are no histories: the time axis and
/// the switching events, one row per event (docs/schema.md).
const std::set<std::string> kNotHistories{"/time", "/control/events"};

/// Label of column `k` (offset in a row) of a [nt, ...] dataset.
std::string columnLabel(const solve::ResultsSeries& s, std::uint64_t k) {
  if (s.dims.size() == 1)
    return s.columns.size() == 1 ? s.columns[0] : s.path.substr(s.path.rfind('/') + 1);
  std::string label;
  for (size_t d = s.dims.size() - 1; d >= 1; --d) {
    const std::uint64_t i = k % s.dims[d];
    k /= s.dims[d];
    const bool named = d + 1 == s.dims.size() && s.columns.size() == s.dims[d];
    label = (named ? s.columns[i] : std::to_string(i)) + (label.empty() ? "" : ":" + label);
  }
  return label;
}

std::string shape(const solve::ResultsSeries& s) {
  std::string d;
  for (std::uint64_t n : s.dims) d += (d.empty() ? "" : ",") + std::to_string(n);
  return "[" + d + "]";
}

} // namespace

std::string brief(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string exact(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

PeakFinder::PeakFinder(const solve::ResultsReader& r, double from, double to) : r_(r) {
  const std::vector<double>& t = r.time();
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from && t[i] <= to) {
      if (first_ == last_) first_ = i;
      last_ = i + 1;
    }
  if (first_ == last_)
    throw std::runtime_error(r.file().string() + ": /time: no sample in the window [" +
                             brief(from) + ", " + brief(to) + "] (the file spans " +
                             brief(t.front()) + " .. " + brief(t.back()) + ")");
}

void PeakFinder::add(const std::string& path) {
  const std::string where = r_.file().string() + ": " + path;
  if (r_.hasDataset(path)) {
    if (kNotHistories.count(path)) throw std::runtime_error(where + ": is not a time history");
    const solve::ResultsSeries s = r_.read(path);
    if (!isHistory(s))
      throw std::runtime_error(where + ": not a time history (" + shape(s) + ", /time has " +
                               std::to_string(r_.time().size()) + " samples)");
    if (seen_.insert(path).second) addSeries(s);
    return;
  }
  const std::vector<std::string> paths = r_.datasets(path);
  if (paths.empty()) throw std::runtime_error(where + ": no such dataset or group");
  size_t histories = 0;
  for (const std::string& p : paths) {
    if (kNotHistories.count(p)) continue;
    std::optional<solve::ResultsSeries> s;
    try {
      s = r_.read(p);
    } catch (const solve::ResultsReadError& e) {
      // Index tables (/grids/id, /spc_forces/dofs) are integers: not histories.
      if (std::string_view(e.what()).ends_with("is not of floating-point type")) continue;
      throw;
    }
    if (!isHistory(*s)) continue;
    ++histories;
    if (seen_.insert(p).second) addSeries(*s);
  }
  if (histories == 0) throw std::runtime_error(where + ": holds no time history");
}

bool PeakFinder::isHistory(const solve::ResultsSeries& s) const {
  return !s.dims.empty() && s.dims[0] == r_.time().size();
}

void PeakFinder::addSeries(const solve::ResultsSeries& s) {
  const std::uint64_t stride = s.values.size() / s.dims[0];
  const std::vector<double>& t = r_.time();
  for (std::uint64_t c = 0; c < stride; ++c) {
    Peak p{s.path, columnLabel(s, c), s.units};
    p.peak = -1;
    for (size_t i = first_; i < last_; ++i) {
      const double v = s.values[i * stride + c];
      if (!std::isfinite(v))
        throw std::runtime_error(r_.file().string() + ": " + s.path + ": column " + p.column +
                                 " is " + (std::isnan(v) ? "NaN" : "infinite") +
                                 " at t = " + brief(t[i]));
      if (std::abs(v) > p.peak) {
        p.peak = std::abs(v);
        p.value = v;
        p.time = t[i];
      }
    }
    peaks.push_back(std::move(p));
  }
}

} // namespace flexdyn::cli
