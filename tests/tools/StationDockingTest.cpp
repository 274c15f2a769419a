// The generated 3-D station (core, 2 wings, 4 modules; `flexdyn mesh station`) under the report's
// docking pulse: `flexdyn simulate` (data/scenarios/station_docking.toml, wings fixed, every
// stored appendage mode, no damping) against `flexdyn transient` on the full FE model
// (decks/full.bdf, 858 DOF, Newmark), an independent computation (docs/validation.md, "Station
// docking pulse"). References: the momentum after the pulse is its impulse, 1000 * 1 / 2 =
// 500 lbf s (closed form); the elastic energy it leaves (total minus p^2 / 2m) is the full
// model's; with the wings cut to the benchmark's 4 modes the synthesis misses a clear share of
// it (mode truncation), which shows the comparison can tell.
#include "solve/ResultsReader.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using flexdyn::solve::ResultsReader;
using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;

namespace {

constexpr double kImpulse = 500.0; // lbf s: triangle, 1000 lbf peak, 1 s

class StationDocking : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-station");
    const fs::path src(FLEXDYN_SOURCE_DIR);
    fs::copy_file(src / "data/scenarios/station_docking.toml", dir_ / "docking.toml");
    ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
        flexdyn::test::stationDatabaseCommands(
            {"simulate docking.toml --out all.h5",
             "transient decks/full.bdf --load 11,1,triangle:1000:1.0 --dt 0.0005 --duration 2 "
             "--output-interval 0.01 --grids 11 --elements 50 --out fe.h5"}),
        dir_));
    const Result s = runFlexdyn("summary decks/full.bdf", dir_);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(s.out, m, std::regex("total mass: ([0-9.eE+-]+)"))) << s.out;
    mass_ = std::stod(m[1]);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// Elastic energy of the synthesis at every output: total minus the rigid p^2 / 2m.
  static std::vector<double> elastic(const ResultsReader& r) {
    const auto e = r.read("/invariants/energy"), p = r.read("/invariants/linear_momentum");
    std::vector<double> v(e.values.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double px = p.values[3 * k], py = p.values[3 * k + 1], pz = p.values[3 * k + 2];
      v[k] = e.values[k] - (px * px + py * py + pz * pz) / (2 * mass_);
    }
    return v;
  }
  /// The same for the direct transient (its momentum after the pulse is the impulse along x).
  static std::vector<double> elasticFe(const ResultsReader& r) {
    const auto kinetic = r.read("/energy/kinetic"), strain = r.read("/energy/strain");
    std::vector<double> v(kinetic.values.size());
    for (std::size_t k = 0; k < v.size(); ++k)
      v[k] = kinetic.values[k] + strain.values[k] - kImpulse * kImpulse / (2 * mass_);
    return v;
  }

  static inline fs::path dir_;
  static inline double mass_ = 0;
};

TEST_F(StationDocking, MomentumAfterThePulseIsItsImpulse) {
  const ResultsReader sim(dir_ / "all.h5");
  const auto p = sim.read("/invariants/linear_momentum");
  for (std::size_t k : {100u, 150u, 200u}) { // t = 1, 1.5, 2 s
    ASSERT_NEAR(sim.time()[k], 0.01 * static_cast<double>(k), 1e-9);
    EXPECT_NEAR(p.values[3 * k], kImpulse, 1e-6 * kImpulse);
    EXPECT_NEAR(p.values[3 * k + 1], 0.0, 1e-9 * kImpulse);
    EXPECT_NEAR(p.values[3 * k + 2], 0.0, 1e-9 * kImpulse);
  }
}

TEST_F(StationDocking, ElasticEnergyLeftByThePulseMatchesTheFullModel) {
  const ResultsReader sim(dir_ / "all.h5"), fe(dir_ / "fe.h5");
  ASSERT_EQ(sim.time().size(), fe.time().size());
  const std::vector<double> syn = elastic(sim), full = elasticFe(fe);
  const double ref = full[100];
  ASSERT_GT(ref, 1.0); // lbf in: a few in-lbf of vibration against ~200 of rigid motion
  for (std::size_t k : {100u, 150u, 200u}) {
    SCOPED_TRACE("t = " + std::to_string(sim.time()[k]));
    // No damping: each model keeps what the pulse left (Newmark conserves it exactly).
    EXPECT_NEAR(full[k], ref, 1e-6 * ref);
    EXPECT_NEAR(syn[k], syn[100], 1e-6 * ref);
    EXPECT_NEAR(syn[k], ref, 2e-3 * ref); // measured -5.6e-4: truncation
  }
}

TEST_F(StationDocking, FourWingModesMissPartOfTheEnergy) {
  std::string text = slurp(dir_ / "docking.toml");
  const std::regex wingModes("(component = \"array\"\nmodes = )\"all\"");
  ASSERT_TRUE(std::regex_search(text, wingModes));
  text = std::regex_replace(text, wingModes, "$1[1, 2, 3, 17]");
  std::ofstream(dir_ / "four.toml") << text;
  const Result r = runFlexdyn("simulate four.toml --out four.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const ResultsReader four(dir_ / "four.h5"), fe(dir_ / "fe.h5");
  EXPECT_LT(elastic(four)[200], 0.95 * elasticFe(fe)[200]);
}

} // namespace
