// flexdyn simulate with [spin] (artificial G, solve/ArtificialGravitySystem.hpp) end to end:
// flexdyn modes makes the eq. 40 mass's complex modes at 4 rad/s, flexdyn simulate spins a very
// large rigid centre with it under a step force (the report's Figure 19), and the interaction
// forces by both methods are the simultaneous solution of eq. 40 (its 4 x 4 closed form, as in
// tests/solve/ArtificialGravityTest.cpp); the listing, the CSV files, flexdyn plot and the
// shipped data/scenarios/spinning_station.toml; every key the spinning station does not take is a
// one-line error naming file:line:column and the key, with nothing written.
#include "synth/detail/Hdf5.hpp"
#include "tests/solve/Eq40Reference.hpp"
#include "tests/solve/HalfRange.hpp"
#include "tests/tools/ResultsColumn.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>

namespace fs = std::filesystem;
namespace h5 = flexdyn::synth::detail;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;

// Eq. 40: M1 = 3 kg at r1 = 2 m, AE/r1 = 500 N/m, 12EI/r1^3 = 120 N/m (data/decks/eq40_...).
constexpr double kM1 = 3.0, kR1 = 2.0, kK1 = 500.0, kK2 = 120.0, kW = 4.0;
constexpr double kMc = 3e9, kA0 = 0.1; // the centre, and its acceleration by the step force

/// Figure 19: the centre (1e9 M1) spinning at 4 rad/s about z through its centre of mass, the
/// mass at its centre, a step force M_c a0 in station y.
const std::string kFigure19 = R"([units]
length = "m"
mass = "kg"
time = "s"
force = "N"

[station]
name = "centre"
mass = 3e9
inertia = [[1e12, 0.0, 0.0], [0.0, 1e12, 0.0], [0.0, 0.0, 1e12]]

[spin]
rate = 4.0
axis = [0.0, 0.0, 1.0]

[[appendage]]
name = "mass"
database = "eq40.h5"
component = "mass"
attach_point = [0.0, 0.0, 0.0]
modes = "all"

[[force]]
point = [0.0, 0.0, 0.0]
force = [0.0, 3e8, 0.0]

[simulation]
duration = 5.0
output_interval = 0.01
integrator = "adams"
rtol = 1e-11
atol = 1e-13
summary_interval = 1.0
)";

class SpinningSimulate : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-spinning-simulate");
    const std::string deck = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/eq40_spinning_mass.bdf";
    const std::string base = "modes " + deck + " --component mass --nmodes 2 --interface 1 ";
    Result r =
        runFlexdyn(base + "--out eq40.h5 --spin-rate 4 --spin-axis 0,0,1 --no-stiffening -q", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    r = runFlexdyn(base + "--out real.h5 -q", dir_); // real modes only
    ASSERT_EQ(r.status, 0) << r.err;
    std::ofstream(dir_ / "fig19.toml") << kFigure19;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// fig19.toml with `from` replaced by `to` (appended when `from` is empty).
  static fs::path variant(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = kFigure19;
    if (from.empty())
      text += to;
    else {
      const auto at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    }
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

  static void expectFailure(const fs::path& scenario, const std::string& pattern) {
    const Result r =
        runFlexdyn("simulate " + scenario.string() + " --out bad.h5 --csv badcsv", dir_);
    EXPECT_NE(r.status, 0) << r.out;
    const std::string name = scenario.filename().string();
    EXPECT_TRUE(std::regex_search(
        r.err, std::regex("^flexdyn: error: .*" + name + ":[0-9]+:[0-9]+: " + pattern)))
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad.h5"));
    EXPECT_FALSE(fs::exists(dir_ / "badcsv"));
    flexdyn::test::expectNoTemporaries(dir_);
  }

  static fs::path dir_;
};

fs::path SpinningSimulate::dir_;

} // namespace

TEST_F(SpinningSimulate, Figure19LoadsByBothMethodsAreTheSimultaneousSolutionOfEq40) {
  const Result r =
      runFlexdyn("simulate fig19.toml --out fig19.h5 --csv csv --listing fig19.txt", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("(adams)"), std::string::npos) << r.err;
  const flexdyn::solve::ResultsReader res(dir_ / "fig19.h5");
  const std::vector<double> t = res.read("/time").values;
  ASSERT_EQ(t.size(), 501u);
  const flexdyn::test::Eq40Reference reference(kM1, kK1, kK2, kW, kA0);
  // The steady pull outward: the mass at its deflected radius r1 + u_s, (k1 - M1 w^2) u_s =
  // M1 w^2 r1, pulls with k1 u_s (by both methods; the first output is the steady spin).
  const double us = kM1 * kW * kW * kR1 / (kK1 - kM1 * kW * kW);
  const Eigen::Vector2d steady(kK1 * us, 0);
  double peak = 0, worst[2] = {0, 0};
  const char* methods[2] = {"modal_acceleration", "modal_displacement"};
  for (int m = 0; m < 2; ++m) {
    const std::string path = std::string("/loads/mass/") + methods[m] + "/force";
    const std::vector<double> fx = flexdyn::test::column(res, path, 0);
    const std::vector<double> fy = flexdyn::test::column(res, path, 1);
    EXPECT_NEAR(fx[0], steady.x(), 2e-9 * steady.x()) << methods[m];
    for (std::size_t k = 0; k < t.size(); ++k) {
      const Eigen::Vector2d ref = reference(t[k]);
      peak = std::max(peak, ref.norm());
      worst[m] = std::max(worst[m], (Eigen::Vector2d(fx[k], fy[k]) - steady - ref).norm());
    }
  }
  std::printf("Figure 19 by flexdyn simulate: max |F - eq. 40| / peak = %.2e (modal acceleration), "
              "%.2e (modal displacement), peak %.4f N\n",
              worst[0] / peak, worst[1] / peak, peak);
  EXPECT_GT(peak, 0.1);
  EXPECT_LT(worst[0], 1e-6 * peak) << "modal acceleration";
  EXPECT_LT(worst[1], 1e-6 * peak) << "modal displacement";

  // The run is marked artificial G, with its spin; the states are named.
  const auto file = h5::openReadOnly((dir_ / "fig19.h5").string());
  EXPECT_EQ(h5::readStringAttribute(file, "analysis"), "artificial-g");
  EXPECT_EQ(h5::readDoubleAttribute(file, "spin_rate"), 4.0);
  EXPECT_EQ(h5::readStringAttribute(file, "kind"), "simulate");
  EXPECT_NE(h5::readStringAttribute(file, "scenario").find("[spin]"), std::string::npos);
  EXPECT_EQ(res.read("/states/mass/modal_z1").dims, (std::vector<std::uint64_t>{501, 2}));
  EXPECT_EQ(flexdyn::test::column(res, "/states/rate", 2)[0], 4.0);

  for (const char* csv : {"states_position.csv", "states_attitude.csv", "states_rate.csv",
                          "states_mass_modal_z1.csv", "states_mass_modal_z2.csv",
                          "accelerations_linear.csv", "loads_mass_modal_acceleration_force.csv",
                          "loads_mass_modal_displacement_moment.csv", "forces_1_force.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "csv" / csv)) << csv;
  const std::string listing = slurp(dir_ / "fig19.txt");
  for (const char* row :
       {"TIME = 0.0000 s", "TIME = 5.0000 s", "SPACECRAFT QUATERNION", "SPACECRAFT (STATION AXES)",
        "MODAL RESPONSE (SPINNING)", "  mass    1", "  mass    2", "mass FORCE (MA)",
        "mass FORCE (MD)", "mass TORQUE (MD)", "DSTURB FORCE 1"})
    EXPECT_NE(listing.find(row), std::string::npos) << row;
  const Result plot = runFlexdyn("plot fig19.h5 --out plots", dir_);
  EXPECT_EQ(plot.status, 0) << plot.err;
}

TEST_F(SpinningSimulate, ShippedSpinningStationRuns) {
  const fs::path src(FLEXDYN_SOURCE_DIR);
  fs::copy_file(src / "data/scenarios/spinning_station.toml", dir_ / "spinning_station.toml",
                fs::copy_options::overwrite_existing);
  fs::copy_file(dir_ / "eq40.h5", dir_ / "eq40_spinning_mass.h5",
                fs::copy_options::overwrite_existing); // the header's flexdyn modes line
  const Result r = runFlexdyn("simulate spinning_station.toml --out station.h5 -q", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const flexdyn::solve::ResultsReader res(dir_ / "station.h5");
  // CVODE stops and restarts at the thruster pulse's start and end (1 s and 1.5 s).
  EXPECT_EQ(h5::readIntAttribute(h5::openReadOnly((dir_ / "station.h5").string()), "restarts"), 2);
  // Every pair retained, undamped: the clamp reaction and the inertial sum are the same load in
  // the bar's plane (out of it, and in the moment, the guide at grid 2 takes a part). The damped
  // mass_plus_x's differ by the damping force, which the clamp reaction K q does not carry.
  for (const char* j : {"mass_minus_x"}) {
    const std::string base = std::string("/loads/") + j;
    for (std::size_t c = 0; c < 2; ++c) {
      const std::vector<double> a =
          flexdyn::test::column(res, base + "/modal_acceleration/force", c);
      const std::vector<double> d =
          flexdyn::test::column(res, base + "/modal_displacement/force", c);
      EXPECT_LT(flexdyn::test::maxDifference(a, d), 1e-6 * flexdyn::test::peak(d)) << j << c;
    }
  }
  // The wobble (the initial transverse rate, the pulse and the damper's own momentum normal to
  // the spin) dies out under the wobble damper: measured 0.087 rad/s over the first 2 s, 0.0022
  // over the last 2 s.
  const std::vector<double> t = res.time(), wx = flexdyn::test::column(res, "/states/rate", 0);
  EXPECT_LT(flexdyn::test::halfRange(t, wx, 8, 10), 0.1 * flexdyn::test::halfRange(t, wx, 0, 2));
}

TEST_F(SpinningSimulate, KeysTheSpinningStationDoesNotTakeAreNamed) {
  expectFailure(variant("flex.toml",
                        "mass = 3e9\ninertia = [[1e12, 0.0, 0.0], [0.0, 1e12, 0.0], "
                        "[0.0, 0.0, 1e12]]",
                        "database = \"eq40.h5\"\ncomponent = \"mass\"\nmodes = \"all\""),
                "station\\.database: complex modes of a free-free station are not available yet");
  expectFailure(variant("hinge.toml", "modes = \"all\"",
                        "modes = \"all\"\nhinge_axes = [[0.0, "
                        "0.0, 1.0]]"),
                "appendage\\[1\\]\\.hinge_axes: a spinning station's appendages are fixed");
  expectFailure(variant("real.toml", "\"eq40.h5\"", "\"real.h5\""),
                "appendage\\[1\\]\\.component: component mass in .*real.h5 has no complex modes");
  expectFailure(variant("rate.toml", "rate = 4.0", "rate = 5.0"),
                "spin\\.rate: appendage mass: .* has complex modes at 4");
  expectFailure(variant("zero.toml", "rate = 4.0", "rate = 0.0"), "spin\\.rate: must be > 0");
  expectFailure(variant("axis.toml", "axis = [0.0, 0.0, 1.0]", "axis = [1.0, 0.0, 0.0]"),
                "spin\\.axis: appendage mass: .* spins about \\(0, 0, 4\\)");
  expectFailure(
      variant("off.toml", "attach_point = [0.0, 0.0, 0.0]", "attach_point = [0.0, 1.0, 0.0]"),
      "appendage\\[1\\]\\.attach_point: appendage mass: its complex modes spin about "
      "an axis through");
  expectFailure(variant("pair.toml", "modes = \"all\"", "modes = [1, 3]"),
                "appendage\\[1\\]\\.modes: pair 3 is not among the 2 complex-mode pairs");
  expectFailure(variant("selected.toml", "modes = \"all\"", "modes = \"selected\""),
                "appendage\\[1\\]\\.modes: a spinning appendage retains pairs");
  expectFailure(
      variant("damping.toml", "modes = \"all\"", "modes = \"all\"\ndamping = [0.01, 0.02, 0.03]"),
      "appendage\\[1\\]\\.damping: 3 values for 2 retained");
  expectFailure(variant("newmark.toml", "integrator = \"adams\"", "integrator = \"newmark\""),
                "simulation\\.integrator: \"newmark\" is a second-order method for the zero-G");
  expectFailure(variant("alpha.toml", "integrator = \"adams\"",
                        "integrator = \"generalized-alpha\"\nstep = 0.001"),
                "simulation\\.integrator: \"generalized-alpha\" is a second-order method");
  expectFailure(variant("mdt.toml", "", "include_motion_dependent_terms = true\n"),
                "simulation\\.include_motion_dependent_terms: a zero-G solver key");
  expectFailure(variant("ic.toml", "", "\n[initial]\nrate = [0.0, 0.0, 4.1]\n"),
                "initial\\.rate: a spinning station starts in its steady spin");
  expectFailure(variant("grid.toml", "\npoint = [0.0, 0.0, 0.0]", "\ngrid = 7"),
                "force\\[1\\]\\.grid: the station is rigid and has no grids");
  expectFailure(variant("cut.toml", "modes = \"all\"",
                        "modes = \"all\"\n[[appendage.cut]]\nname = \"root\"\ngrid = 1\n"
                        "outboard = [7]"),
                "appendage\\[1\\]\\.cut\\[1\\]\\.outboard: grid 7 is not in appendage mass");
  // [spin.wobble_damper] with one key changed or added: (file, keys, message).
  const std::vector<std::array<std::string, 3>> dampers{
      {"wd1.toml", "momentum_direction = [0.0, 0.0, 2.0]", "momentum_direction: lies on the spin"},
      {"wd2.toml", "gimbal_inertia = 0.0", "gimbal_inertia: must be > 0"},
      {"wd3.toml", "spring = -1.0", "spring: must be >= 0"},
      {"wd4.toml", "stiffness = 1.0", "stiffness: "}};
  for (const auto& [file, key, message] : dampers) {
    std::string keys =
        "momentum = 20.0\ngimbal_inertia = 1.0\nmomentum_direction = [1.0, 0.0, 0.0]\n";
    const std::string name = key.substr(0, key.find(' '));
    if (const auto at = keys.find(name + " ="); at != std::string::npos)
      keys.erase(at, keys.find('\n', at) + 1 - at);
    expectFailure(variant(file, "axis = [0.0, 0.0, 1.0]",
                          "axis = [0.0, 0.0, 1.0]\n[spin.wobble_damper]\n" + keys + key),
                  "spin\\.wobble_damper\\." + message);
  }
  expectFailure(variant("perturb.toml", "axis = [0.0, 0.0, 1.0]",
                        "axis = [0.0, 0.0, 1.0]\ninitial_rate_perturbation = [0.1]"),
                "spin\\.initial_rate_perturbation: ");
}

TEST_F(SpinningSimulate, ComplexModesWithoutTheSteadyForceAreRefusedByName) {
  // A database from before the steady force was stored (the dataset removed from a copy).
  fs::copy_file(dir_ / "eq40.h5", dir_ / "old.h5", fs::copy_options::overwrite_existing);
  const hid_t f = H5Fopen((dir_ / "old.h5").string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GE(H5Ldelete(f, "/components/mass/complex_modes/interface/steady_force", H5P_DEFAULT), 0);
  H5Fclose(f);
  expectFailure(variant("old.toml", "\"eq40.h5\"", "\"old.h5\""),
                "appendage\\[1\\]\\.component: component mass in .*old.h5: its complex modes lack "
                "the steady force");
}

TEST_F(SpinningSimulate, SectionLoadAtTheRootIsTheInterfaceLoad) {
  // A cut at the interface grid with the mass's grid outboard: by modal acceleration the same sum
  // of inertial forces as the interface load (appendage and station axes coincide here); by modal
  // displacement the force summation equals the clamp reaction in the bar's plane (out of it the
  // guide at grid 2 takes a part, which no cut through the bar sees).
  const fs::path sc = variant("cut_root.toml", "modes = \"all\"",
                              "modes = \"all\"\n[[appendage.cut]]\nname = \"root\"\ngrid = 1\n"
                              "outboard = [2]");
  const Result r = runFlexdyn("simulate " + sc.string() + " --out cut.h5 -q", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const flexdyn::solve::ResultsReader res(dir_ / "cut.h5");
  using flexdyn::test::column;
  for (std::size_t c = 0; c < 3; ++c) {
    const auto ma = column(res, "/loads/mass/modal_acceleration/force", c);
    const auto cut = column(res, "/loads/mass/sections/root/force", c);
    const double scale = std::max(flexdyn::test::peak(ma), 1.0);
    EXPECT_LT(flexdyn::test::maxDifference(ma, cut), 1e-9 * scale) << "force " << c;
    const auto mam = column(res, "/loads/mass/modal_acceleration/moment", c);
    const auto cutm = column(res, "/loads/mass/sections/root/moment", c);
    EXPECT_LT(flexdyn::test::maxDifference(mam, cutm), 1e-9 * scale) << "moment " << c;
  }
  for (std::size_t c = 0; c < 2; ++c) {
    const auto md = column(res, "/loads/mass/modal_displacement/force", c);
    const auto cut = column(res, "/loads/mass/sections/root/modal_displacement/force", c);
    EXPECT_LT(flexdyn::test::maxDifference(md, cut), 1e-6 * flexdyn::test::peak(md)) << c;
  }
}

TEST_F(SpinningSimulate, WobbleDamperDampsTheNutation) {
  // The rigid station of tests/solve/ArtificialGravityTest.cpp's wobble damper (I = 600, 600,
  // 1000 about its centre, spinning at 1 rad/s, 0.05 rad/s transverse), from the scenario keys.
  auto scenario = [&](const std::string& name, bool damper) {
    std::string text = R"([units]
length = "m"
mass = "kg"
time = "s"
force = "N"

[station]
mass = 100.0
inertia = [[600.0, 0.0, 0.0], [0.0, 600.0, 0.0], [0.0, 0.0, 1000.0]]

[spin]
rate = 1.0
axis = [0.0, 0.0, 1.0]
initial_rate_perturbation = [0.05, 0.0, 0.0]
)";
    if (damper)
      text += "[spin.wobble_damper]\nmomentum = 20.0\ngimbal_inertia = 1.0\nspring = 0.45\n"
              "damping = 0.4\nmomentum_direction = [1.0, 0.0, 0.0]\n";
    text += "\n[simulation]\nduration = 240.0\noutput_interval = 0.02\nintegrator = \"adams\"\n"
            "rtol = 1e-10\natol = 1e-12\nsummary_interval = 60.0\n";
    std::ofstream(dir_ / name) << text;
    const Result r = runFlexdyn(
        "simulate " + name + " --out " + name + ".h5 --listing " + name + ".txt -q", dir_);
    EXPECT_EQ(r.status, 0) << r.err;
    return fs::path(dir_ / (name + ".h5"));
  };
  using flexdyn::test::column;
  using flexdyn::test::halfRange;
  const flexdyn::solve::ResultsReader off(scenario("wd_off.toml", false));
  const std::vector<double> t = off.time();
  EXPECT_NEAR(halfRange(t, column(off, "/states/rate", 0), 200, 240), 0.05, 1e-6);
  const flexdyn::solve::ResultsReader on(scenario("wd_on.toml", true));
  const std::vector<double> wx = column(on, "/states/rate", 0);
  EXPECT_LT(halfRange(t, wx, 200, 240), 1e-3 * 0.05);
  // The damper's torque is the rate of change of the station's own angular momentum (N axes):
  // C_0 I omega at the end minus at the start is the integral of C_0 T (trapezoids).
  std::vector<std::vector<double>> q(4), w(3), T(3);
  for (std::size_t c = 0; c < 4; ++c) q[c] = column(on, "/states/attitude", c);
  for (std::size_t c = 0; c < 3; ++c) {
    w[c] = column(on, "/states/rate", c);
    T[c] = column(on, "/control/wobble_damper/torque", c);
  }
  auto C0 = [&](std::size_t k) {
    const Eigen::Quaterniond qk(q[0][k], q[1][k], q[2][k], q[3][k]);
    return qk.normalized().toRotationMatrix();
  };
  const Eigen::Vector3d I(600, 600, 1000);
  auto H = [&](std::size_t k) {
    return Eigen::Vector3d(C0(k) * I.cwiseProduct(Eigen::Vector3d(w[0][k], w[1][k], w[2][k])));
  };
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const Eigen::Vector3d a = C0(k) * Eigen::Vector3d(T[0][k], T[1][k], T[2][k]);
    const Eigen::Vector3d b = C0(k + 1) * Eigen::Vector3d(T[0][k + 1], T[1][k + 1], T[2][k + 1]);
    integral += 0.5 * (t[k + 1] - t[k]) * (a + b);
  }
  EXPECT_GT(integral.norm(), 1.0); // it does act
  EXPECT_LT((H(t.size() - 1) - H(0) - integral).norm(), 1e-3 * 20.0);
  // The gimbal's states and the torque are in the listing.
  const std::string listing = slurp(dir_ / "wd_on.toml.txt");
  EXPECT_NE(listing.find("WOBBLE DAMPER"), std::string::npos);
  EXPECT_NE(listing.find("CONTROL SYSTEM TORQUE"), std::string::npos);
}

TEST_F(SpinningSimulate, BdfAndTheInitialPlacementGiveTheSameFigure19Loads) {
  // Figure 19 again by BDF, with the system's centre of mass placed at (1, 2, 3) moving at
  // (0.1, 0, 0) and the station turned 45 deg about z at t = 0: uniform motion and a turn about
  // the spin axis change nothing in station axes, so the loads are still eq. 40's.
  std::string text = kFigure19;
  text.replace(text.find("integrator = \"adams\""), 20, "integrator = \"bdf\"");
  text += "\n[initial]\nposition = [1.0, 2.0, 3.0]\nvelocity = [0.1, 0.0, 0.0]\n"
          "attitude = [0.9238795325112867, 0.0, 0.0, 0.3826834323650898]\n";
  std::ofstream(dir_ / "fig19_bdf.toml") << text;
  const Result r = runFlexdyn("simulate fig19_bdf.toml --out fig19_bdf.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("(bdf)"), std::string::npos) << r.err;
  const flexdyn::solve::ResultsReader res(dir_ / "fig19_bdf.h5");
  using flexdyn::test::column;
  // t = 0: O_B is the centre of mass to 1e-8 m here (the centre is 1e9 times the mass).
  const double p0[3] = {1.0, 2.0, 3.0}, v0[3] = {0.1, 0.0, 0.0},
               q0[4] = {0.9238795325112867, 0.0, 0.0, 0.3826834323650898};
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_NEAR(column(res, "/states/position", c)[0], p0[c], 1e-8) << c;
    EXPECT_NEAR(column(res, "/states/velocity", c)[0], v0[c], 1e-7) << c;
  }
  for (std::size_t c = 0; c < 4; ++c)
    EXPECT_NEAR(column(res, "/states/attitude", c)[0], q0[c], 1e-15) << c;
  const std::vector<double> t = res.read("/time").values;
  const flexdyn::test::Eq40Reference reference(kM1, kK1, kK2, kW, kA0);
  const double us = kM1 * kW * kW * kR1 / (kK1 - kM1 * kW * kW);
  const Eigen::Vector2d steady(kK1 * us, 0);
  double peak = 0, worst = 0;
  for (const char* m : {"modal_acceleration", "modal_displacement"}) {
    const std::string path = std::string("/loads/mass/") + m + "/force";
    const std::vector<double> fx = column(res, path, 0), fy = column(res, path, 1);
    for (std::size_t k = 0; k < t.size(); ++k) {
      const Eigen::Vector2d ref = reference(t[k]);
      peak = std::max(peak, ref.norm());
      worst = std::max(worst, (Eigen::Vector2d(fx[k], fy[k]) - steady - ref).norm());
    }
  }
  std::printf("Figure 19 by BDF, placed and turned: max |F - eq. 40| / peak = %.2e\n",
              worst / peak);
  EXPECT_GT(peak, 0.1);
  EXPECT_LT(worst, 1e-6 * peak); // measured 1.5e-7
}
