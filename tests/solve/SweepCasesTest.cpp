// The cases of a sweep file (solve/SweepDefinition, SweepCases, CaseScenario, RandomDraws):
// the Cartesian product's size and order, zip, Monte Carlo draws reproducible from their seed,
// normal draws' mean and standard deviation within their sampling bounds, the case scenarios'
// text (values in place, integers as integers, paths absolute) read back by the scenario
// reader, and the sweep file's errors, each naming the sweep file, line and key.
#include "solve/SweepCases.hpp"
#include "solve/CaseScenario.hpp"
#include "solve/RandomDraws.hpp"
#include "solve/Scenario.hpp"
#include "solve/SweepDefinition.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>

namespace flexdyn::solve {
namespace {

namespace fs = std::filesystem;

// A base scenario whose keys the sweeps below vary: a rigid station, an appendage from a
// database (never opened: parseScenario checks no files but the force table), a tabulated force.
constexpr const char* kBase = R"(# base scenario
[units]
length = "in"
mass = "lb-s^2/in"
time = "s"
force = "lbf"

[station]
mass = 615.36 # lb-s^2/in
cg = [0.0, 0.0, 0.0]
inertia = [[1.0e6, 0.0, 0.0], [0.0, 2.0e6, 0.0], [0.0, 0.0, 3.0e6]]

[[appendage]]
name = "array_1"
database = "rollup.h5"
component = "array"
attach_point = [0.0, 0.0, 100.0]
modes = [3, 84]

[[force]]
point = [0.0, 0.0, 0.0]
force = [1000.0, 0.0, 0.0]
history = "triangle:1.0:1.0+csv:thrust.csv@2"

[simulation]
duration = 10.0
output_interval = 0.1
)";

class SweepCasesTest : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = flexdyn::test::emptyDirectory("sweep-cases", true);
    fs::create_directories(dir_ / "base");
    write(dir_ / "base" / "base.toml", kBase);
    write(dir_ / "base" / "thrust.csv", "time,value\n0,0\n1,1\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
  }
  /// The sweep file `text` (its `scenario` given here) in the test's folder.
  SweepDefinition sweep(const std::string& text) const {
    return parseSweep("scenario = \"base/base.toml\"\n" + text, dir_ / "s.toml");
  }
  /// The error of a bad sweep.
  std::string error(const std::string& text) const {
    try {
      sweep(text);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }

  fs::path dir_;
};

TEST_F(SweepCasesTest, ListsAndGridsFormTheProductFirstSlowest) {
  const SweepDefinition d = sweep(R"(
[[parameter]]
key = "station.mass"
values = [100.0, 200.0, 300.0]
[[parameter]]
key = "force[1].force[1]"
from = 500.0
to = 2000.0
count = 4
spacing = "log"
[[parameter]]
key = "simulation.output_interval"
values = [0.1, 0.2]
)");
  const std::vector<SweepCase> cases = sweepCases(d);
  ASSERT_EQ(cases.size(), 3u * 4u * 2u);
  EXPECT_EQ(d.parameters[1].kind, ParameterKind::Grid);
  // Nested loops in file order: the last parameter fastest.
  EXPECT_EQ(cases[0].inputs, (std::vector<double>{100.0, 500.0, 0.1}));
  EXPECT_EQ(cases[1].inputs, (std::vector<double>{100.0, 500.0, 0.2}));
  EXPECT_EQ(cases[2].inputs[1], 500.0 * std::pow(4.0, 1.0 / 3.0));
  EXPECT_EQ(cases[7].inputs, (std::vector<double>{100.0, 2000.0, 0.2})); // `to` exactly
  EXPECT_EQ(cases[8].inputs[0], 200.0);
  EXPECT_EQ(cases.back().inputs, (std::vector<double>{300.0, 2000.0, 0.2}));
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(cases[i].index, i + 1);
}

TEST_F(SweepCasesTest, ZippedListsAdvanceTogether) {
  const SweepDefinition d = sweep(R"(
[[parameter]]
name = "period"
key = "force[1].history"
format = "triangle:1.0:{}"
values = [0.1, 0.4, 2.0]
[[parameter]]
key = "simulation.duration"
values = [30.1, 30.4, 32.0]
zip = "period"
[[parameter]]
key = "station.mass"
values = [1.0, 2.0]
)");
  const std::vector<SweepCase> cases = sweepCases(d);
  ASSERT_EQ(cases.size(), 6u);
  for (const SweepCase& c : cases) EXPECT_EQ(c.inputs[1], 30.0 + c.inputs[0]) << c.index;
  EXPECT_NE(error(R"(
[[parameter]]
name = "period"
key = "station.mass"
values = [1.0, 2.0]
[[parameter]]
key = "simulation.duration"
values = [30.1, 30.4, 32.0]
zip = "period"
)")
                .find("s.toml:10:7: parameter[2].zip: 3 values against period's 2"),
            std::string::npos);
}

TEST_F(SweepCasesTest, MonteCarloDrawsAreReproducibleFromTheSeed) {
  const std::string text = R"(
[[parameter]]
key = "station.mass"
distribution = "uniform"
low = 500.0
high = 700.0
[[parameter]]
key = "force[1].force[1]"
distribution = "normal"
mean = 1000.0
sd = 50.0
[[parameter]]
key = "simulation.output_interval"
values = [0.1, 0.2]
[monte_carlo]
cases = 25
)";
  const std::vector<SweepCase> a = sweepCases(sweep(text + "seed = 7\n"));
  const std::vector<SweepCase> b = sweepCases(sweep(text + "seed = 7\n"));
  const std::vector<SweepCase> c = sweepCases(sweep(text + "seed = 8\n"));
  ASSERT_EQ(a.size(), 50u); // 25 draws at each of the 2 list values
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].inputs, b[i].inputs) << "case " << i + 1;
    EXPECT_NE(a[i].inputs[0], c[i].inputs[0]) << "case " << i + 1;
    EXPECT_GE(a[i].inputs[0], 500.0);
    EXPECT_LT(a[i].inputs[0], 700.0);
    EXPECT_EQ(a[i].inputs[2], i < 25 ? 0.1 : 0.2);
  }
  // The draws in case order: case k's are the (2k-1)th uniform and the kth normal of one stream.
  RandomDraws r(7);
  const double u = r.uniform(500.0, 700.0), z = r.normal(1000.0, 50.0);
  EXPECT_EQ(a[0].inputs[0], u);
  EXPECT_EQ(a[0].inputs[1], z);
}

TEST_F(SweepCasesTest, EngineIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 (seed 5489) is
  // 9981545732273789042; uniform() keeps its top 53 bits.
  RandomDraws r(5489);
  double last = 0;
  for (int i = 0; i < 10000; ++i) last = r.uniform();
  EXPECT_EQ(last, static_cast<double>(9981545732273789042ull >> 11) * 0x1.0p-53);
}

TEST_F(SweepCasesTest, NormalDrawsHaveTheirMeanAndStandardDeviation) {
  // n draws of N(mu, sd): the sample mean's error is sd/sqrt(n), the sample sd's about
  // sd/sqrt(2n); 5 of those is a bound a correct generator passes but for 6e-7 of seeds.
  constexpr int n = 200000;
  constexpr double mu = 3.0, sd = 0.5;
  RandomDraws r(2026);
  double sum = 0, squares = 0, beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(mu, sd);
    sum += x;
    squares += x * x;
    if (std::abs(x - mu) > 2 * sd) ++beyond2;
  }
  const double mean = sum / n, var = squares / n - mean * mean;
  EXPECT_NEAR(mean, mu, 5 * sd / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(var), sd, 5 * sd / std::sqrt(2.0 * n));
  // The tails: P(|z| > 2) = 0.0455003 (its binomial sd over n is 4.7e-4).
  EXPECT_NEAR(beyond2 / n, 0.0455003, 5 * 4.7e-4);
  // Uniform draws: mean 1/2, variance 1/12.
  double us = 0, us2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    us += u;
    us2 += u * u;
  }
  EXPECT_NEAR(us / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(us2 / n - (us / n) * (us / n), 1.0 / 12, 5 * std::sqrt(1.0 / 180 / n));
}

TEST_F(SweepCasesTest, CaseScenarioHasTheValuesInPlaceAndAbsolutePaths) {
  const SweepDefinition d = sweep(R"(
peaks = ["/control/cmg"]
[fixed]
"simulation.duration" = 20
"appendage[1].modes" = [3, 84, 95]
[[parameter]]
key = "station.mass"
values = [1230.72]
also = [{ key = "station.inertia", ratio = true }, { key = "force[1].force[1]", scale = 2.0 }]
[[parameter]]
name = "period"
key = "force[1].history"
format = "triangle:1.0:{}+csv:thrust.csv"
values = [0.3]
)");
  const std::vector<SweepCase> cases = sweepCases(d);
  ASSERT_EQ(cases.size(), 1u);
  const std::string text = caseScenarioText(d, cases[0]);
  EXPECT_NE(text.find(", period = 0.3\n"), std::string::npos) << text;           // header
  EXPECT_NE(text.find("mass = 1230.72 # lb-s^2/in"), std::string::npos) << text; // comment kept
  EXPECT_NE(text.find("inertia = [[2e+06, 0.0, 0.0], [0.0, 4e+06, 0.0], [0.0, 0.0, 6e+06]]"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("force = [2461.44, 0.0, 0.0]"), std::string::npos) << text;
  EXPECT_NE(text.find("duration = 20\n"), std::string::npos) << text;
  const fs::path base = dir_ / "base";
  EXPECT_NE(text.find("history = \"triangle:1.0:0.3+csv:" + (base / "thrust.csv").string() + "\""),
            std::string::npos)
      << text;
  // Read from another folder, it names the base's files.
  fs::create_directories(dir_ / "elsewhere");
  const Scenario s = parseScenario(text, dir_ / "elsewhere" / "case.toml");
  EXPECT_EQ(s.station.rigid->mass, 1230.72);
  EXPECT_EQ(s.station.rigid->inertia(1, 1), 4.0e6);
  EXPECT_EQ(s.appendages[0].ref.database, base / "rollup.h5");
  EXPECT_EQ(s.appendages[0].ref.modes.numbers, (std::vector<std::int64_t>{3, 84, 95}));
  EXPECT_EQ(s.forces[0].force.x(), 2461.44); // 2 x 1230.72 exactly: one binade up
  EXPECT_EQ(s.simulation.duration, 20.0);
  EXPECT_EQ(d.parameters[0].unit, "lb-s^2/in");
  EXPECT_EQ(d.parameters[1].unit, "");
}

TEST_F(SweepCasesTest, IntegerKeysTakeIntegers) {
  const SweepDefinition d = sweep(R"(
[[parameter]]
key = "appendage[1].modes[2]"
values = [83, 84]
)");
  const std::string text = caseScenarioText(d, sweepCases(d)[1]);
  EXPECT_NE(text.find("modes = [3, 84]"), std::string::npos) << text;
  EXPECT_NE(error(R"(
[[parameter]]
key = "appendage[1].modes[2]"
values = [83, 84.5]
)")
                .find("s.toml:4:7: parameter[1].key: 'appendage[1].modes[2]' is an integer in the "
                      "base scenario; the parameter gives it 84.5"),
            std::string::npos);
  EXPECT_NE(error(R"(
[[parameter]]
key = "appendage[1].modes[1]"
distribution = "uniform"
low = 1.0
high = 4.0
[monte_carlo]
cases = 3
seed = 1
)")
                .find("is an integer: it takes values or a grid, not draws"),
            std::string::npos);
}

TEST_F(SweepCasesTest, BadSweepsNameTheFileLineAndKey) {
  struct Bad {
    std::string text, expected;
  };
  const std::vector<Bad> bad{
      {"[[parameter]]\nkey = \"station.mas\"\nvalues = [1.0]\n",
       "s.toml:3:7: parameter[1].key: 'station.mas' is not in the base scenario"},
      {"[[parameter]]\nkey = \"force[2].force[1]\"\nvalues = [1.0]\n",
       "s.toml:3:7: parameter[1].key: force of the base scenario"},
      {"[[parameter]]\nkey = \"station.mass\"\nvalues = [1.0]\nspeed = 2\n",
       "s.toml:5:1: parameter[1].speed: unknown key"},
      {"[[parameter]]\nkey = \"force[1].history\"\nvalues = [1.0]\n",
       "parameter[1].key: 'force[1].history' is a string (\"triangle:1.0:1.0+csv:thrust.csv@2\"): "
       "give format"},
      {"[[parameter]]\nkey = \"station.inertia\"\nvalues = [1.0]\n",
       "s.toml:3:7: parameter[1].key: 'station.inertia' in the base scenario"},
      {"[[parameter]]\nkey = \"station.mass\"\nvalues = [1.0]\n[[parameter]]\nname = \"again\"\n"
       "key = \"station.mass\"\nvalues = [2.0]\n",
       "s.toml:7:7: parameter[2].key: 'station.mass' is a value that parameter[1].key (line 3) "
       "edits already"},
      {"[[parameter]]\nkey = \"station..mass\"\nvalues = [1.0]\n", "is not a key path"},
      {"[[parameter]]\nkey = \"station.mass\"\ndistribution = \"normal\"\nmean = 1.0\nsd = 1.0\n",
       "monte_carlo: missing"},
      {"bogus = 1\n[[parameter]]\nkey = \"station.mass\"\nvalues = [1.0]\n",
       "s.toml:2:1: bogus: unknown key"},
      {"[fixed]\n\"station.mass\" = \"heavy\"\n[[parameter]]\nkey = \"simulation.duration\"\n"
       "values = [1.0]\n",
       "s.toml:3:18: fixed.\"station.mass\": 'station.mass' is a number in the base scenario, "
       "not a string"},
  };
  for (const Bad& b : bad) {
    const std::string e = error(b.text);
    EXPECT_NE(e.find(b.expected), std::string::npos) << "got: " << e << "\nfor:\n" << b.text;
  }
}

} // namespace
} // namespace flexdyn::solve
