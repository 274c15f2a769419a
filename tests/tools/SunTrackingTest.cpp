// Sun tracking over one orbit (data/scenarios/sun_tracking_orbit.toml): the generated station,
// 60 modes, held in LVLH by the CMG, two flexible wings on two-axis hinges driven by continuous
// drives from sun trackers, Newmark. Through the CLI:
//  - outside eclipse the array normal stays within 0.5 deg of the Sun line (issue 12), and the
//    pointing error is the type-1 drive's ramp lag K_B omega_c / A (docs/theory.md, "Continuous
//    drive") times sin of the angle between the first hinge axis and the Sun;
//  - the Earth's shadow is flagged for as long as the cylindrical-shadow closed form gives, from
//    the orbit's radius and the Sun's angle out of the orbit plane (beta, read from the run);
//  - the station stays in LVLH, the CMG inside its limit; the pointing history is plotted.
#include "solve/ResultsReader.hpp"
#include "tests/tools/ResultsColumn.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using flexdyn::solve::ResultsReader;
using flexdyn::test::column;

namespace {

constexpr double kDeg = M_PI / 180.0;

class SunTracking : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-sun-tracking");
    const fs::path src(FLEXDYN_SOURCE_DIR);
    fs::copy_file(src / "data/scenarios/sun_tracking_orbit.toml", dir_ / "sun.toml");
    ASSERT_NO_FATAL_FAILURE(
        flexdyn::test::runFlexdynAll(flexdyn::test::stationDatabaseCommands(
                                         {"simulate sun.toml --out sun.h5",
                                          "plot sun.h5 --what control --out plots --format png"}),
                                     dir_));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::vector<double> series(const std::string& path) {
    return column(ResultsReader(dir_ / "sun.h5"), path, 0);
  }

  static inline fs::path dir_;
};

TEST_F(SunTracking, NormalWithinHalfADegreeOfTheSunOutsideEclipse) {
  const std::vector<double> t = series("/time");
  // Drive constants from the scenario (A, K_B): the ramp lag K_B omega_c / A.
  const double A = 80000.0, KB = 320000.0;
  for (const char* tracker : {"tracker_1", "tracker_2"}) {
    const std::string g = std::string("/control/") + tracker + "/";
    const std::vector<double> error = series(g + "pointing_error"),
                              light = series(g + "sunlit_fraction"),
                              command = series(g + "command_1"), sunY = series(g + "sun_y");
    const double rate = (command.back() - command.front()) / (t.back() - t.front()); // omega_c
    double worst = 0;
    int sunlit = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= 300 && light[k] == 1.0) { // after the drives' start transient, in the Sun
        ++sunlit;
        worst = std::max(worst, error[k]);
        // The first hinge axis is station y: sin of its angle to the Sun is sqrt(1 - s_y^2).
        const double lag = KB * std::abs(rate) / A * std::sqrt(1 - sunY[k] * sunY[k]);
        EXPECT_NEAR(error[k], lag, 0.03 * lag) << tracker << " t = " << t[k];
      }
    EXPECT_GT(sunlit, 500) << tracker;
    EXPECT_LT(worst, 0.5 * kDeg) << tracker;
    // The orbit-adjust axis turns once per orbit (the mean motion of a 400 km orbit).
    EXPECT_NEAR(std::abs(rate), 2 * M_PI / 5553.0, 0.01 * 2 * M_PI / 5553.0) << tracker;
  }
}

TEST_F(SunTracking, EclipseLastsAsTheCylindricalShadowGives) {
  // An orbit of radius r with the Sun at beta out of its plane is in the shadow cylinder of the
  // Earth (radius R) for the arc 2 phi, cos phi = sqrt(1 - (R/r)^2) / cos beta: the time
  // T phi / pi. The conical umbra and penumbra differ from it by seconds at 400 km (1 %).
  const std::vector<double> t = series("/time"),
                            light = series("/control/tracker_1/sunlit_fraction"),
                            sunY = series("/control/tracker_1/sun_y");
  double dark = 0;
  for (std::size_t k = 1; k < t.size(); ++k)
    if (light[k] < 0.5) dark += t[k] - t[k - 1];
  double sinBeta = 0; // LVLH y = -h: s_y = -sin(beta)
  for (double s : sunY) sinBeta -= s / static_cast<double>(sunY.size());
  const double R = 6378136.3, r = 6778137.0, mu = 3.986004418e14;
  const double T = 2 * M_PI * std::sqrt(r * r * r / mu);
  const double phi = std::acos(std::sqrt(1 - (R / r) * (R / r)) / std::sqrt(1 - sinBeta * sinBeta));
  EXPECT_NEAR(sinBeta, std::sin(30 * kDeg), 0.01); // the scenario's node gives beta = 30 deg
  EXPECT_NEAR(dark, T * phi / M_PI, 0.01 * T * phi / M_PI);
}

TEST_F(SunTracking, StationStaysInLvlhAndTheCmgInsideItsLimit) {
  // The drives' start (the back-EMF of the commanded rates) nudges the station by 2e-4 rad;
  // then the drives' reactions on the CMG-held station leave 1e-5 rad (measured 9e-6).
  const std::vector<double> t = series("/time");
  for (const char* a : {"x", "y", "z"}) {
    const std::vector<double> e = series(std::string("/control/cmg/attitude_error_") + a),
                              T = series(std::string("/control/cmg/torque_") + a);
    double late = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= 300) late = std::max(late, std::abs(e[k]));
    EXPECT_LT(flexdyn::test::peak(e), 5e-4) << a; // rad
    EXPECT_LT(late, 2e-5) << a;
    EXPECT_LE(flexdyn::test::peak(T), 12000.0) << a;
  }
  EXPECT_GT(fs::file_size(dir_ / "plots" / "control_tracker_1.png"), 1000u);
}

} // namespace
