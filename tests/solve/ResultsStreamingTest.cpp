// The results file streamed as a run goes (solve/SimulationResults.hpp, SimulationResultsFile):
// over several flushes and chunk boundaries its datasets hold, bit for bit, the series of the
// same run held in memory (simulationSeries, the reference); before the end the file is
// "running" and refused by readers; an output with a non-finite value is refused by name and not
// kept; the run's SimulationOptions::output sink leaves SimulationResult's history empty.
#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"
#include "solve/Simulation.hpp"
#include "solve/SimulationResults.hpp"
#include "solve/SimulationSetup.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <limits>

using namespace flexdyn;
namespace fs = std::filesystem;

namespace {

class ResultsStreaming : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = test::emptyDirectory("flexdyn-streaming");
    const fs::path src(FLEXDYN_SOURCE_DIR);
    const auto r =
        test::runFlexdyn("modes " + (src / "data/decks/table1_table3_cantilever.bdf").string() +
                             " --out table1_table3_cantilever.h5 --component "
                             "cantilever --nmodes 10 --interface 1 -q",
                         dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    text_ = test::slurp(src / "data/scenarios/table3_simulate.toml");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path dir_;
  static std::string text_;
};

fs::path ResultsStreaming::dir_;
std::string ResultsStreaming::text_;

TEST_F(ResultsStreaming, StreamedFileEqualsTheSeriesHeldInMemory) {
  const solve::Scenario s = solve::parseScenario(text_, dir_ / "t3.toml");
  solve::SimulationSetup setup = solve::buildSimulation(s);
  setup.options.outputInterval = 0.002; // 1001 outputs: 3 flushes of 256 and the rest
  const solve::SimulationResult held = solve::simulate(setup);
  ASSERT_EQ(held.status, solve::SimulationStatus::Success) << held.message;
  const std::vector<solve::SeriesTable> reference = solve::simulationSeries(setup, held);

  const fs::path file = dir_ / "streamed.h5";
  solve::SimulationResult streamed;
  {
    solve::SimulationResultsFile out(file, s, setup, {"test", "test"});
    setup.options.output = [&](double t, const Eigen::VectorXd& y, const solve::Snapshot& snap) {
      return out.append(t, y, snap);
    };
    streamed = solve::simulate(setup);
    ASSERT_EQ(streamed.status, solve::SimulationStatus::Success) << streamed.message;
    EXPECT_TRUE(streamed.time.empty());
    EXPECT_TRUE(streamed.snapshots.empty());
    EXPECT_EQ(streamed.outputs, static_cast<long>(held.time.size()));
    EXPECT_EQ(out.rows(), held.time.size());
    out.finish(streamed);
  }
  const solve::ResultsReader r(file);
  EXPECT_EQ(r.status(), "complete");
  EXPECT_EQ(r.time(), held.time);
  for (const solve::SeriesTable& t : reference) {
    const solve::ResultsSeries got = r.read(t.path);
    ASSERT_EQ(got.dims.size(), 2u) << t.path;
    ASSERT_EQ(got.dims[0], static_cast<std::uint64_t>(t.values.rows())) << t.path;
    ASSERT_EQ(got.dims[1], static_cast<std::uint64_t>(t.values.cols())) << t.path;
    EXPECT_EQ(got.columns, t.columns) << t.path;
    EXPECT_EQ(got.units, t.units) << t.path;
    for (Eigen::Index k = 0; k < t.values.rows(); ++k)
      for (Eigen::Index c = 0; c < t.values.cols(); ++c)
        ASSERT_EQ(got.values[static_cast<std::size_t>(k * t.values.cols() + c)], t.values(k, c))
            << t.path << " row " << k;
  }
}

TEST_F(ResultsStreaming, ARunningFileIsRefusedAndANonFiniteOutputIsNamedAndNotKept) {
  const solve::Scenario s = solve::parseScenario(text_, dir_ / "t3.toml");
  solve::SimulationSetup setup = solve::buildSimulation(s);
  setup.options.duration = 0.05;
  const solve::SimulationResult held = solve::simulate(setup);
  ASSERT_EQ(held.status, solve::SimulationStatus::Success) << held.message;
  const fs::path file = dir_ / "partial.h5";
  solve::SimulationResultsFile out(file, s, setup, {"test", "test"});
  ASSERT_EQ(out.append(held.time[0], held.states[0], held.snapshots[0]), "");
  // Another process sees the file "running" (HDF5's lock off: with it on, the open fails).
  const test::RunResult early =
      test::runCommand("HDF5_USE_FILE_LOCKING=FALSE " FLEXDYN_BINARY " peaks partial.h5", dir_);
  EXPECT_EQ(early.status, 1);
  EXPECT_NE(early.err.find("partial.h5: is incomplete"), std::string::npos) << early.err;
  EXPECT_NE(test::runFlexdyn("peaks partial.h5", dir_).status, 0);
  solve::Snapshot bad = held.snapshots[1];
  bad.modalAcceleration[0].force.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(out.append(held.time[1], held.states[1], bad),
            "/loads/beam/modal_acceleration/force (y) is not finite");
  EXPECT_EQ(out.rows(), 1u);
  solve::SimulationResult failed;
  failed.status = solve::SimulationStatus::NonFinite;
  failed.message = "simulation failed at t = 0.0005: test";
  failed.failureTime = held.time[1];
  out.finish(failed);
  const solve::ResultsReader r(file);
  EXPECT_EQ(r.status(), "failed");
  EXPECT_EQ(r.time().size(), 1u);
  EXPECT_EQ(r.read("/loads/beam/modal_acceleration/force").dims[0], 1u);
  EXPECT_NE(r.incompleteWarning().find("simulation failed at t = 0.0005: test"), std::string::npos);
}

// Resuming a complete file from an earlier checkpoint (Newmark, deterministic): the series are
// cut to the checkpoint's output and continued, and the file equals the uninterrupted one.
TEST_F(ResultsStreaming, ResumingFromAnEarlierCheckpointCutsAndContinuesBitForBit) {
  std::string text = text_;
  const std::string adams = "integrator = \"adams\"";
  text.replace(text.find(adams), adams.size(), "integrator = \"newmark\"\nstep = 1e-4");
  const solve::Scenario s = solve::parseScenario(text, dir_ / "t3.toml");
  solve::SimulationSetup setup = solve::buildSimulation(s);
  const fs::path whole = dir_ / "whole.h5", cut = dir_ / "cut.h5";
  std::vector<solve::Checkpoint> kept;
  {
    solve::SimulationResultsFile out(whole, s, setup, {"test", "test"});
    setup.options.output = [&](double t, const Eigen::VectorXd& y, const solve::Snapshot& sn) {
      return out.append(t, y, sn);
    };
    setup.options.checkpointInterval = 0.5;
    setup.options.checkpoint = [&](const solve::Checkpoint& c) {
      out.checkpoint(c);
      kept.push_back(c);
    };
    const solve::SimulationResult r = solve::simulate(setup);
    ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
    out.finish(r);
  }
  ASSERT_EQ(kept.size(), 4u); // t = 0.5, 1, 1.5, 2
  EXPECT_NEAR(kept[1].time, 1.0, 1e-12);
  fs::copy_file(whole, cut, fs::copy_options::overwrite_existing);
  {
    solve::SimulationResultsFile out(cut, setup, kept[1]);
    EXPECT_EQ(out.rows(), static_cast<std::size_t>(kept[1].output) + 1);
    setup.options.output = [&](double t, const Eigen::VectorXd& y, const solve::Snapshot& sn) {
      return out.append(t, y, sn);
    };
    setup.options.checkpoint = nullptr;
    setup.options.resume = kept[1];
    const solve::SimulationResult r = solve::simulate(setup);
    ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
    out.finish(r);
  }
  const solve::ResultsReader a(whole), b(cut);
  EXPECT_EQ(b.status(), "complete");
  EXPECT_FALSE(b.hasDataset("/checkpoint/state")); // a complete run keeps none
  ASSERT_EQ(a.datasets(), b.datasets());
  for (const std::string& p : a.datasets()) EXPECT_EQ(a.read(p).values, b.read(p).values) << p;
}

} // namespace
