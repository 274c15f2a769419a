// The scenario's control sections ([orbit], [attitude_reference], [control]): every section read
// into its spec, bad input reported at file:line:column with the key, the set-up's ControlLoop,
// its run against a closed form, and the results' /control datasets with their units.
//
// References: the epoch's Julian date by hand (J2000.0 = JD 2451545.0 at 2000-01-01T12:00, plus
// 8766 days to 2024-01-01 and 79 to 2024-03-20); the jets' first switch-off from the rigid
// single-axis motion under a constant torque (below); the CMG's default inertia from the rigid
// station's own inertia about its centre of mass (the scenario's `inertia`), and its torque at
// t = 0 from Figure 9 (K I (tau_lead / tau_lag) theta at the start); the orbit radius from the
// scenario's semi-major axis and eccentricity.
#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"
#include "solve/SimulationResults.hpp"
#include "solve/SimulationSetup.hpp"
#include "solve/SummaryListing.hpp"
#include "synth/ModalDatabase.hpp"

#include "ControlScenarios.hpp"
#include "CoupledModels.hpp"
#include "ScenarioErrors.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace flexdyn;
using test::jet;
using test::kEvery;
using test::kUnits;

namespace {

constexpr double deg = M_PI / 180.0;

/// A rigid station with the Figure 46 jets about z: 1 deg off about z, two pairs of 200 lbf jets
/// at +-15 ft on x, each pair a 6000 ft lbf couple; I_z = 5e5 slug ft^2.
const std::string kJets = kUnits + R"(
[station]
mass = 1.0e4
inertia = [[1.0e6, 0.0, 0.0], [0.0, 1.2e6, 0.0], [0.0, 0.0, 5.0e5]]

[simulation]
duration = 2.0
output_interval = 0.1
rtol = 1e-10
atol = 1e-12
summary_interval = 1.0

[initial]
attitude = [0.99996192306417, 0.0, 0.0, 0.00872653549837] # 1 deg about z

[[control.reaction_jets]]
name = "rcs"

[[control.reaction_jets.channel]]
axis = "z"
k1 = 2.0
k2 = 0.5
deadband_deg = 0.5
hysteresis_deg = 0.1
)" + jet("[15.0, 0.0, 0.0]", "[0.0, 1.0, 0.0]", "200.0", "z", 1) +
                          jet("[-15.0, 0.0, 0.0]", "[0.0, -1.0, 0.0]", "200.0", "z", 1) +
                          jet("[15.0, 0.0, 0.0]", "[0.0, -1.0, 0.0]", "200.0", "z", -1) +
                          jet("[-15.0, 0.0, 0.0]", "[0.0, 1.0, 0.0]", "200.0", "z", -1);

class ControlScenarioTest : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = test::emptyDirectory("flexdyn-control-scenario");
    const auto wing = test::beamComponent("wing", test::beamSpec(true, 0.5, 6.0, 8.0, 1.5), 3);
    synth::ModalDatabase::create(dir_ / "wing.h5", {"ft", "slug", "s", "lbf"})
        .writeComponent(*wing);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static solve::Scenario parse(const std::string& text) {
    return solve::parseScenario(text, dir_ / "case.toml");
  }
  /// Reads `text` (and builds its set-up with `setUp`); expects the ScenarioError there.
  static void expectError(const std::string& text, const std::string& key, const std::string& at,
                          const std::string& message, bool setUp = false) {
    test::expectScenarioError(
        [&] {
          const solve::Scenario s = parse(text);
          if (setUp) (void)solve::buildSimulation(s);
        },
        text, (dir_ / "case.toml").string(), key, at, message);
  }

  static fs::path dir_;
};

fs::path ControlScenarioTest::dir_;

/// Column 0 of `path` at every output time.
std::vector<double> column(const solve::ResultsReader& r, const std::string& path) {
  const solve::ResultsSeries s = r.read(path);
  EXPECT_EQ(s.dims.size(), 2u) << path;
  std::vector<double> v;
  for (std::size_t k = 0; k < s.dims[0]; ++k) v.push_back(s.values[k * s.dims[1]]);
  return v;
}

} // namespace

TEST_F(ControlScenarioTest, EverySectionIsRead) {
  const solve::Scenario s = parse(kEvery);
  ASSERT_TRUE(s.orbit);
  EXPECT_DOUBLE_EQ(s.orbit->elements.semiMajorAxis, 6778137.0);
  EXPECT_NEAR(s.orbit->elements.inclination, 51.6 * deg, 1e-15);
  EXPECT_NEAR(s.orbit->elements.raan, 30.0 * deg, 1e-15);
  EXPECT_EQ(s.orbit->elements.meanAnomaly, 0.0);
  EXPECT_NEAR(s.orbit->epochJulianDate, 2460390.0, 1e-9); // by hand, see the head
  EXPECT_EQ(s.orbit->earth.j5, 0.0);
  EXPECT_EQ(s.orbit->earth.j2, control::EarthZonalModel{}.j2);
  ASSERT_TRUE(s.attitudeReference);
  EXPECT_TRUE(s.attitudeReference->lvlh);

  ASSERT_EQ(s.control.reactionJets.size(), 1u);
  const solve::ReactionJetsSpec& j = s.control.reactionJets[0];
  EXPECT_EQ(j.samplePeriod, 0.5);
  EXPECT_FALSE(j.parameters.impulseStates);
  ASSERT_EQ(j.parameters.channels.size(), 1u);
  EXPECT_EQ(j.parameters.channels[0].axis, 0);
  EXPECT_EQ(j.parameters.channels[0].deadband, 0.01);
  EXPECT_EQ(j.parameters.channels[0].hysteresis, 0.0);
  EXPECT_EQ(j.parameters.channels[0].minimumOnTime, 0.2);
  ASSERT_EQ(j.mounts.size(), 2u);
  EXPECT_EQ(j.parameters.jets[1].sign, -1);
  EXPECT_EQ(j.mounts[1].direction, Eigen::Vector3d(0, 0, -1));
  EXPECT_FALSE(j.mounts[1].grid);

  ASSERT_EQ(s.control.cmgs.size(), 1u);
  const control::SimplifiedCmgParameters& c = s.control.cmgs[0].parameters;
  EXPECT_TRUE(c.cmgLoop);
  EXPECT_EQ(c.naturalFrequency, 2.0);
  EXPECT_EQ(c.dampingRatio, 0.707); // the default
  EXPECT_EQ(c.initialMomentum, Eigen::Vector3d(0, 10, 0));
  EXPECT_EQ(c.channels[0].torqueLimit, 1000.0);
  EXPECT_EQ(c.channels[0].inertia, 0.0); // the structure's, from the set-up

  ASSERT_EQ(s.control.sunTrackers.size(), 1u);
  EXPECT_EQ(s.control.sunTrackers[0].arrayNormal, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(s.control.arrayDrives.size(), 2u);
  const solve::ArrayDriveSpec &a = s.control.arrayDrives[0], &b = s.control.arrayDrives[1];
  EXPECT_FALSE(a.onOff);
  EXPECT_EQ(a.axis, 0);
  EXPECT_EQ(a.sunTracker, "tracker");
  EXPECT_EQ(a.trackerAxis, 0);
  EXPECT_EQ(a.continuous.torqueLimit, 500.0);
  EXPECT_TRUE(b.onOff);
  EXPECT_EQ(b.axis, 1);
  ASSERT_TRUE(b.commandAngle);
  EXPECT_NEAR(*b.commandAngle, 3.0 * deg, 1e-15);
  EXPECT_NEAR(b.onOffParameters.thetaEps, 1.0 * deg, 1e-15);
  EXPECT_EQ(b.onOffParameters.K_F, 50.0);
}

TEST_F(ControlScenarioTest, SetUpBuildsTheLoop) {
  solve::SimulationSetup setup = solve::buildSimulation(parse(kEvery));
  ASSERT_TRUE(setup.loop);
  const solve::ControlLoop& loop = *setup.loop;
  ASSERT_EQ(loop.systemCount(), 4u); // jets, CMG, then the drives
  EXPECT_EQ(loop.systemName(0), "rcs");
  EXPECT_EQ(loop.systemName(1), "cmg");
  EXPECT_EQ(loop.systemName(2), "orbit_adjust");
  EXPECT_EQ(loop.systemName(3), "seasonal");
  ASSERT_EQ(loop.trackerCount(), 1u);
  EXPECT_EQ(loop.trackerName(0), "tracker");
  EXPECT_EQ(loop.orbitSignals().size(), 3u); // the orbit position
  EXPECT_GT(loop.stateSize(), loop.structureSize());
  // A scenario without control sections has no loop.
  EXPECT_FALSE(solve::buildSimulation(parse(kJets.substr(0, kJets.find("[[control")))).loop);
}

TEST_F(ControlScenarioTest, CmgInertiaDefaultsToTheStructuresAboutItsCentreOfMass) {
  // A rigid station with its centre of mass off O_S: the structure's inertia about its centre
  // of mass is the station's `inertia`; the massMatrix block is about O_S, so a missing shift
  // would add m (|c|^2 - c_x^2) = 1e4 * 1 to I_xx. Figure 9 at t = 0: T = K I r theta,
  // r = lead / lag, theta = -0.01 rad (the station 0.01 rad about x).
  const double angle = 0.01, K = 0.02, r = 4.0, Ixx = 1.0e6;
  std::string text = kUnits + R"(
[station]
mass = 1.0e4
cg = [0.0, 1.0, 0.0]
inertia = [[1.0e6, 0.0, 0.0], [0.0, 1.2e6, 0.0], [0.0, 0.0, 5.0e5]]

[simulation]
duration = 1.0

[initial]
attitude = [W, X, 0.0, 0.0] # the angle about x

[[control.cmg]]
name = "cmg"

[[control.cmg.channel]]
axis = "x"
gain = 0.02
lead_time = 4.0
lag_time = 1.0
)";
  std::ostringstream w, x;
  w.precision(17);
  x.precision(17);
  w << std::cos(angle / 2);
  x << std::sin(angle / 2);
  text = test::replaced(test::replaced(text, "W,", w.str() + ","), "X,", x.str() + ",");
  solve::SimulationSetup setup = solve::buildSimulation(parse(text));
  ASSERT_TRUE(setup.loop);
  solve::ControlLoop& loop = *setup.loop;
  const Eigen::VectorXd y = loop.initialState(0, setup.initialState);
  solve::Snapshot snap;
  ASSERT_EQ(loop.snapshot(0, y, snap), solve::EvaluationStatus::Ok);
  const std::vector<solve::SignalInfo>& names = loop.signals(0);
  const auto at = std::find_if(names.begin(), names.end(), [](const solve::SignalInfo& i) {
    return i.name == "commanded_torque_x";
  });
  ASSERT_NE(at, names.end());
  const double torque = snap.controlSignals[0][at - names.begin()];
  EXPECT_NEAR(torque / (K * Ixx * r * -angle), 1.0, 1e-12) << torque;
  EXPECT_NEAR(snap.controlTorque.x(), torque, 1e-9 * std::abs(torque));
}

TEST_F(ControlScenarioTest, JetsFromTheScenarioSwitchOffAtTheClosedForm) {
  // Rigid axis, torque -T from t = 0 (e = K1 K2 theta = -1 deg beyond the -0.5 deg deadband):
  // attitude phi = phi0 - a t^2 / 2, a = T / I_z; error theta = -phi, rate omega = -a t. The
  // channel switches off when e = K1 (K2 theta - omega) rises through -(deadband - h):
  //   K1 K2 a t^2 / 2 + K1 a t - K1 K2 phi0 + (deadband - h) = 0.
  const double k1 = 2, k2 = 0.5, a = 6000.0 / 5.0e5, phi0 = 1.0 * deg, off = 0.4 * deg;
  const double A = k1 * k2 * a / 2, B = k1 * a, C = off - k1 * k2 * phi0;
  const double tOff = (-B + std::sqrt(B * B - 4 * A * C)) / (2 * A);
  solve::SimulationSetup setup = solve::buildSimulation(parse(kJets));
  const solve::SimulationResult r = solve::simulate(setup);
  ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  ASSERT_FALSE(r.events.empty());
  std::printf("first event at %.12f s, closed form %.12f s\n", r.events[0].time, tOff);
  EXPECT_NEAR(r.events[0].time, tOff, 1e-7);
  EXPECT_EQ(r.states[0].size(), setup.loop->stateSize()); // the controllers' states appended
  EXPECT_NEAR(r.snapshots[0].controlTorque.z(), -6000.0, 1e-9);

  std::ostringstream listing;
  solve::writeSummaryListing(listing, setup, r, 1.0);
  EXPECT_NE(listing.str().find("  CONTROL SYSTEM TORQUE         0.000000E+00    0.000000E+00   "
                               "-6.000000E+03"),
            std::string::npos)
      << listing.str();
}

TEST_F(ControlScenarioTest, ResultsHoldTheControlDatasetsWithUnits) {
  const fs::path file = dir_ / "results.h5";
  for (const std::string& text : {kJets, kEvery}) {
    const solve::Scenario s = parse(text);
    solve::SimulationSetup setup = solve::buildSimulation(s);
    setup.options.duration = 0.5;
    const solve::SimulationResult r = solve::simulate(setup);
    ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
    solve::writeSimulationResults(file, s, setup, r, {"test", "test"});
    const solve::ResultsReader f(file);
    const auto units = [&](const std::string& path) {
      EXPECT_TRUE(f.hasDataset(path)) << path;
      return f.hasDataset(path) ? f.read(path).units : "";
    };
    EXPECT_EQ(units("/control/rcs/attitude_error_" + std::string(text == kJets ? "z" : "x")),
              "rad");
    EXPECT_EQ(units("/control/rcs/torque_z"), "lbf*ft");
    EXPECT_EQ(f.read("/control/torque").columns, (std::vector<std::string>{"x", "y", "z"}));
    if (text == kJets) {
      EXPECT_EQ(units("/control/rcs/rate_error_z"), "rad/s");
      EXPECT_EQ(units("/control/rcs/jet0_impulse"), "lbf*s");
      EXPECT_EQ(f.read("/control/rcs/firing_z").values[0], -1.0);
      const solve::ResultsSeries e = f.read("/control/events");
      ASSERT_EQ(e.dims, (std::vector<std::uint64_t>{r.events.size(), 3}));
      EXPECT_EQ(e.values[0], r.events[0].time);
      EXPECT_EQ(e.values[2], r.events[0].direction);
      continue;
    }
    EXPECT_EQ(units("/control/cmg/cmg_momentum_y"), "lbf*ft*s");
    EXPECT_EQ(units("/control/cmg/cmg_torque_rate_y"), "lbf*ft/s");
    EXPECT_EQ(units("/control/tracker/pointing_error"), "rad");
    EXPECT_EQ(units("/control/tracker/sunlit_fraction"), "1");
    EXPECT_EQ(units("/control/orbit_adjust/rate"), "rad/s");
    EXPECT_EQ(units("/control/seasonal/holding_torque"), "lbf*ft");
    // The orbit in metres whatever the structure's length unit: within the osculating swing
    // (J2 short-period terms, some km) of a (1 +- e).
    EXPECT_EQ(units("/control/orbit/position_x"), "m");
    const std::vector<double> x = column(f, "/control/orbit/position_x"),
                              y = column(f, "/control/orbit/position_y"),
                              z = column(f, "/control/orbit/position_z");
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double radius = std::hypot(x[k], y[k], z[k]);
      EXPECT_GT(radius, 6778137.0 * (1 - 0.001) - 2e4);
      EXPECT_LT(radius, 6778137.0 * (1 + 0.001) + 2e4);
    }
  }
}

TEST_F(ControlScenarioTest, BadOrbitAndReference) {
  const std::string& g = kEvery;
  expectError(test::replaced(g, "time = \"s\"", "time = \"min\""), "orbit", "[orbit]",
              "must be \"s\"");
  expectError(test::replaced(g, "eccentricity = 0.001", "eccentricity = 1.25"),
              "orbit.eccentricity", "1.25", "[0, 1)");
  expectError(test::replaced(g, "\"2024-03-20T12:00:00\"", "\"2024-02-30T12:00:00\""),
              "orbit.epoch", "\"2024-02-30", "YYYY-MM-DDThh:mm:ss");
  expectError(test::replaced(g, "epoch = \"2024-03-20T12:00:00\"", "epoch_julian_date = 2.0e6"),
              "orbit.epoch_julian_date", "2.0e6", "1900-2100");
  expectError(test::replaced(g, "epoch = \"2024-03-20T12:00:00\"", ""), "orbit", "[orbit]",
              "missing: epoch");
  expectError(test::replaced(g, "inclination_deg = 51.6", "inclination_deg = 63.4349"), "orbit",
              "[orbit]", "critical");
  expectError(test::replaced(g, "j5 = 0.0", "j6 = 0.0"), "orbit.earth.j6", "j6", "unknown key");
  expectError(test::replaced(g, "mode = \"lvlh\"", "mode = \"sun\""), "attitude_reference.mode",
              "\"sun\"", "expected \"inertial\" or \"lvlh\"");
  expectError(test::replaced(kJets, "[[control.reaction_jets]]",
                             "[attitude_reference]\nmode = \"lvlh\"\n\n[[control.reaction_jets]]"),
              "attitude_reference.mode", "\"lvlh\"", "needs an [orbit]");
  expectError(test::replaced(kJets, "[[control.reaction_jets]]",
                             "[attitude_reference]\nquaternion = [1.0, 0.0, 0.5, 0.0]\n\n"
                             "[[control.reaction_jets]]"),
              "attitude_reference.quaternion", "[1.0, 0.0, 0.5", "not a unit quaternion");
}

TEST_F(ControlScenarioTest, BadJetsAndCmg) {
  const std::string& g = kJets;
  expectError(test::replaced(g, "hysteresis_deg = 0.1", "hysteresis_deg = 0.1\ncolour = 1"),
              "control.reaction_jets[1].channel[1].colour", "colour", "unknown key");
  expectError(test::replaced(g, "axis = \"z\"\nk1", "axis = \"w\"\nk1"),
              "control.reaction_jets[1].channel[1].axis", "\"w\"",
              "expected \"x\", \"y\" or \"z\"");
  expectError(test::replaced(g, "deadband_deg = 0.5", "deadband_deg = 0.5\ndeadband = 0.01"),
              "control.reaction_jets[1].channel[1].deadband_deg", "0.5\ndeadband =", "not both");
  expectError(test::replaced(g, "hysteresis_deg = 0.1", "hysteresis_deg = 0.6"),
              "control.reaction_jets[1].channel[1].hysteresis_deg", "0.6", "[0, deadband]");
  expectError(test::replaced(g, "k1 = 2.0", "k1 = -2.0"), "control.reaction_jets[1].channel[1].k1",
              "-2.0", "must be > 0");
  expectError(test::replaced(g, "sign = 1", "sign = 2"), "control.reaction_jets[1].jet[1].sign",
              "2\n\n[[control.reaction_jets.jet]]", "+1");
  expectError(test::replaced(test::replaced(g, "sign = -1", "sign = 1"), "sign = -1", "sign = 1"),
              "control.reaction_jets[1].jet", "[[control.reaction_jets]]", "each sign");
  expectError(test::replaced(g, "thrust = 200.0\naxis = \"z\"", "thrust = 200.0\naxis = \"y\""),
              "control.reaction_jets[1].jet[1].axis", "\"y\"", "no channel controls axis y");
  expectError(test::replaced(g, "name = \"rcs\"", "name = \"events\""),
              "control.reaction_jets[1].name", "\"events\"", "reserved");
  expectError(g + "\n[[control.cmg]]\nname = \"rcs\" # again\n", "control.cmg[1].name",
              "\"rcs\" # again", "duplicate control system name 'rcs'");
  expectError(g + "\n[[control.cmg]]\nname = \"cmg\"\ndamping_ratio = 0.55\n",
              "control.cmg[1].damping_ratio", "0.55", "cmg_loop = true");
  expectError(g + "\n[[control.cmg]]\nname = \"cmg\"\n", "control.cmg[1].channel",
              "[[control.cmg]]", "one per controlled axis");
  expectError(test::replaced(g, "name = \"rcs\"", "name = \"rcs\"\nsensor_grid = 4"),
              "control.reaction_jets[1].sensor_grid", "4\n\n[[", "rigid and has no grids", true);
  expectError(test::replaced(g, "point = [15.0, 0.0, 0.0]", "grid = 5"),
              "control.reaction_jets[1].jet[1].grid", "5\ndirection", "rigid and has no grids",
              true);
  expectError("[spin]\nrate = 1.0\naxis = [0.0, 0.0, 1.0]\n" + g, "control",
              "[[control.reaction_jets]]", "wobble");
}

TEST_F(ControlScenarioTest, BadTrackersAndDrives) {
  const std::string& g = kEvery;
  const auto orbit = g.find("[orbit]"), jets = g.find("[[control.reaction_jets]]");
  expectError(g.substr(0, orbit) + g.substr(jets), "control.sun_tracker[1]",
              "[[control.sun_tracker]]", "needs an [orbit]");
  expectError(test::replaced(g, "[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]", "[[1.0, 0.0, 0.0]]"),
              "control.sun_tracker[1].appendage", "\"wing\"\narray", "1 hinge axes");
  expectError(test::replaced(g, "array_normal = [0.0, 0.0, 2.0]", "array_normal = [0.0, 2.0, 0.0]"),
              "control.sun_tracker[1]", "[[control.sun_tracker]]", "", true);
  expectError(test::replaced(g, "appendage = \"wing\"\ntype", "appendage = \"arm\"\ntype"),
              "control.array_drive[1].appendage", "\"arm\"", "no appendage named 'arm'");
  expectError(test::replaced(g, "axis = 2", "axis = 3"), "control.array_drive[2].axis", "3\ntype",
              "hinge axis 3");
  expectError(test::replaced(g, "command_deg = 3.0", "command_deg = 3.0\ncommand = \"step:1\""),
              "control.array_drive[2]", "[[control.array_drive]]\nname = \"seasonal\"",
              "give one command");
  expectError(test::replaced(g, "command_deg = 3.0", "command = \"ramp:1\""),
              "control.array_drive[2].command", "\"ramp:1\"", "ramp");
  expectError(test::replaced(g, "sun_tracker = \"tracker\"", "sun_tracker = \"sun\""),
              "control.array_drive[1].sun_tracker", "\"sun\"", "no [[control.sun_tracker]]");
  expectError(test::replaced(g, "sun_tracker = \"tracker\"",
                             "sun_tracker = \"tracker\"\n"
                             "tracker_axis = 3"),
              "control.array_drive[1].tracker_axis", "3\nA =", "1 or 2");
  expectError(test::replaced(g, "type = \"continuous\"", "type = \"stepper\""),
              "control.array_drive[1].type", "\"stepper\"", "\"continuous\" or \"on_off\"");
  expectError(
      test::replaced(g, "theta_eps_deg = 1.0", "theta_eps_deg = 1.0\nsample_period = 0.125"),
      "control.array_drive[2].sample_period", "0.125", "friction is physics");
  expectError(test::replaced(g, "torque_limit = 500.0", "torque_limit = 500.0\nK_M = 1.25"),
              "control.array_drive[1].K_M", "1.25", "type = \"on_off\"");
  expectError(test::replaced(g, "K_F = 50.0", "K_F = -50.0"), "control.array_drive[2].K_F", "-50.0",
              "must be >= 0");
}
