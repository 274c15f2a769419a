#pragma once
// Spin options of `flexdyn modes`: --rforce SID, or --spin-rate W --spin-axis X,Y,Z
// [--spin-point X,Y,Z]; --spin-rates W1,W2,...; rates with an optional suffix rpm, rad/s or Hz
// (bare: rad per the deck's time unit).

#include "fem/SpinMatrices.hpp"

#include <string>
#include <vector>

namespace flexdyn::cli {

/// Rate in rad per the deck's time unit. A suffixed rate (rpm, rad/s, Hz) needs seconds:
/// UsageError naming the option otherwise, and for a negative or non-finite value.
double parseSpinRate(const std::string& option, const std::string& text,
                     const std::string& timeUnit);
/// "W1,W2,...[suffix]" (the suffix may follow each value or only the last one).
std::vector<double> parseSpinRates(const std::string& option, const std::string& text,
                                   const std::string& timeUnit);
/// "X,Y,Z" of finite numbers; `unit` true: normalised (UsageError for a zero vector).
Eigen::Vector3d parseVector3(const std::string& option, const std::string& text, bool unit);

} // namespace flexdyn::cli
