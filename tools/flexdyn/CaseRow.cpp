#include "CaseRow.hpp"

#include "PeakFinder.hpp"

#include <cmath>
#include <limits>
#include <string_view>

namespace flexdyn::cli {

namespace {

/// The largest |attitude_error_<a>| of every control system; false when there is none.
bool controllerError(const solve::ResultsReader& r, solve::CaseRow& row) {
  PeakFinder f(r, -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity());
  for (const std::string& p : r.datasets("/control")) {
    const std::string_view name = std::string_view(p).substr(p.rfind('/') + 1);
    if (name.starts_with("attitude_error_")) f.add(p);
  }
  if (f.peaks.empty()) return false;
  const Peak* best = &f.peaks.front();
  for (const Peak& p : f.peaks)
    if (p.peak > best->peak) best = &p;
  row.attitudeError = best->peak;
  row.attitudeTime = best->time;
  row.attitudeSource = "control";
  return true;
}

/// The station's rotation from its attitude at t = 0: θ = 2 atan2(|v|, |w|) of
/// q(0)⁻¹ ⊗ q(t) (eq. 7's unit quaternion, S -> N).
void rotationFromStart(const solve::ResultsReader& r, solve::CaseRow& row) {
  const solve::ResultsSeries q = r.read("/states/attitude");
  const std::vector<double>& t = r.time();
  if (q.dims.size() != 2 || q.dims[1] != 4 || q.dims[0] != t.size())
    throw std::runtime_error(r.file().string() + ": /states/attitude: not [nt, 4]");
  const double w0 = q.values[0], x0 = -q.values[1], y0 = -q.values[2], z0 = -q.values[3];
  row.attitudeError = -1;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double* b = &q.values[4 * i];
    // q(0)* ⊗ q(t), Hamilton product
    const double w = w0 * b[0] - x0 * b[1] - y0 * b[2] - z0 * b[3];
    const double x = w0 * b[1] + x0 * b[0] + y0 * b[3] - z0 * b[2];
    const double y = w0 * b[2] - x0 * b[3] + y0 * b[0] + z0 * b[1];
    const double z = w0 * b[3] + x0 * b[2] - y0 * b[1] + z0 * b[0];
    const double angle = 2.0 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
    if (!std::isfinite(angle))
      throw std::runtime_error(r.file().string() +
                               ": /states/attitude: not finite at t = " + exact(t[i]));
    if (angle > row.attitudeError) {
      row.attitudeError = angle;
      row.attitudeTime = t[i];
    }
  }
  row.attitudeSource = "attitude";
}

} // namespace

std::vector<std::string> interfaceLoadPaths(const std::vector<std::string>& appendages) {
  std::vector<std::string> paths;
  for (const std::string& a : appendages)
    for (const char* method : {"modal_acceleration", "modal_displacement"})
      for (const char* q : {"force", "moment"})
        paths.push_back("/loads/" + a + "/" + method + "/" + q);
  return paths;
}

void readCaseRow(const std::filesystem::path& results, const std::vector<std::string>& appendages,
                 const std::vector<std::string>& peaks, solve::CaseRow& row) {
  const solve::ResultsReader r(results);
  PeakFinder f(r, -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity());
  for (const std::string& p : interfaceLoadPaths(appendages)) f.add(p);
  for (const std::string& p : peaks) f.add(p);
  row.peaks.clear();
  for (const Peak& p : f.peaks)
    row.peaks.push_back({p.path, p.column, p.units, p.peak, p.value, p.time});
  if (!controllerError(r, row)) rotationFromStart(r, row);
}

} // namespace flexdyn::cli
