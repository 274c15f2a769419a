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

} // namespace
