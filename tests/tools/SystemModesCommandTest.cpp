// flexdyn system-modes end to end on the shipped decks and scenarios (Tables 1 and 3), and the
// error contract: one-line file:line:column message, non-zero exit, no output file.
#include "tests/tools/RunFlexdyn.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;

/// CSV rows (after the '#' comments), split at commas.
std::vector<std::vector<std::string>> csvRows(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

class SystemModesCommand : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-system-modes");
    const fs::path src(FLEXDYN_SOURCE_DIR);
    for (const char* s :
         {"table1_free_beam.toml", "table3_five_modes.toml", "table3_first_mode.toml"})
      fs::copy_file(src / "data/scenarios" / s, dir_ / s);
    const Result r =
        runFlexdyn("modes " + (src / "data/decks/table1_table3_cantilever.bdf").string() +
                       " --out table1_table3_cantilever.h5 --component cantilever "
                       "--nmodes 10 --interface 1 --normalize grid:41,2 -q",
                   dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// Runs a bad case and checks the error contract.
  void expectFailure(const std::string& args, const std::string& pattern, const fs::path& out) {
    const Result r = runFlexdyn(args, dir_);
    EXPECT_NE(r.status, 0) << r.out;
    EXPECT_TRUE(std::regex_search(r.err, std::regex("^flexdyn: error: " + pattern))) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << out;
    flexdyn::test::expectNoTemporaries(dir_);
  }

  static fs::path dir_;
};

fs::path SystemModesCommand::dir_;

} // namespace

TEST_F(SystemModesCommand, Help) {
  const Result r = runFlexdyn("system-modes --help", dir_);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--initial-response"), std::string::npos);
  EXPECT_NE(runFlexdyn("--help", dir_).out.find("system-modes"), std::string::npos);
}

TEST_F(SystemModesCommand, Table1FreeBeamFrequencies) {
  const Result r = runFlexdyn("system-modes table1_free_beam.toml --out t1.csv", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("rigid: tx ty rz"), std::string::npos) << r.out;
  const auto rows = csvRows(dir_ / "t1.csv");
  ASSERT_EQ(rows.size(), 13u); // 3 rigid + 2 x 5 cantilever modes
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rows[static_cast<std::size_t>(i)][2], "rigid");
  // Every symmetric ratio of the report's "5 cantilever" column is among the elastic modes.
  const double f1 = 2.0 * std::pow(4.7300407449 / (2.0 * 1.8751040687), 2);
  for (const double ref : {1.0000, 5.405, 13.367, 24.965, 41.030}) {
    double best = 1e9;
    for (std::size_t i = 3; i < rows.size(); ++i)
      best = std::min(best, std::abs(std::stod(rows[i][1]) / f1 / ref - 1.0));
    EXPECT_LT(best, 0.01) << ref;
  }
}

TEST_F(SystemModesCommand, Table3InitialResponse) {
  for (const auto& [scenario, X, F, T] :
       {std::tuple{"table3_five_modes.toml", 1.85, 0.736, 0.236392},
        std::tuple{"table3_first_mode.toml", 1.44204, 2.79, 3.95}}) {
    const std::string out = std::string(scenario) + ".csv";
    const Result r = runFlexdyn(
        std::string("system-modes ") + scenario + " --initial-response --out " + out, dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, double> v;
    for (const auto& row : csvRows(dir_ / out)) v[row[0] + ":" + row[1]] = std::stod(row[2]);
    EXPECT_NEAR(v.at("acceleration:ty") / X, 1.0, 0.02) << scenario;
    EXPECT_NEAR(v.at("force_y:beam") / -F, 1.0, 0.02) << scenario; // on the station: negative
    EXPECT_NEAR(v.at("moment_z:beam") / -T, 1.0, 0.02) << scenario;
    EXPECT_EQ(v.at("force_x:beam"), 0.0);
  }
}

TEST_F(SystemModesCommand, BadScenarioWritesNothing) {
  std::string text = slurp(dir_ / "table3_five_modes.toml");
  text.replace(text.find("magnitude = 10.0"), 16, "magnitude = 10.0\nspeed = 3");
  std::ofstream(dir_ / "bad.toml") << text;
  expectFailure("system-modes bad.toml --initial-response --out bad.csv",
                "bad\\.toml:[0-9]+:1: load\\.speed: unknown key", dir_ / "bad.csv");

  text = slurp(dir_ / "table1_free_beam.toml");
  text.replace(text.find("\"table1_table3_cantilever.h5\""), 29, "\"missing.h5\"");
  std::ofstream(dir_ / "missing.toml") << text;
  expectFailure("system-modes missing.toml --out missing.csv",
                "missing\\.toml:[0-9]+:12: appendage\\[1\\]\\.database: no such database",
                dir_ / "missing.csv");

  expectFailure("system-modes table1_free_beam.toml --initial-response --out noload.csv",
                "table1_free_beam\\.toml:1:1: load: missing", dir_ / "noload.csv");
  expectFailure("system-modes nowhere.toml --out nowhere.csv", "nowhere\\.toml: cannot read",
                dir_ / "nowhere.csv");
}

TEST_F(SystemModesCommand, FailedRunKeepsAnExistingOutput) {
  std::ofstream(dir_ / "keep.csv") << "previous\n";
  const Result r =
      runFlexdyn("system-modes table1_free_beam.toml --initial-response --out keep.csv", dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(slurp(dir_ / "keep.csv"), "previous\n");
}
