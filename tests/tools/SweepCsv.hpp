#pragma once
// flexdyn sweep's outputs in the end-to-end tests: sweep.csv by column name (docs/schema.md
// "Sweep table"), and the shipped sweep files of data/scenarios with a shorter list of values.
#include "tests/tools/RunFlexdyn.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace flexdyn::test {

/// A sweep's CSV table: its header and rows, fields split at commas (a case's message may hold
/// none in these tests).
struct SweepCsv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  static std::vector<std::string> fields(const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
  }
  static SweepCsv read(const std::filesystem::path& p) {
    SweepCsv c;
    std::ifstream in(p);
    std::string line;
    std::getline(in, line);
    c.header = fields(line);
    while (std::getline(in, line)) c.rows.push_back(fields(line));
    return c;
  }
  /// The column called `name` (the whole header field, or the field before " [units]").
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name || header[i].rfind(name + " [", 0) == 0) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double number(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(column(name)));
  }
};

/// The shipped sweep file data/scenarios/NAME with its first `values = [...]` replaced.
inline std::string shippedSweep(const std::string& name, const std::string& values) {
  const std::string text =
      slurp(std::filesystem::path(FLEXDYN_SOURCE_DIR) / "data/scenarios" / name);
  return std::regex_replace(text, std::regex("values = \\[[^\\]]*\\]"), "values = " + values,
                            std::regex_constants::format_first_only);
}

} // namespace flexdyn::test
