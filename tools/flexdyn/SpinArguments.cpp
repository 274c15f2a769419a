#include "SpinArguments.hpp"

#include "Command.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>

namespace flexdyn::cli {

namespace {

/// Splits "12.5rpm" into 12.5 and "rpm"; UsageError if the number does not parse.
std::pair<double, std::string> numberAndSuffix(const std::string& option, const std::string& s) {
  const char* begin = s.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin)
    throw UsageError{option + ": '" + s + "' is not a number (a rate: 8rpm, 0.5Hz, 0.8rad/s)"};
  return {v, std::string(end)};
}

double toRadPerTime(const std::string& option, double value, const std::string& suffix,
                    const std::string& timeUnit, const std::string& text) {
  if (!std::isfinite(value) || value < 0)
    throw UsageError{option + ": '" + text + "' must be a finite rate >= 0"};
  if (suffix.empty()) return value;
  double scale = 0;
  if (suffix == "rpm")
    scale = 2 * std::numbers::pi / 60;
  else if (suffix == "Hz" || suffix == "hz")
    scale = 2 * std::numbers::pi;
  else if (suffix == "rad/s")
    scale = 1;
  else
    throw UsageError{option + ": unknown unit '" + suffix + "' in '" + text +
                     "' (rpm, rad/s or Hz; no unit: rad per the deck's time unit)"};
  if (timeUnit != "s")
    throw UsageError{option + ": '" + text + "' is per second but the deck's time unit is '" +
                     timeUnit + "': give the rate in rad per " + timeUnit + " without a unit"};
  return value * scale;
}

} // namespace

double parseSpinRate(const std::string& option, const std::string& text,
                     const std::string& timeUnit) {
  const auto [v, suffix] = numberAndSuffix(option, text);
  return toRadPerTime(option, v, suffix, timeUnit, text);
}

std::vector<double> parseSpinRates(const std::string& option, const std::string& text,
                                   const std::string& timeUnit) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) items.push_back(item);
  if (items.empty()) throw UsageError{option + ": empty list"};
  // A unit on the last value only applies to every value: 0,4,8,12rpm.
  const std::string lastSuffix = numberAndSuffix(option, items.back()).second;
  std::vector<double> rates;
  for (const std::string& item : items) {
    auto [v, suffix] = numberAndSuffix(option, item);
    rates.push_back(toRadPerTime(option, v, suffix.empty() ? lastSuffix : suffix, timeUnit, item));
  }
  return rates;
}

Eigen::Vector3d parseVector3(const std::string& option, const std::string& text, bool unit) {
  Eigen::Vector3d v;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v.x(), &v.y(), &v.z(), &tail) != 3 ||
      !v.allFinite())
    throw UsageError{option + " expects X,Y,Z (three finite numbers), got '" + text + "'"};
  if (!unit) return v;
  if (v.norm() == 0) throw UsageError{option + ": the axis must not be the zero vector"};
  return v.normalized();
}

} // namespace flexdyn::cli
