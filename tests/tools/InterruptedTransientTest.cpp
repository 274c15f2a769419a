// `flexdyn transient` stopped by a signal (issue 16, "no lost work"): SIGINT and SIGTERM leave a
// valid results file marked status = "interrupted" holding every output up to the stop, bit for
// bit the rows of an uninterrupted run; kill -9 leaves the previous file as it was and a
// temporary refused as incomplete; `transient --resume` continues a stopped run bit for bit and
// refuses a file of another run, a complete one and one that is not a transient's; a run that
// turns non-finite keeps what it has, marked failed, naming the step, the time and the DOF.
#include "solve/ResultsFile.hpp"
#include "solve/ResultsReader.hpp"
#include "tests/tools/RunFlexdyn.hpp"
#include "tests/tools/SignalRun.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <sstream>
#include <sys/file.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using flexdyn::solve::ResultsReader;
using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;

const std::string kBeam = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/table2_cantilever.bdf";

class InterruptedTransient : public ::testing::Test {
protected:
  void SetUp() override { dir_ = flexdyn::test::emptyDirectory("flexdyn-int-transient", true); }
  void TearDown() override { fs::remove_all(dir_); }

  /// The Table 2 cantilever under a tip step to `duration` (10⁴ steps a unit of time), an output
  /// every 100 steps: `extra` adds options.
  static std::string run(const std::string& duration, const std::string& extra = "") {
    return "transient " + kBeam + " --load 21,2,step:10 --dt 1e-4 --duration " + duration +
           " --output-interval 1e-2 " + extra;
  }
  static std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> w;
    std::istringstream in(s);
    for (std::string x; in >> x;) w.push_back(x);
    return w;
  }

  /// `run(duration, extra) --out OUT`, signalled `delay` after it starts streaming.
  int signalRun(const std::string& duration, const std::string& extra, const std::string& out,
                int signal, std::chrono::microseconds delay) const {
    return flexdyn::test::signalAfterStreaming(
        dir_, words(run(duration, extra) + " --out " + out + " --checkpoint-interval 0.05"), out,
        signal, delay);
  }

  /// Stops `run(duration, extra)` at random times, resumes each, compares with the whole run.
  void stopAndResume(const std::string& duration, const std::string& extra, unsigned seed) {
    ASSERT_EQ(runFlexdyn(run(duration, extra) + " --out whole.h5 -q", dir_).status, 0);
    const ResultsReader whole(dir_ / "whole.h5");
    const int interrupted = flexdyn::test::interruptAtRandom(
        dir_ / "cut.h5", 3, std::chrono::microseconds(200000), seed,
        [&](std::chrono::microseconds delay) {
          return signalRun(duration, extra + " -q", "cut.h5", SIGINT, delay);
        },
        [&](double tStop) {
          const auto r = runFlexdyn("transient --resume cut.h5 -q", dir_);
          ASSERT_EQ(r.status, 0) << "stopped at t = " << tStop << "\n" << r.err;
          const ResultsReader resumed(dir_ / "cut.h5");
          EXPECT_EQ(resumed.status(), "complete");
          EXPECT_EQ(flexdyn::test::expectSameSeries(resumed, whole), 8u);
        });
    EXPECT_EQ(interrupted, 3);
    flexdyn::test::expectNoTemporaries(dir_);
  }

  fs::path dir_;
};

TEST_F(InterruptedTransient, SigintKeepsEveryOutputUpToTheStopBitForBit) {
  ASSERT_NO_FATAL_FAILURE(flexdyn::test::expectInterrupted(
      signalRun("1000", "", "int.h5", SIGINT, std::chrono::milliseconds(300)), SIGINT, dir_,
      "int.h5", "flexdyn transient: interrupted at step ", 1000.0));
  const ResultsReader cut(dir_ / "int.h5");
  const double tStop = cut.time().back();
  EXPECT_TRUE(cut.hasDataset("/checkpoint/state"));

  // The uninterrupted run to the same time: the same rows, bit for bit.
  char duration[64];
  std::snprintf(duration, sizeof duration, "%.17g", tStop);
  const auto r = runFlexdyn(run(duration) + " --out short.h5 -q", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const ResultsReader whole(dir_ / "short.h5");
  EXPECT_EQ(whole.status(), "complete");
  EXPECT_EQ(whole.time().size(), cut.time().size());
  EXPECT_EQ(flexdyn::test::expectSameSeries(cut, whole), 8u);
}

TEST_F(InterruptedTransient, SigtermAlsoLeavesAValidInterruptedFile) {
  const int status =
      signalRun("1000", "--method hht", "term.h5", SIGTERM, std::chrono::milliseconds(300));
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const ResultsReader cut(dir_ / "term.h5");
  EXPECT_EQ(cut.status(), "interrupted");
  EXPECT_EQ(cut.read("/elements/forces").dims[0], cut.time().size());
  const auto peaks = runFlexdyn("peaks term.h5 --path /energy", dir_);
  EXPECT_EQ(peaks.status, 0) << peaks.err;
  EXPECT_NE(peaks.err.find("warning: term.h5: status interrupted"), std::string::npos) << peaks.err;
}

TEST_F(InterruptedTransient, KillNineLeavesThePreviousFileAndAnIncompleteTemporary) {
  ASSERT_EQ(runFlexdyn(run("0.01") + " --out kill.h5 -q", dir_).status, 0);
  const std::string before = slurp(dir_ / "kill.h5");
  flexdyn::test::expectKilledRunLeftThePreviousFile(
      signalRun("1000", "", "kill.h5", SIGKILL, std::chrono::milliseconds(300)), dir_, "kill.h5",
      before);
}

TEST_F(InterruptedTransient, NewmarkRunsStoppedAndResumedEqualTheUninterruptedRun) {
  stopAndResume("5", "", 16);
}

TEST_F(InterruptedTransient, HhtRunsStoppedAndResumedEqualTheUninterruptedRun) {
  stopAndResume("5", "--method hht --alpha -0.1 --rayleigh 0,1e-5", 17);
}

TEST_F(InterruptedTransient, ResumeRefusesAnotherRunACompleteFileAndOtherFiles) {
  const int status = signalRun("1000", "", "cut.h5", SIGINT, std::chrono::milliseconds(100));
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGINT)
      << slurp(dir_ / "cut.h5.err");
  const std::string before = slurp(dir_ / "cut.h5");

  // Other options than the run's.
  auto r = runFlexdyn("transient " + kBeam +
                          " --load 21,2,step:10 --dt 2e-4 --duration 1000 --output-interval 1e-2 "
                          "--resume cut.h5",
                      dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cut.h5: cannot resume a different run: --dt is 1e-04 there, 2e-04 here"),
            std::string::npos)
      << r.err;
  r = runFlexdyn(run("1000", "--method hht") + " --resume cut.h5", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--method is newmark there, hht here"), std::string::npos) << r.err;
  // The same options on a changed deck (a stiffer beam).
  std::ofstream(dir_ / "stiffer.bdf")
      << std::regex_replace(slurp(kBeam), std::regex("MAT1,1,6"), "MAT1,1,7");
  r = runFlexdyn("transient stiffer.bdf --load 21,2,step:10 --dt 1e-4 --duration 1000 "
                 "--output-interval 1e-2 --resume cut.h5",
                 dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--model is "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(the deck, or a file it includes, changed)"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir_ / "cut.h5"), before);

  // A complete run, a file that is not HDF5, a results file of another kind.
  ASSERT_EQ(runFlexdyn(run("0.01") + " --out done.h5 -q", dir_).status, 0);
  r = runFlexdyn("transient --resume done.h5", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("done.h5: the run is complete: nothing to resume"), std::string::npos)
      << r.err;
  r = runFlexdyn("transient --resume " + kBeam, dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not an HDF5 file"), std::string::npos) << r.err;
  {
    flexdyn::solve::ResultsWriter w("sim.h5", dir_ / "sim.h5");
    w.attribute("/", "kind", std::string("simulate"));
    w.attribute("/", "status", std::string("interrupted"));
    w.dataset("/time", std::vector<double>{0.0}, {1});
    w.close();
  }
  r = runFlexdyn("transient --resume sim.h5", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("sim.h5: not a flexdyn transient results file"), std::string::npos) << r.err;
  r = runFlexdyn(run("1") + " --out x.h5 --checkpoint-interval -1", dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--checkpoint-interval must be a time >= 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
  flexdyn::test::expectNoTemporaries(dir_);
}

TEST_F(InterruptedTransient, ANonFiniteResponseKeepsWhatItHasMarkedFailed) {
  const std::string sdof = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/sdof_spring_mass.bdf";
  const auto r = runFlexdyn("transient " + sdof +
                                " --load '1,1,step:1 + step:1.7e308@0.045 + step:1.7e308@0.045' "
                                "--dt 0.01 --duration 1 --out f.h5",
                            dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("non-finite displacement at step 5 (t = 0.05) at grid 1 component 1"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the results up to then are in f.h5 (status = failed)"), std::string::npos)
      << r.err;
  const ResultsReader f(dir_ / "f.h5");
  EXPECT_EQ(f.status(), "failed");
  EXPECT_EQ(f.time().size(), 5u); // t = 0 .. 0.04
  EXPECT_NE(f.incompleteWarning().find("step 5"), std::string::npos) << f.incompleteWarning();
}

TEST_F(InterruptedTransient, ASecondWriterOfTheSameFileWaitsForTheLock) {
  const int fd = open((dir_ / ".o.h5.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX), 0); // as a first writer would hold it
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd); // the lock stays the parent's
    if (chdir(dir_.c_str()) != 0) _exit(127);
    std::exit(
        std::system(
            (std::string(FLEXDYN_BINARY) + " " + run("0.01") + " --out o.h5 -q 2>o.err").c_str()) ==
                0
            ? 0
            : 1);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_FALSE(fs::exists(dir_ / "o.h5")); // waiting
  close(fd);                               // released
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_NE(slurp(dir_ / "o.err").find("waiting for another flexdyn process writing o.h5"),
            std::string::npos)
      << slurp(dir_ / "o.err");
  EXPECT_EQ(ResultsReader(dir_ / "o.h5").status(), "complete");
}

} // namespace
