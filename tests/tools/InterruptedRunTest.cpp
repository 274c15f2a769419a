// `flexdyn simulate` stopped by a signal (issue 16, "no lost work"): SIGINT and SIGTERM leave a
// valid results file marked status = "interrupted" holding every output up to the stop, bit for
// bit the rows of an uninterrupted run (fixed-step Newmark is deterministic, and its steps fill
// each print interval independently of the duration); kill -9 leaves the previous file as it
// was, and the temporary the killed run was streaming to is refused as incomplete; and
// `simulate --resume` continues an interrupted run from its checkpoint: 20 runs stopped at
// random times, each resumed, equal the uninterrupted run bit for bit (Newmark), and within the
// tolerances by CVODE; a resume whose input files changed since the run began is refused.
#include "solve/ResultsReader.hpp"
#include "tests/tools/RunFlexdyn.hpp"
#include "tests/tools/SignalRun.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

using flexdyn::solve::ResultsReader;
using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;

class InterruptedRun : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-interrupt");
    const fs::path src(FLEXDYN_SOURCE_DIR);
    const auto r =
        runFlexdyn("modes " + (src / "data/decks/table1_table3_cantilever.bdf").string() +
                       " --out table1_table3_cantilever.h5 --component cantilever "
                       "--nmodes 10 --interface 1 --normalize grid:41,2 -q",
                   dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    // The Table 3 scenario by Newmark, long enough (5 10^6 steps, seconds) to be stopped.
    std::string text = slurp(src / "data/scenarios/table3_simulate.toml");
    text = std::regex_replace(text, std::regex("integrator = \"adams\""),
                              "integrator = \"newmark\"\nstep = 2e-5");
    text = std::regex_replace(text, std::regex("summary_interval = 1.0"), "");
    std::ofstream(dir_ / "long.toml")
        << std::regex_replace(text, std::regex("duration = 2.0"), "duration = 100.0");
    base_ = text;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// Starts `flexdyn simulate SCENARIO --out OUT`, waits until it streams to its temporary (it
  /// is integrating), sends `signal` after `delay` and returns the wait status (or the exit
  /// status of a run that ended first).
  static int signalAfter(const std::string& scenario, const std::string& out, int signal,
                         std::chrono::microseconds delay) {
    return flexdyn::test::signalAfterStreaming(
        dir_, {"simulate", scenario, "--out", out, "--checkpoint-interval", "0.5"}, out, signal,
        delay);
  }

  /// Stops `scenario` at random times until 20 runs were interrupted, resumes each, and checks
  /// the resumed file against `whole` with `expectSame`.
  template <class Compare>
  static void interruptAndResume(const std::string& scenario, const std::string& whole,
                                 Compare&& expectSame) {
    const ResultsReader reference(dir_ / whole);
    const int interrupted = flexdyn::test::interruptAtRandom(
        dir_ / "cut.h5", 20, std::chrono::microseconds(400000), 16,
        [&](std::chrono::microseconds delay) {
          return signalAfter(scenario, "cut.h5", SIGINT, delay);
        },
        [&](double tStop) {
          const auto r = runFlexdyn("simulate --resume cut.h5 -q", dir_);
          ASSERT_EQ(r.status, 0) << "stopped at t = " << tStop << "\n" << r.err;
          const ResultsReader resumed(dir_ / "cut.h5");
          EXPECT_EQ(resumed.status(), "complete");
          expectSame(reference, resumed, tStop);
        });
    EXPECT_EQ(interrupted, 20);
    flexdyn::test::expectNoTemporaries(dir_);
  }

  /// Starts `flexdyn simulate long.toml --out OUT` (seconds of work), sends `signal` 0.3 s after
  /// it starts streaming, and returns the raw wait status.
  static int runAndSignal(const std::string& out, int signal) {
    return signalAfter("long.toml", out, signal, std::chrono::milliseconds(300));
  }

  static fs::path dir_;
  static std::string base_; // the scenario without its duration
};

fs::path InterruptedRun::dir_;
std::string InterruptedRun::base_;

TEST_F(InterruptedRun, SigintKeepsEveryOutputUpToTheStopBitForBit) {
  ASSERT_NO_FATAL_FAILURE(
      flexdyn::test::expectInterrupted(runAndSignal("int.h5", SIGINT), SIGINT, dir_, "int.h5",
                                       "simulation interrupted at t = ", 100.0));
  const ResultsReader cut(dir_ / "int.h5");
  const double tStop = cut.time().back();

  // The uninterrupted run to the same time: the same rows, bit for bit.
  char duration[64];
  std::snprintf(duration, sizeof duration, "duration = %.17g", tStop);
  std::ofstream(dir_ / "short.toml")
      << std::regex_replace(base_, std::regex("duration = 2.0"), duration);
  const auto r = runFlexdyn("simulate short.toml --out short.h5 -q", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const ResultsReader whole(dir_ / "short.h5");
  EXPECT_EQ(whole.status(), "complete");
  EXPECT_GT(flexdyn::test::expectSameSeries(cut, whole), 10u);
}

TEST_F(InterruptedRun, SigtermAlsoLeavesAValidInterruptedFile) {
  const int status = runAndSignal("term.h5", SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const ResultsReader cut(dir_ / "term.h5");
  EXPECT_EQ(cut.status(), "interrupted");
  EXPECT_EQ(cut.read("/loads/beam/modal_acceleration/force").dims[0], cut.time().size());
  const auto peaks = runFlexdyn("peaks term.h5", dir_);
  EXPECT_EQ(peaks.status, 0) << peaks.err;
  EXPECT_NE(peaks.err.find("warning: term.h5: status interrupted"), std::string::npos) << peaks.err;
}

TEST_F(InterruptedRun, KillNineLeavesThePreviousFileAndAnIncompleteTemporary) {
  std::ofstream(dir_ / "prev.toml")
      << std::regex_replace(base_, std::regex("duration = 2.0"), "duration = 0.1");
  ASSERT_EQ(runFlexdyn("simulate prev.toml --out kill.h5 -q", dir_).status, 0);
  const std::string before = slurp(dir_ / "kill.h5");

  flexdyn::test::expectKilledRunLeftThePreviousFile(runAndSignal("kill.h5", SIGKILL), dir_,
                                                    "kill.h5", before);
}

TEST_F(InterruptedRun, TwentyRunsStoppedAtRandomAndResumedEqualTheUninterruptedRun) {
  std::ofstream(dir_ / "resume.toml")
      << std::regex_replace(base_, std::regex("duration = 2.0"), "duration = 4.0");
  ASSERT_EQ(runFlexdyn("simulate resume.toml --out whole.h5 -q", dir_).status, 0);
  interruptAndResume("resume.toml", "whole.h5",
                     [](const ResultsReader& whole, const ResultsReader& resumed, double) {
                       EXPECT_GT(flexdyn::test::expectSameSeries(whole, resumed), 10u);
                     });
}

TEST_F(InterruptedRun, CvodeRunsStoppedAndResumedAgreeWithinTheTolerances) {
  // CVODE restarts at the checkpoint with a new multistep history: the same to its tolerances.
  std::string adams = std::regex_replace(base_, std::regex("integrator = \"newmark\"\nstep = 2e-5"),
                                         "integrator = \"adams\"");
  std::ofstream(dir_ / "adams.toml")
      << std::regex_replace(adams, std::regex("duration = 2.0"), "duration = 10.0");
  ASSERT_EQ(runFlexdyn("simulate adams.toml --out adams_whole.h5 -q", dir_).status, 0);
  interruptAndResume("adams.toml", "adams_whole.h5",
                     [](const ResultsReader& whole, const ResultsReader& resumed, double tStop) {
                       EXPECT_EQ(whole.time(), resumed.time());
                       for (const char* p :
                            {"/states/beam/modes", "/loads/beam/modal_displacement/force",
                             "/loads/beam/modal_acceleration/force"}) {
                         const auto a = whole.read(p), b = resumed.read(p);
                         ASSERT_EQ(a.values.size(), b.values.size()) << p;
                         double peak = 0, diff = 0;
                         for (std::size_t i = 0; i < a.values.size(); ++i) {
                           peak = std::max(peak, std::abs(a.values[i]));
                           diff = std::max(diff, std::abs(a.values[i] - b.values[i]));
                         }
                         // A restart's new history: about what a tenfold looser rtol does to this
                         // run (1e-9
                         // against 1e-10: 7.6e-7 of the peak load, measured), bounded at ten times
                         // that.
                         EXPECT_LT(diff, 1e-5 * peak) << p << ", stopped at t = " << tStop;
                       }
                     });
}

TEST_F(InterruptedRun, ResumeRefusesARunWhoseInputFilesChanged) {
  // A run stopped, then its database made again with other modes (mass-normalised): resuming
  // would continue the old modes' state with the new ones. Refused, naming the file.
  fs::copy_file(dir_ / "table1_table3_cantilever.h5", dir_ / "own.h5",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir_ / "own.toml") << std::regex_replace(
      slurp(dir_ / "long.toml"), std::regex("table1_table3_cantilever\\.h5"), "own.h5");
  ASSERT_NO_FATAL_FAILURE(flexdyn::test::expectInterrupted(
      signalAfter("own.toml", "own_cut.h5", SIGINT, std::chrono::milliseconds(300)), SIGINT, dir_,
      "own_cut.h5", "simulation interrupted at t = ", 100.0));
  ASSERT_EQ(
      runFlexdyn(
          "modes " +
              (fs::path(FLEXDYN_SOURCE_DIR) / "data/decks/table1_table3_cantilever.bdf").string() +
              " --out own_mass.h5 --component cantilever --nmodes 10 --interface 1 "
              "--normalize mass -q",
          dir_)
          .status,
      0);
  fs::copy_file(dir_ / "own_mass.h5", dir_ / "own.h5", fs::copy_options::overwrite_existing);
  const std::string before = slurp(dir_ / "own_cut.h5");
  const auto r = runFlexdyn("simulate --resume own_cut.h5", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("own_cut.h5: cannot resume: " + (dir_ / "own.h5").string() +
                       " (changed) since the run began"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(dir_ / "own_cut.h5"), before);
  flexdyn::test::expectNoTemporaries(dir_);
}

TEST_F(InterruptedRun, ResumeRefusesWhatItCannotContinue) {
  std::ofstream(dir_ / "done.toml")
      << std::regex_replace(base_, std::regex("duration = 2.0"), "duration = 0.05");
  ASSERT_EQ(runFlexdyn("simulate done.toml --out done.h5 -q", dir_).status, 0);
  const std::string before = slurp(dir_ / "done.h5");
  auto r = runFlexdyn("simulate --resume done.h5", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("done.h5: the run is complete: nothing to resume"), std::string::npos)
      << r.err;
  r = runFlexdyn("simulate --resume long.toml", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("long.toml: not an HDF5 file"), std::string::npos) << r.err;
  r = runFlexdyn("simulate done.toml --resume done.h5", dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("or --resume RESULTS.h5"), std::string::npos) << r.err;
  r = runFlexdyn("simulate done.toml --out x.h5 --checkpoint-interval -1", dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--checkpoint-interval must be a time >= 0"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir_ / "done.h5"), before);
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
  flexdyn::test::expectNoTemporaries(dir_);
}

} // namespace
