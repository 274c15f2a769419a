// flexdyn sweep end to end on the report's Table 3 case (data/scenarios/table3_simulate.toml:
// the 5-slug centre and the 2 Hz cantilever, a 10 lb step, cut to 0.5 s): a sweep whose cases
// include ones that cannot run completes the others and names those; the table's peaks are
// `flexdyn peaks`' numbers on each case's results file; the table is the same bytes at any
// --jobs; a case killed by a signal is that case's failure; an interrupted sweep resumes and
// runs no case twice (each case's results file written once: its modification time, and the
// resumed run's progress lines), and runs again the cases whose input files changed; a deck's mode
// count gets one cache per count; a bad sweep file fails before any case runs, naming its line and
// key.
#include "tests/tools/RunFlexdyn.hpp"
#include "tests/tools/SignalRun.hpp"
#include "tests/tools/SweepCsv.hpp"

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;

using Csv = flexdyn::test::SweepCsv;
Csv readCsv(const fs::path& p) {
  return Csv::read(p);
}

class SweepCommand : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("sweep-command");
    ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
        {"modes " + std::string(FLEXDYN_SOURCE_DIR) +
         "/data/decks/table1_table3_cantilever.bdf --out cantilever.h5 --component cantilever "
         "--nmodes 10 --interface 1 --normalize grid:41,2 -q"},
        dir_));
    std::string base = slurp(fs::path(FLEXDYN_SOURCE_DIR) / "data/scenarios/table3_simulate.toml");
    for (auto [from, to] :
         {std::pair<std::string, std::string>{"duration = 2.0", "duration = 0.5"},
          {"database = \"table1_table3_cantilever.h5\"", "database = \"cantilever.h5\""},
          {"summary_interval = 1.0", "summary_interval = 0.0"}}) {
      const std::size_t at = base.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      base.replace(at, from.size(), to);
    }
    std::ofstream(dir_ / "base.toml") << base;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// The sweep file `name` with `body` after its scenario line.
  static void writeSweep(const std::string& name, const std::string& body) {
    std::ofstream(dir_ / name) << "scenario = \"base.toml\"\n" << body;
  }

  static fs::path dir_;
};

fs::path SweepCommand::dir_;

// Four cases (the product, mass slowest): (2, mode 5), (2, mode 11), (-1, 5), (-1, 11). The
// database has 10 modes: mode 11 fails in the case's simulate (buildSimulation, after its
// scenario was read); a negative mass fails when the sweep reads the case's scenario.
constexpr const char* kFailing = R"(
[[parameter]]
key = "station.mass"
values = [2.0, -1.0]
[[parameter]]
name = "last_mode"
key = "appendage[1].modes[5]"
values = [5, 11]
)";

TEST_F(SweepCommand, CasesThatCannotRunAreNamedAndTheOthersComplete) {
  writeSweep("failing.toml", kFailing);
  const auto r = runFlexdyn("sweep failing.toml --out failing --jobs 2", dir_);
  ASSERT_EQ(r.status, 0) << r.err; // failed cases are results: exit 0 without --fail-on-error
  const Csv t = readCsv(dir_ / "failing/sweep.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.header[3], "station.mass [slug]");
  EXPECT_EQ(t.header[4], "last_mode []"); // a mode number has no unit
  const std::vector<std::string> status{"ok", "failed", "failed", "failed"};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(t.rows[i][1], status[i]) << "case " << i + 1;
  EXPECT_NE(t.rows[1][2].find("cases/0002/scenario.toml:"), std::string::npos) << t.rows[1][2];
  EXPECT_NE(t.rows[1][2].find("appendage[1].modes"), std::string::npos) << t.rows[1][2];
  EXPECT_NE(t.rows[2][2].find("cases/0003/scenario.toml:17:8: station.mass: must be >= 0"),
            std::string::npos)
      << t.rows[2][2];
  EXPECT_NE(r.err.find("4 cases: 1 ok, 3 failed (2, 3, 4)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("case 2 failed: cases/0002/scenario.toml:"), std::string::npos) << r.err;
  // A failed case's peaks are empty, its inputs kept.
  EXPECT_EQ(t.rows[1][3], "2");
  EXPECT_EQ(t.rows[1][4], "11");
  EXPECT_EQ(t.rows[1][5], "");
  EXPECT_EQ(slurp(dir_ / "failing/plots/loads_beam__station.mass.png").substr(0, 4), "\x89PNG");

  // The same table, bytes and all, one case at a time; --fail-on-error exits 1.
  const auto one =
      runFlexdyn("sweep failing.toml --out failing1 --jobs 1 --fail-on-error -q", dir_);
  EXPECT_EQ(one.status, 1) << one.err;
  EXPECT_EQ(slurp(dir_ / "failing1/sweep.csv"), slurp(dir_ / "failing/sweep.csv"));
  EXPECT_EQ(slurp(dir_ / "failing1/envelope.csv"), slurp(dir_ / "failing/envelope.csv"));
}

TEST_F(SweepCommand, TablePeaksAreFlexdynPeaksOfEachCase) {
  writeSweep("peaks.toml", R"(
[[parameter]]
name = "step"
key = "load.magnitude"
values = [10.0, 25.0]
)");
  ASSERT_EQ(runFlexdyn("sweep peaks.toml --out peaks -q", dir_).status, 0);
  const Csv t = readCsv(dir_ / "peaks/sweep.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  double largest = 0;
  for (std::size_t c = 0; c < 2; ++c) {
    const std::string results = "peaks/cases/000" + std::to_string(c + 1) + "/results.h5";
    ASSERT_EQ(runFlexdyn("peaks " + results + " --path /loads --csv p.csv", dir_).status, 0);
    const Csv p = readCsv(dir_ / "p.csv"); // path,column,peak,signed,time,units
    std::size_t compared = 0;
    for (const auto& row : p.rows) {
      if (row[0].find("/sections/") != std::string::npos || row[0].ends_with("hinge_torque"))
        continue;
      std::string name = row[0].substr(1) + "." + row[1];
      std::replace(name.begin(), name.end(), '/', '.');
      EXPECT_EQ(std::stod(t.rows[c][t.column(name + ".peak [" + row[5] + "]")]), std::stod(row[2]))
          << name;
      EXPECT_EQ(std::stod(t.rows[c][t.column(name + ".signed [" + row[5] + "]")]),
                std::stod(row[3]))
          << name;
      EXPECT_EQ(std::stod(t.rows[c][t.column(name + ".time [s]")]), std::stod(row[4])) << name;
      ++compared;
    }
    EXPECT_EQ(compared, 12u); // force and moment x y z by the two methods
    largest = std::max(
        largest,
        std::stod(t.rows[c][t.column("loads.beam.modal_acceleration.force.y.peak [lbf]")]));
  }
  // The step's loads are linear in its magnitude; the envelope is case 2's.
  const Csv e = readCsv(dir_ / "peaks/envelope.csv");
  for (const auto& row : e.rows)
    if (row[0] == "/loads/beam/modal_acceleration/force" && row[1] == "y") {
      EXPECT_EQ(std::stod(row[2]), largest);
      EXPECT_EQ(row[5], "2");
    }
}

TEST_F(SweepCommand, InterruptedSweepResumesAndRunsNoCaseTwice) {
  std::string masses;
  for (int i = 0; i < 8; ++i) masses += (i ? ", " : "") + std::to_string(2 + i) + ".0";
  writeSweep("long.toml", "[fixed]\n\"simulation.duration\" = 2.0\n[[parameter]]\nkey = "
                          "\"station.mass\"\nvalues = [" +
                              masses + "]\n");
  const fs::path out = dir_ / "long";
  const pid_t pid = flexdyn::test::spawnFlexdyn(
      dir_, {"sweep", "long.toml", "--out", "long", "--jobs", "1"}, "long.err");
  const auto third = [&] { return fs::exists(out / "cases/0003/outcome.txt"); };
  const int status = flexdyn::test::signalWhen(pid, third, SIGINT, std::chrono::microseconds(0));
  ASSERT_TRUE(WIFEXITED(status)) << slurp(dir_ / "long.err");
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGINT) << slurp(dir_ / "long.err");
  const Csv before = readCsv(out / "sweep.csv");
  ASSERT_EQ(before.rows.size(), 8u);
  std::map<std::string, fs::file_time_type> written; // the ok cases' results
  std::size_t ok = 0;
  for (const auto& row : before.rows) {
    const fs::path results = out / ("cases/000" + row[0]) / "results.h5";
    if (row[1] == "ok") {
      ++ok;
      written[row[0]] = fs::last_write_time(results);
    } else {
      EXPECT_TRUE(row[1] == "interrupted" || row[1] == "not_run") << row[0] << " " << row[1];
    }
  }
  EXPECT_GE(ok, 3u);
  ASSERT_LT(ok, 8u) << "the sweep ended before its signal";
  EXPECT_NE(
      slurp(dir_ / "long.err").find("--resume runs the " + std::to_string(8 - ok) + " cases left"),
      std::string::npos);

  // Without --resume DIR is refused; a changed sweep file is refused.
  EXPECT_NE(runFlexdyn("sweep long.toml --out long -q", dir_).err.find("--resume continues it"),
            std::string::npos);
  std::ofstream(dir_ / "long2.toml") << slurp(dir_ / "long.toml") << "# changed\n";
  EXPECT_NE(runFlexdyn("sweep long2.toml --out long --resume -q", dir_)
                .err.find("cannot resume: the sweep file"),
            std::string::npos);

  const auto resumed = runFlexdyn("sweep long.toml --out long --resume", dir_);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(ok) + " cases done before, kept"), std::string::npos)
      << resumed.err;
  const Csv after = readCsv(out / "sweep.csv");
  for (const auto& row : after.rows) {
    EXPECT_EQ(row[1], "ok") << "case " << row[0];
    const bool again = resumed.err.find("case " + row[0] + " ok (") != std::string::npos;
    if (written.count(row[0])) { // done before: not run again, its results untouched
      EXPECT_FALSE(again) << "case " << row[0] << " ran twice";
      EXPECT_EQ(fs::last_write_time(out / ("cases/000" + row[0]) / "results.h5"), written[row[0]]);
      EXPECT_EQ(row, before.rows[std::stoul(row[0]) - 1]);
    } else {
      EXPECT_TRUE(again) << "case " << row[0] << " did not run";
    }
  }
}

TEST_F(SweepCommand, ResumeRunsAgainTheCasesWhoseInputFilesChanged) {
  // Two cases read a database the sweep file does not name: --resume keeps them while it is
  // unchanged, and runs both again once it holds other modes (another normalisation).
  fs::copy_file(dir_ / "cantilever.h5", dir_ / "inputs.h5", fs::copy_options::overwrite_existing);
  std::string base = slurp(dir_ / "base.toml");
  const std::string from = "database = \"cantilever.h5\"";
  ASSERT_NE(base.find(from), std::string::npos);
  base.replace(base.find(from), from.size(), "database = \"inputs.h5\"");
  std::ofstream(dir_ / "inputs_base.toml") << base;
  std::ofstream(dir_ / "inputs.toml")
      << "scenario = \"inputs_base.toml\"\n[[parameter]]\nkey = \"station.mass\"\nvalues = [2.0, "
         "3.0]\n";
  ASSERT_EQ(runFlexdyn("sweep inputs.toml --out inputs -q", dir_).status, 0);
  const auto same = runFlexdyn("sweep inputs.toml --out inputs --resume", dir_);
  ASSERT_EQ(same.status, 0) << same.err;
  EXPECT_NE(same.err.find("2 cases done before, kept\n"), std::string::npos) << same.err;
  EXPECT_EQ(same.err.find(" ok ("), std::string::npos) << same.err;

  ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
      {"modes " + std::string(FLEXDYN_SOURCE_DIR) +
       "/data/decks/table1_table3_cantilever.bdf --out inputs_mass.h5 --component cantilever "
       "--nmodes 10 --interface 1 --normalize mass -q"},
      dir_));
  fs::copy_file(dir_ / "inputs_mass.h5", dir_ / "inputs.h5", fs::copy_options::overwrite_existing);
  const auto changed = runFlexdyn("sweep inputs.toml --out inputs --resume", dir_);
  ASSERT_EQ(changed.status, 0) << changed.err;
  EXPECT_NE(changed.err.find("0 cases done before, kept; 2 done before with input files that "
                             "changed since, run again"),
            std::string::npos)
      << changed.err;
  for (const char* c : {"case 1 ok (", "case 2 ok ("})
    EXPECT_NE(changed.err.find(c), std::string::npos) << c << "\n" << changed.err;
}

TEST_F(SweepCommand, CrashedCaseIsThatCasesFailure) {
  // Case 2's process is killed by SIGSEGV while it runs (as a crash would end it): that case
  // fails with the signal named, the sweep goes on to case 3.
  writeSweep("crash.toml", "[fixed]\n\"simulation.duration\" = 2.0\n[[parameter]]\nkey = "
                           "\"station.mass\"\nvalues = [2.0, 3.0, 4.0]\n");
  const pid_t pid = flexdyn::test::spawnFlexdyn(
      dir_, {"sweep", "crash.toml", "--out", "crash", "--jobs", "1"}, "crash.err");
  const auto second = [&] { return fs::exists(dir_ / "crash/cases/0002/log.txt"); };
  int status = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!second() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  // The sweep's one child is case 2's simulate (Linux: /proc/PID/task/PID/children).
  const std::string p = std::to_string(pid);
  std::istringstream children(slurp("/proc/" + p + "/task/" + p + "/children"));
  pid_t child = 0;
  ASSERT_TRUE(children >> child) << "no child of the sweep";
  kill(child, SIGSEGV);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(dir_ / "crash.err");
  const Csv t = readCsv(dir_ / "crash/sweep.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][1], "ok");
  EXPECT_EQ(t.rows[1][1], "failed");
  EXPECT_EQ(t.rows[1][2], "killed by signal 11 (Segmentation fault)");
  EXPECT_EQ(t.rows[2][1], "ok");
}

TEST_F(SweepCommand, ModeCountFromADeckBuildsOneCachePerCount) {
  // The cantilever from its deck (docs/scenario.md "Components from decks"), its mode count
  // varied: 2 counts x 2 masses, 4 cases, 2 caches, each made once before the cases run.
  std::string base = slurp(dir_ / "base.toml");
  const std::string from = "database = \"cantilever.h5\"\ncomponent = \"cantilever\"\n",
                    to = "deck = \"" + std::string(FLEXDYN_SOURCE_DIR) +
                         "/data/decks/table1_table3_cantilever.bdf\"\nnmodes = 5\ninterface = "
                         "1\nnormalize = \"grid:41,2\"\n";
  ASSERT_NE(base.find(from), std::string::npos);
  base.replace(base.find(from), from.size(), to);
  base.replace(base.find("modes = [1, 2, 3, 4, 5]\n"), 24, "");
  std::ofstream(dir_ / "deck_base.toml") << base;
  std::ofstream(dir_ / "deck.toml") << "scenario = \"deck_base.toml\"\n[[parameter]]\nkey = "
                                       "\"appendage[1].nmodes\"\nvalues = [3, 5]\n[[parameter]]\n"
                                       "key = \"station.mass\"\nvalues = [5.0, 6.0]\n";
  // The base run first leaves its cache (5 modes) beside it: the sweep starts from it and
  // builds only the 3-mode entry.
  ASSERT_EQ(runFlexdyn("simulate deck_base.toml --out deck_base.h5 -q", dir_).status, 0);
  const auto r = runFlexdyn("sweep deck.toml --out deck --jobs 2", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = r.err.find(what); at != std::string::npos; at = r.err.find(what, at + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(count("cache: built appendage[1]"), 1u) << r.err;
  EXPECT_EQ(count("cache: reused appendage[1]"), 1u) << r.err;
  std::size_t caches = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "deck/cache"))
    caches += e.path().string().ends_with(".cache.h5");
  EXPECT_EQ(caches, 2u);
  const Csv t = readCsv(dir_ / "deck/sweep.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  for (const auto& row : t.rows) EXPECT_EQ(row[1], "ok") << row[2];
  // Each case simulated its own count's modes (cases 1-2: 3 modes, 3-4: 5), the cache reused.
  for (const char* c : {"0001", "0004"}) {
    const flexdyn::solve::ResultsReader res(dir_ / "deck/cases" / c / "results.h5");
    EXPECT_EQ(res.read("/states/beam/modes").dims.at(1), c[3] == '1' ? 3u : 5u) << c;
    EXPECT_NE(slurp(dir_ / "deck/cases" / c / "log.txt").find("cache: reused"), std::string::npos);
  }
}

TEST_F(SweepCommand, BadSweepFailsBeforeAnyCase) {
  writeSweep("bad.toml", "[[parameter]]\nkey = \"station.mass\"\nvalues = [1.0]\nspeed = 2\n");
  const auto r = runFlexdyn("sweep bad.toml --out bad", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("flexdyn: error: bad.toml:5:1: parameter[1].speed: unknown key"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

} // namespace
