// Runs with control systems stopped and resumed (issue 16, "no lost work"): a run stopped after an
// output as SIGINT stops it (its checkpoint then holds the loop's discrete state, Checkpoint::
// control) and continued by `flexdyn simulate --resume` equals the uninterrupted run, bit for bit
// with Newmark and generalized-alpha and within the tolerances with CVODE, for
//   jets:    reaction jets on two axes switching by events (hysteresis, a minimum on-time), a
//            flexible wing; stopped while they fire and while they coast;
//   drive:   an on-off drive with Coulomb friction turning a flexible wing, stopped while it
//            slips with the motor on, slips with it off and sticks;
//   sampled: sampled jets, a sampled CMG with its own loop, a sampled continuous drive at its
//            torque limit commanded by a sun tracker, an on-off drive, LVLH on an orbit.
// A checkpoint whose discrete state does not fit the scenario is refused naming the file.
#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"
#include "solve/SimulationResults.hpp"
#include "solve/SimulationSetup.hpp"
#include "synth/ModalDatabase.hpp"

#include "ControlScenarios.hpp"
#include "CoupledModels.hpp"
#include "ScenarioErrors.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace flexdyn;
using test::jet;

namespace {

/// The station and the wing of test::kEvery, the wing fixed (a hinge line follows).
const std::string kHead = test::kEvery.substr(0, test::kEvery.find("hinge_axes"));

/// [simulation] with the integrator line INTEGRATOR (replaced per run).
std::string simulation(double duration, double output) {
  return "\n[simulation]\nduration = " + std::to_string(duration) +
         "\noutput_interval = " + std::to_string(output) +
         "\nINTEGRATOR\nrtol = 1e-10\natol = 1e-12\n";
}

/// Jets about z (couples of 6000 ft lbf) and x, the station turning through the deadbands.
const std::string kJets = kHead + simulation(3.0, 0.02) + R"(
[initial]
attitude = [0.99996192306417, 0.0, 0.0, 0.00872653549837] # 1 deg about z
rate = [0.004, 0.0, -0.01]

[[control.reaction_jets]]
name = "rcs"

[[control.reaction_jets.channel]]
axis = "z"
k1 = 2.0
k2 = 0.5
deadband_deg = 0.5
hysteresis_deg = 0.3

[[control.reaction_jets.channel]]
axis = "x"
k1 = 1.0
k2 = 1.0
deadband_deg = 0.1
minimum_on_time = 0.15
)" + jet("[15.0, 0.0, 0.0]", "[0.0, 1.0, 0.0]", "200.0", "z", 1) +
                          jet("[-15.0, 0.0, 0.0]", "[0.0, -1.0, 0.0]", "200.0", "z", 1) +
                          jet("[15.0, 0.0, 0.0]", "[0.0, -1.0, 0.0]", "200.0", "z", -1) +
                          jet("[-15.0, 0.0, 0.0]", "[0.0, 1.0, 0.0]", "200.0", "z", -1) +
                          jet("[0.0, 15.0, 0.0]", "[0.0, 0.0, 1.0]", "300.0", "x", 1) +
                          jet("[0.0, 15.0, 0.0]", "[0.0, 0.0, -1.0]", "300.0", "x", -1);

/// An on-off drive with friction turning the wing back from 12 deg.
const std::string kDrive = kHead + "hinge_axes = [[0.0, 1.0, 0.0]]\n" + simulation(4.0, 0.02) +
                           R"(
[initial.wing]
hinge_angles_deg = [12.0]

[[control.array_drive]]
name = "drive"
appendage = "wing"
type = "on_off"
command_deg = 0.0
K_M = 200.0
K_F = 120.0
theta_eps_deg = 2.0
)";

/// test::kEvery with its CMG and continuous drive sampled too: every sampled kind of block, a
/// tracker and the guidance.
std::string sampled() {
  std::string text = test::replaced(test::kEvery, "duration = 1.0", "duration = 1.5");
  text = test::replaced(text, "output_interval = 0.1\n",
                        "output_interval = 0.05\nINTEGRATOR\nrtol = 1e-10\natol = 1e-12\n");
  text = test::replaced(text, "initial_momentum = [0.0, 10.0, 0.0]\n",
                        "initial_momentum = [0.0, 10.0, 0.0]\nsample_period = 0.05\n");
  return test::replaced(text, "sun_tracker = \"tracker\"\n",
                        "sun_tracker = \"tracker\"\nsample_period = 0.1\n");
}

const char* kNewmark = "integrator = \"newmark\"\nstep = 2e-3";
const char* kAlpha = "integrator = \"generalized-alpha\"\nstep = 2e-3\nrho_infinity = 0.8";
const char* kAdams = "integrator = \"adams\"";
const char* kBdf = "integrator = \"bdf\"";

class ControlCheckpoint : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = test::emptyDirectory("flexdyn-control-checkpoint");
    const auto wing = test::beamComponent("wing", test::beamSpec(true, 0.5, 6.0, 8.0, 1.5), 3);
    synth::ModalDatabase::create(dir_ / "wing.h5", {"ft", "slug", "s", "lbf"})
        .writeComponent(*wing);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string with(const std::string& text, const char* integrator) {
    return test::replaced(text, "INTEGRATOR", integrator);
  }

  /// `text` run in-process and streamed to `out` as `flexdyn simulate` does. With tStop, stopped
  /// after its output at tStop as SIGINT stops it (status interrupted, a checkpoint there),
  /// `edit` changing the checkpoint before it is written; returns the checkpoint.
  static solve::Checkpoint run(const std::string& text, const fs::path& out, double tStop = -1,
                               const std::function<void(solve::Checkpoint&)>& edit = nullptr) {
    const solve::Scenario s = solve::parseScenario(text, dir_ / "case.toml");
    solve::SimulationSetup setup = solve::buildSimulation(s);
    fs::remove(out);
    solve::SimulationResultsFile file(out, s, setup, {"test", "test"});
    volatile std::sig_atomic_t stop = 0;
    solve::Checkpoint kept;
    setup.options.interrupt = &stop;
    setup.options.output = [&](double t, const Eigen::VectorXd& y, const solve::Snapshot& sn) {
      if (tStop >= 0 && t >= tStop * (1 - 1e-12)) stop = SIGINT;
      return file.append(t, y, sn);
    };
    setup.options.checkpoint = [&](const solve::Checkpoint& c) {
      kept = c;
      if (edit) edit(kept);
      file.checkpoint(kept);
    };
    const solve::SimulationResult r = solve::simulate(setup);
    EXPECT_EQ(r.status,
              tStop >= 0 ? solve::SimulationStatus::Interrupted : solve::SimulationStatus::Success)
        << r.message;
    file.finish(r);
    return kept;
  }

  /// Column 0 of the one-column dataset `path`.
  static std::vector<double> column(const solve::ResultsReader& r, const std::string& path) {
    const solve::ResultsSeries s = r.read(path);
    EXPECT_EQ(s.dims.size(), 2u) << path;
    std::vector<double> v;
    for (std::size_t k = 0; k < s.dims[0]; ++k) v.push_back(s.values[k * s.dims[1]]);
    return v;
  }

  /// The first output time after `after` at which `which` holds for the signal `path`.
  static double firstWhere(const solve::ResultsReader& r, const std::string& path,
                           const std::function<bool(double)>& which, double after) {
    const std::vector<double> v = column(r, path);
    for (std::size_t k = 1; k + 2 < v.size(); ++k)
      if (r.time()[k] > after && which(v[k])) return r.time()[k];
    ADD_FAILURE() << path << ": no output after t = " << after << " as asked";
    return r.time()[r.time().size() / 2];
  }

  /// The results' datasets (not an interrupted run's checkpoint).
  static std::vector<std::string> series(const solve::ResultsReader& r) {
    std::vector<std::string> paths = r.datasets();
    std::erase_if(paths, [](const std::string& p) { return p.rfind("/checkpoint/", 0) == 0; });
    return paths;
  }

  /// max |a - b| over max |a|, a signal zero to round-off (peak below 1e-9) taken as 1e-9.
  static double relativeDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double peak = 1e-9, diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      peak = std::max(peak, std::abs(a[i]));
      diff = std::max(diff, std::abs(a[i] - b[i]));
    }
    return diff / peak;
  }

  /// `text` stopped at each of `stops` and resumed by `flexdyn simulate --resume`, against the
  /// uninterrupted run: every dataset bit for bit (bound < 0), or each history but the events and
  /// invariants within bound times its peak over the run.
  static void expectResumedEqualWhole(const std::string& text, const std::vector<double>& stops,
                                      double bound) {
    run(text, dir_ / "whole.h5");
    const solve::ResultsReader whole(dir_ / "whole.h5");
    const std::vector<std::string> paths = series(whole);
    EXPECT_GT(paths.size(), 20u);
    for (const double tStop : stops) {
      const solve::Checkpoint c = run(text, dir_ / "cut.h5", tStop);
      EXPECT_FALSE(c.control.empty());
      EXPECT_EQ(solve::readCheckpoint(dir_ / "cut.h5").control, c.control);
      const auto r = test::runFlexdyn("simulate --resume cut.h5 -q", dir_);
      ASSERT_EQ(r.status, 0) << "stopped at t = " << tStop << "\n" << r.err;
      const solve::ResultsReader resumed(dir_ / "cut.h5");
      EXPECT_EQ(resumed.status(), "complete");
      ASSERT_EQ(series(resumed), paths) << "stopped at t = " << tStop;
      for (const std::string& p : paths) {
        // CVODE: a restart may find a grazing crossing anew, and the momenta a drive conserves
        // are zero to the integrator's error (no peak to scale by).
        if (bound >= 0 && (p == "/control/events" || p.rfind("/invariants/", 0) == 0)) continue;
        const auto a = whole.read(p), b = resumed.read(p);
        ASSERT_EQ(a.dims, b.dims) << p << ", stopped at t = " << tStop;
        if (bound < 0) {
          EXPECT_EQ(a.values, b.values) << p << ", stopped at t = " << tStop;
          continue;
        }
        EXPECT_LE(relativeDifference(a.values, b.values), bound)
            << p << ", stopped at t = " << tStop;
      }
    }
    test::expectNoTemporaries(dir_);
  }

  /// Stop times of the jets' run: x and z firing, both coasting, z firing again.
  static std::vector<double> jetStops() {
    run(with(kJets, kNewmark), dir_ / "probe.h5");
    const solve::ResultsReader r(dir_ / "probe.h5");
    const auto on = [](double s) { return s != 0; };
    const auto off = [](double s) { return s == 0; };
    const double z1 = firstWhere(r, "/control/rcs/firing_z", on, 0);
    const double x1 = firstWhere(r, "/control/rcs/firing_x", on, 0);
    const double coast = firstWhere(r, "/control/rcs/firing_z", off, z1);
    const double z2 = firstWhere(r, "/control/rcs/firing_z", on, coast);
    return {x1, z1, coast, z2};
  }

  /// Stop times of the drive's run: slipping with the motor on, stuck, slipping with it off.
  static std::vector<double> driveStops() {
    run(with(kDrive, kNewmark), dir_ / "probe.h5");
    const solve::ResultsReader r(dir_ / "probe.h5");
    const std::vector<double> locked = column(r, "/control/drive/locked"),
                              motor = column(r, "/control/drive/motor_torque");
    std::vector<double> stops;
    for (const auto& [stuck, on] : {std::pair{false, true}, {true, true}, {false, false}})
      for (std::size_t k = 1; k + 2 < locked.size(); ++k)
        if ((locked[k] > 0.5) == stuck && (motor[k] != 0) == on) {
          stops.push_back(r.time()[k]);
          break;
        }
    EXPECT_EQ(stops.size(), 3u);
    return stops;
  }

  static fs::path dir_;
};

fs::path ControlCheckpoint::dir_;

TEST_F(ControlCheckpoint, JetsResumedWhileFiringAndCoastingAreBitForBitWithNewmark) {
  expectResumedEqualWhole(with(kJets, kNewmark), jetStops(), -1);
}

TEST_F(ControlCheckpoint, DriveResumedWhileSlippingAndStuckIsBitForBitWithNewmark) {
  expectResumedEqualWhole(with(kDrive, kNewmark), driveStops(), -1);
}

TEST_F(ControlCheckpoint, SampledBlocksResumedBetweenAndAtSamplesAreBitForBitWithNewmark) {
  // 0.3: between the samples of all three; 0.5: a sample of each; 1.05: the CMG's alone.
  expectResumedEqualWhole(with(sampled(), kNewmark), {0.3, 0.5, 1.05}, -1);
}

TEST_F(ControlCheckpoint, GeneralizedAlphaIsBitForBitToo) {
  expectResumedEqualWhole(with(kJets, kAlpha), {jetStops()[1]}, -1);
  expectResumedEqualWhole(with(kDrive, kAlpha), {driveStops()[1]}, -1);
  expectResumedEqualWhole(with(sampled(), kAlpha), {0.5}, -1);
}

TEST_F(ControlCheckpoint, CvodeRunsResumedAgreeWithinTheTolerances) {
  // CVODE restarts at the checkpoint with a new multistep history: about what a tenfold looser
  // rtol does to these runs (1e-9 against 1e-10 moves a history by at most 7.1e-8 of its peak
  // with the jets, 2.4e-6 with the drive, 3.2e-6 sampled: measured), bounded at three times that.
  const double bound = 1e-5;
  expectResumedEqualWhole(with(kJets, kAdams), jetStops(), bound);
  expectResumedEqualWhole(with(kDrive, kBdf), driveStops(), bound);
  expectResumedEqualWhole(with(sampled(), kAdams), {0.3, 0.5}, bound);
}

TEST_F(ControlCheckpoint, ACheckpointThatDoesNotFitTheScenarioIsRefused) {
  const std::string text = with(sampled(), kNewmark);
  run(text, dir_ / "short.h5", 0.3, [](solve::Checkpoint& c) { c.control.pop_back(); });
  const std::string before = test::slurp(dir_ / "short.h5");
  const auto r = test::runFlexdyn("simulate --resume short.h5 -q", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("short.h5: /checkpoint/control holds"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a checkpoint of this scenario"), std::string::npos) << r.err;
  EXPECT_EQ(test::slurp(dir_ / "short.h5"), before);

  // Through the library: the size, and a mode the block cannot be in (firing 2), by name.
  solve::Checkpoint c = run(text, dir_ / "cut.h5", 0.3);
  solve::SimulationSetup setup =
      solve::buildSimulation(solve::parseScenario(text, dir_ / "a.toml"));
  c.control.push_back(0.0);
  setup.options.resume = c;
  EXPECT_THROW(
      {
        try {
          solve::simulate(setup);
        } catch (const solve::ControlLoopError& e) {
          EXPECT_NE(std::string(e.what()).find("the saved discrete state has"), std::string::npos)
              << e.what();
          throw;
        }
      },
      solve::ControlLoopError);
  c.control.pop_back();
  c.control[0] = 2.0; // the sampled jets' channel x firing
  setup.options.resume = c;
  try {
    solve::simulate(setup);
    ADD_FAILURE() << "a saved firing of 2 was taken";
  } catch (const solve::ControlLoopError& e) {
    EXPECT_NE(std::string(e.what()).find("control system rcs: saved jet channel firing = 2"),
              std::string::npos)
        << e.what();
  }
  // A run without control systems refuses a checkpoint with some.
  solve::SimulationSetup plain = solve::buildSimulation(
      solve::parseScenario(kHead + with(simulation(0.5, 0.05), kNewmark), dir_ / "b.toml"));
  solve::Checkpoint p = run(kHead + with(simulation(0.5, 0.05), kNewmark), dir_ / "p.h5", 0.2);
  EXPECT_TRUE(p.control.empty());
  p.control = {1.0};
  plain.options.resume = p;
  EXPECT_THROW(solve::simulate(plain), std::invalid_argument);
}

} // namespace
