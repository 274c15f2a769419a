// `flexdyn simulate` stopped by a signal (issue 16, "no lost work"): SIGINT and SIGTERM leave a
// valid results file marked status = "interrupted" holding every output up to the stop, bit for
// bit the rows of an uninterrupted run (fixed-step Newmark is deterministic, and its steps fill
// each print interval independently of the duration); kill -9 leaves the previous file as it
// was, and the temporary the killed run was streaming to is refused as incomplete.
#include "solve/ResultsReader.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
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
    // The Table 3 scenario by Newmark, long enough (10^6 steps, seconds) to be stopped.
    std::string text = slurp(src / "data/scenarios/table3_simulate.toml");
    text = std::regex_replace(text, std::regex("integrator = \"adams\""),
                              "integrator = \"newmark\"\nstep = 2e-5");
    text = std::regex_replace(text, std::regex("summary_interval = 1.0"), "");
    std::ofstream(dir_ / "long.toml")
        << std::regex_replace(text, std::regex("duration = 2.0"), "duration = 20.0");
    base_ = text;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// Starts `flexdyn simulate long.toml --out OUT`, waits until it reports progress below 100 %
  /// (it is integrating), sends `signal` and returns the raw wait status.
  static int runAndSignal(const std::string& out, int signal) {
    const fs::path err = dir_ / (out + ".err");
    const pid_t pid = fork();
    if (pid == 0) {
      if (chdir(dir_.c_str()) != 0) _exit(127);
      const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 2);
      execl(FLEXDYN_BINARY, FLEXDYN_BINARY, "simulate", "long.toml", "--out", out.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < until &&
           !std::regex_search(slurp(err), std::regex(" [0-9]{1,2}%  t = ")))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(pid, signal);
    int status = 0;
    waitpid(pid, &status, 0);
    return status;
  }

  /// Every dataset of `a` equals `b`'s bit for bit.
  static void expectSameDatasets(const ResultsReader& a, const ResultsReader& b) {
    const std::vector<std::string> paths = a.datasets();
    EXPECT_EQ(paths, b.datasets());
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
  EXPECT_LT(tStop, 20.0);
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

} // namespace
