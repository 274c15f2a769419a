// flexdyn modes with a spin, end to end: the shipped eq. 40 deck by RFORCE and by
// --spin-rate (same pairs, against the 2-DOF closed form), the database and inspect, a Campbell
// table (CSV, database, plot --what campbell), and the errors a user meets.
#include "RunFlexdyn.hpp"

#include "synth/ModalDatabase.hpp"

#include <cmath>
#include <fstream>
#include <numbers>

using namespace flexdyn;
using test::runFlexdyn;

namespace {

const std::string kDeck = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/eq40_spinning_mass.bdf";
constexpr double kM = 3.0, kK1 = 500.0, kK2 = 120.0;

/// Eq. 40 frequencies [Hz] without stiffening: (M s^2 + k1')(M s^2 + k2') + 4 M^2 w^2 s^2 = 0.
std::array<double, 2> eq40Hz(double w) {
  const double k1 = kK1 - kM * w * w, k2 = kK2 - kM * w * w;
  const double a = kM * kM, b = kM * (k1 + k2) + 4 * kM * kM * w * w, c = k1 * k2;
  const double d = std::sqrt(b * b - 4 * a * c);
  return {std::sqrt((b - d) / (2 * a)) / (2 * std::numbers::pi),
          std::sqrt((b + d) / (2 * a)) / (2 * std::numbers::pi)};
}

class SpinModesCommand : public ::testing::Test {
protected:
  void SetUp() override { dir_ = test::emptyDirectory("flexdyn-spin-cli", true); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

} // namespace

TEST_F(SpinModesCommand, RforceAndSpinRateGiveTheEq40Pairs) {
  const test::RunResult a = runFlexdyn(
      "modes '" + kDeck + "' --out a.h5 --component mass --nmodes 2 --rforce 1 --no-stiffening",
      dir_);
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.out.find("complex modes at spin"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("stiffening off"), std::string::npos) << a.out;
  const test::RunResult b =
      runFlexdyn("modes '" + kDeck +
                     "' --out b.h5 --component mass --nmodes 2 --spin-rate 4rad/s --spin-axis "
                     "0,0,2 --no-stiffening -q",
                 dir_);
  ASSERT_EQ(b.status, 0) << b.err;

  const double wRforce = 2 * std::numbers::pi * 0.6366198; // the deck's A, rev/s
  const synth::ComponentModes ca = synth::ModalDatabase::open(dir_ / "a.h5").readComponent("mass");
  const synth::ComponentModes cb = synth::ModalDatabase::open(dir_ / "b.h5").readComponent("mass");
  ASSERT_TRUE(ca.complexModes && cb.complexModes);
  EXPECT_NEAR(ca.spinRate, wRforce, 1e-12);
  EXPECT_EQ(cb.spinRate, 4.0);
  EXPECT_EQ(cb.complexModes->spinAxis, Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(cb.complexModes->stiffening);
  EXPECT_TRUE(cb.complexModes->coriolis && cb.complexModes->softening);
  const auto fa = eq40Hz(wRforce), fb = eq40Hz(4.0);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(ca.complexModes->frequencyHz[k], fa[k], 1e-10 * fa[k]);
    EXPECT_NEAR(cb.complexModes->frequencyHz[k], fb[k], 1e-10 * fb[k]);
  }
  EXPECT_EQ(cb.complexModes->sturmCount, 2);
  // The real modes at rest sit beside them: sqrt(k2/M), sqrt(k1/M).
  ASSERT_EQ(cb.frequencyHz.size(), 2);
  EXPECT_NEAR(cb.frequencyHz[0], std::sqrt(kK2 / kM) / (2 * std::numbers::pi), 1e-9);

  const test::RunResult inspect = runFlexdyn("inspect b.h5", dir_);
  ASSERT_EQ(inspect.status, 0) << inspect.err;
  EXPECT_NE(inspect.out.find("complex modes at spin 4 rad/s"), std::string::npos) << inspect.out;
  EXPECT_NE(inspect.out.find("Sturm count 2 gyroscopic frequencies"), std::string::npos)
      << inspect.out;
}

TEST_F(SpinModesCommand, SpinRatesWriteACampbellTableAndPlot) {
  const test::RunResult r =
      runFlexdyn("modes '" + kDeck +
                     "' --out db.h5 --component mass --nmodes 2 --spin-axis 0,0,1 "
                     "--spin-rates 0,10,20,30rpm --no-stiffening -q",
                 dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = test::slurp(dir_ / "db_mass_campbell.csv");
  EXPECT_EQ(csv.rfind("spin_rate_rad_per_s,spin_rate_rpm,pair_1_hz,pair_2_hz\n", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const synth::ComponentModes c = synth::ModalDatabase::open(dir_ / "db.h5").readComponent("mass");
  ASSERT_TRUE(c.campbell && c.complexModes);
  ASSERT_EQ(c.campbell->spinRates.size(), 4);
  for (Eigen::Index i = 0; i < 4; ++i) {
    const double w = c.campbell->spinRates[i];
    EXPECT_NEAR(w, 10.0 * static_cast<double>(i) * 2 * std::numbers::pi / 60, 1e-12);
    const auto f = eq40Hz(w); // no crossing here: the columns stay ascending
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(c.campbell->frequencyHz(i, k), f[k], 1e-9 * f[k]);
  }
  EXPECT_NEAR(c.complexModes->spinRate, 2 * std::numbers::pi * 30 / 60, 1e-12); // the last rate

  const test::RunResult plot =
      runFlexdyn("plot db.h5 --what campbell --out plots --format png", dir_);
  ASSERT_EQ(plot.status, 0) << plot.err;
  EXPECT_GT(std::filesystem::file_size(dir_ / "plots" / "mass_campbell.png"), 1000u);
}

TEST_F(SpinModesCommand, BadSpinInputIsAOneLineErrorAndNoDatabase) {
  const std::string base = "modes '" + kDeck + "' --out db.h5 --component mass --nmodes 2 -q ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--spin-rate 4", "need --spin-axis"},
      {"--spin-rate 4furlongs --spin-axis 0,0,1", "unknown unit 'furlongs'"},
      {"--spin-rate -1 --spin-axis 0,0,1", "must be a finite rate >= 0"},
      {"--spin-rate 4 --spin-axis 0,0,0", "must not be the zero vector"},
      {"--spin-rate 4 --spin-axis 1,2", "expects X,Y,Z"},
      {"--rforce 7", "RFORCE set 7 does not exist"},
      {"--rforce 1 --spin-axis 0,0,1", "give --rforce or --spin-axis, not both"},
      // AE/r1 = 500 < M w^2 = 588: spun past the radial divergence (the static solve gives a
      // compression; K' is indefinite radially).
      {"--spin-rate 14 --spin-axis 0,0,1", "indefinite"},
      // 12EI/r1^3 = 120 < M w^2 = 147: without the centrifugal tension the softened bar
      // diverges sideways (with it, it does not: SpinningSystemTest).
      {"--spin-rate 7 --spin-axis 0,0,1 --no-stiffening", "indefinite"},
  };
  for (const auto& [options, expected] : cases) {
    const test::RunResult r = runFlexdyn(base + options, dir_);
    EXPECT_NE(r.status, 0) << options;
    EXPECT_NE(r.err.find(expected), std::string::npos) << options << "\n" << r.err;
    // One line, or a usage error's line and its "(see flexdyn modes --help)".
    EXPECT_EQ(r.err.rfind("flexdyn", 0), 0u) << options << "\n" << r.err;
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 2) << options << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "db.h5")) << options;
    test::expectNoTemporaries(dir_);
  }
}

TEST_F(SpinModesCommand, BandIsForRealModesOnly) {
  const test::RunResult r =
      runFlexdyn("modes '" + kDeck + "' --out db.h5 --component mass --band 0,3 --rforce 1", dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--band is not available for complex modes"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "db.h5"));
}

TEST_F(SpinModesCommand, AFreeBodyCannotSpin) {
  // A free-free body has no vibration modes of its rigid motions in the rotating frame.
  std::ofstream(dir_ / "free.bdf") << "$ flexdyn units: length=m mass=kg time=s force=N\n"
                                      "PARAM,COUPMASS,1\nMAT1,1,1.e6,,0.3,1.\n"
                                      "PBAR,1,1,1.,0.1,0.1,0.2\nGRID,1,,0.,0.,0.\n"
                                      "GRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\n"
                                      "CBAR,1,1,1,2,0.,1.,0.\nCBAR,2,1,2,3,0.,1.,0.\n";
  const test::RunResult r = runFlexdyn(
      "modes free.bdf --out db.h5 --component beam --nmodes 8 --spin-rate 1 --spin-axis 0,0,1",
      dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("(free-free, 6 rigid-body motions)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "db.h5"));
  // Constrained but still free to move rigidly (the planar free beam: PS 345 on every grid).
  const std::string planar = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/free_beam_40.bdf";
  const test::RunResult p = runFlexdyn("modes '" + planar +
                                           "' --out db.h5 --component beam --nmodes 8 "
                                           "--spin-rate 1 --spin-axis 0,0,1 --no-stiffening",
                                       dir_);
  EXPECT_NE(p.status, 0);
  EXPECT_NE(p.err.find("(constrained, 3 rigid-body motions)"), std::string::npos) << p.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "db.h5"));
}
