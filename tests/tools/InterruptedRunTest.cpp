// `flexdyn simulate` stopped by a signal (issue 16, "no lost work"): SIGINT and SIGTERM leave a
// valid results file marked status = "interrupted" holding every output up to the stop, bit for
// bit the rows of an uninterrupted run (fixed-step Newmark is deterministic, and its steps fill
// each print interval independently of the duration); kill -9 leaves the previous file as it
// was, and the temporary the killed run was streaming to is refused as incomplete; and
// `simulate --resume` continues an interrupted run from its checkpoint: 20 runs stopped at
// random times, each resumed, equal the uninterrupted run bit for bit (Newmark), and within the
// tolerances by CVODE.
#include "solve/ResultsReader.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <regex>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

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
    const pid_t pid = fork();
    if (pid == 0) {
      if (chdir(dir_.c_str()) != 0) _exit(127);
      const int fd = open((out + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 2);
      execl(FLEXDYN_BINARY, FLEXDYN_BINARY, "simulate", scenario.c_str(), "--out", out.c_str(),
            "--checkpoint-interval", "0.5", static_cast<char*>(nullptr));
      _exit(127);
    }
    const auto streaming = [&] {
      for (const auto& e : fs::directory_iterator(dir_))
        if (e.path().filename().string().rfind("." + out + ".tmp-", 0) == 0) return true;
      return false;
    };
    int status = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < until && !streaming()) {
      if (waitpid(pid, &status, WNOHANG) == pid) return status; // ended first
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    std::this_thread::sleep_for(delay);
    kill(pid, signal);
    waitpid(pid, &status, 0);
    return status;
  }

  /// Stops `scenario` at random times until 20 runs were interrupted, resumes each, and checks
  /// the resumed file against `whole` with `expectSame`.
  template <class Compare>
  static void interruptAndResume(const std::string& scenario, const std::string& whole,
                                 Compare&& expectSame) {
    const ResultsReader reference(dir_ / whole);
    std::mt19937 random(16);
    double longest = 400e3; // us: shrunk when a run ends before its signal
    int interrupted = 0;
    for (int attempt = 0; attempt < 60 && interrupted < 20; ++attempt) {
      const auto delay = std::chrono::microseconds(
          static_cast<long>(std::uniform_real_distribution<double>(0.0, longest)(random)));
      fs::remove(dir_ / "cut.h5");
      const int status = signalAfter(scenario, "cut.h5", SIGINT, delay);
      const bool done =
          fs::exists(dir_ / "cut.h5") && ResultsReader(dir_ / "cut.h5").status() == "complete";
      // Finished first: exited, or took the signal on its way out (the guard gone).
      if (done && (WIFSIGNALED(status) || WEXITSTATUS(status) == 0)) {
        longest *= 0.7;
        continue;
      }
      ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
      ASSERT_EQ(WEXITSTATUS(status), 128 + SIGINT) << slurp(dir_ / "cut.h5.err");
      ++interrupted;
      const double tStop = ResultsReader(dir_ / "cut.h5").time().back();
      const auto r = runFlexdyn("simulate --resume cut.h5 -q", dir_);
      ASSERT_EQ(r.status, 0) << "stopped at t = " << tStop << "\n" << r.err;
      const ResultsReader resumed(dir_ / "cut.h5");
      EXPECT_EQ(resumed.status(), "complete");
      expectSame(reference, resumed, tStop);
    }
    EXPECT_EQ(interrupted, 20);
    flexdyn::test::expectNoTemporaries(dir_);
  }

  /// Starts `flexdyn simulate long.toml --out OUT` (seconds of work), sends `signal` 0.3 s after
  /// it starts streaming, and returns the raw wait status.
  static int runAndSignal(const std::string& out, int signal) {
    return signalAfter("long.toml", out, signal, std::chrono::milliseconds(300));
  }

  /// The results' datasets (not the checkpoint an interrupted run keeps).
  static std::vector<std::string> series(const ResultsReader& r) {
    std::vector<std::string> paths = r.datasets();
    std::erase_if(paths, [](const std::string& p) { return p.rfind("/checkpoint/", 0) == 0; });
    return paths;
  }

  /// Every series of `a` equals `b`'s bit for bit.
  static void expectSameDatasets(const ResultsReader& a, const ResultsReader& b) {
    const std::vector<std::string> paths = series(a);
    EXPECT_EQ(paths, series(b));
    EXPECT_GT(paths.size(), 10u);
    for (const std::string& p : paths) {
      const auto x = a.read(p), y = b.read(p);
      EXPECT_EQ(x.dims, y.dims) << p;
      EXPECT_EQ(x.values, y.values) << p;
    }
  }

  static fs::path dir_;
  static std::string base_; // the scenario without its duration
};

fs::path InterruptedRun::dir_;
std::string InterruptedRun::base_;

TEST_F(InterruptedRun, SigintKeepsEveryOutputUpToTheStopBitForBit) {
  const int status = runAndSignal("int.h5", SIGINT);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  const std::string err = slurp(dir_ / "int.h5.err");
  EXPECT_NE(err.find("simulation interrupted at t = "), std::string::npos) << err;
  EXPECT_NE(err.find("wrote int.h5 (status = interrupted)"), std::string::npos) << err;
  flexdyn::test::expectNoTemporaries(dir_);

  const ResultsReader cut(dir_ / "int.h5");
  EXPECT_EQ(cut.status(), "interrupted");
  const double tStop = cut.time().back();
  EXPECT_GT(tStop, 0.0);
  EXPECT_LT(tStop, 100.0);
  EXPECT_NE(cut.incompleteWarning().find("results end at t = "), std::string::npos);

  // The uninterrupted run to the same time: the same rows, bit for bit.
  char duration[64];
  std::snprintf(duration, sizeof duration, "duration = %.17g", tStop);
  std::ofstream(dir_ / "short.toml")
      << std::regex_replace(base_, std::regex("duration = 2.0"), duration);
  const auto r = runFlexdyn("simulate short.toml --out short.h5 -q", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const ResultsReader whole(dir_ / "short.h5");
  EXPECT_EQ(whole.status(), "complete");
  expectSameDatasets(cut, whole);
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

  const int status = runAndSignal("kill.h5", SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(slurp(dir_ / "kill.h5"), before); // the previous results, untouched
  std::vector<fs::path> temporaries;
  for (const auto& e : fs::directory_iterator(dir_))
    if (e.path().filename().string().rfind(".kill.h5.tmp-", 0) == 0)
      temporaries.push_back(e.path());
  ASSERT_EQ(temporaries.size(), 1u);
  try {
    const ResultsReader partial(temporaries[0]);
    ADD_FAILURE() << "a killed run's temporary was read as results";
  } catch (const flexdyn::solve::ResultsReadError& e) {
    // HDF5 may or may not open it; either way it is refused by name.
    EXPECT_NE(std::string(e.what()).find(temporaries[0].string()), std::string::npos) << e.what();
  }
  fs::remove(temporaries[0]);
}

TEST_F(InterruptedRun, TwentyRunsStoppedAtRandomAndResumedEqualTheUninterruptedRun) {
  std::ofstream(dir_ / "resume.toml")
      << std::regex_replace(base_, std::regex("duration = 2.0"), "duration = 4.0");
  ASSERT_EQ(runFlexdyn("simulate resume.toml --out whole.h5 -q", dir_).status, 0);
  interruptAndResume("resume.toml", "whole.h5",
                     [](const ResultsReader& whole, const ResultsReader& resumed, double) {
                       expectSameDatasets(whole, resumed);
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
