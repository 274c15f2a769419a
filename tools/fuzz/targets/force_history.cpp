// Fuzzes the force-history grammar (solve/ForceHistory.hpp: "step:F@T0", "triangle:P:D",
// "half-sine:F:D", "csv:PATH" and sums of them). The input is split at the first 0x01 byte:
// the spec before it, after it the file table.csv that `csv:table.csv` reads. Bad input must
// throw solve::ForceHistoryError. A history that parses must give a finite value for every term
// at every finite time, and its describe() must read back as the same history.
#include "tools/fuzz/FuzzSupport.hpp"

#include "solve/ForceHistory.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace {

using flexdyn::solve::ForceHistory;

constexpr size_t kMaxInput = 16 * 1024;

/// The breakpoints and table knots, the points halfway between them and just either side, and a
/// few fixed times.
std::vector<double> sampleTimes(const ForceHistory& h) {
  std::vector<double> t = h.breakpoints();
  for (const flexdyn::solve::ForceTerm& term : h.terms())
    if (const auto* table = std::get_if<flexdyn::solve::TabulatedForce>(&term))
      for (double knot : table->time) t.push_back(table->start + knot);
  const size_t n = t.size();
  for (size_t i = 0; i + 1 < n; ++i) t.push_back(t[i] + 0.5 * (t[i + 1] - t[i]));
  for (size_t i = 0; i < n; ++i)
    for (double d : {-1.0, 1.0}) t.push_back(std::nextafter(t[i], d * INFINITY));
  for (double c : {0.0, -1.0, 0.5, 1.0, 1e3, -std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::max()})
    t.push_back(c);
  return t;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace flexdyn;
  if (size > kMaxInput) return -1;
  const std::filesystem::path dir = fuzz::scratchDirectory();
  const std::string_view spec = fuzz::splitInput(data, size, dir / "table.csv");
  ForceHistory h;
  try {
    h = ForceHistory::parse(spec, dir);
  } catch (const solve::ForceHistoryError&) {
    return 0;
  }
  const ForceHistory again = ForceHistory::parse(h.describe(), dir);
  for (double t : sampleTimes(h)) {
    if (!std::isfinite(t)) continue;
    for (const solve::ForceTerm& term : h.terms())
      fuzz::require(std::isfinite(solve::evaluate(term, t)), "a term is not finite");
    const double v = h(t), w = again(t);
    fuzz::require(v == w || (std::isnan(v) && std::isnan(w)), "describe() reads back otherwise");
  }
  return 0;
}
