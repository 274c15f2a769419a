// flexdyn run end to end on the Table 3 scenario with its cantilever named by deck: the results
// equal flexdyn simulate's of the same scenario bit for bit (the reference: the same scenario
// through the other command, its cache reused), the listing too; the plots and the report are
// there and name the run; a bad scenario leaves no folder and no temporary; an interrupted run
// still gets its plots and a report marked interrupted.
#include "tests/tools/RunFlexdyn.hpp"
#include "tests/tools/SignalRun.hpp"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <string>

namespace fs = std::filesystem;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;

/// data/scenarios/table3_simulate.toml with its cantilever built from the deck (its first 5
/// modes, selected by participation so that the cache holds it), and `edits` (from, to) applied.
std::string deckScenario(const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  const fs::path src(FLEXDYN_SOURCE_DIR);
  std::string s = slurp(src / "data/scenarios/table3_simulate.toml");
  const std::string from =
      "database = \"table1_table3_cantilever.h5\"\ncomponent = "
      "\"cantilever\"\nattach_point = [0.0, 0.0, 0.0]\nmodes = [1, 2, 3, 4, 5]";
  EXPECT_NE(s.find(from), std::string::npos);
  s.replace(s.find(from), from.size(),
            "deck = \"" + (src / "data/decks/table1_table3_cantilever.bdf").string() +
                "\"\nnmodes = 10\ninterface = 1\nnormalize = \"grid:41,2\"\n"
                "select = { nmodes = 5 }\nattach_point = [0.0, 0.0, 0.0]");
  for (const auto& [a, b] : edits) {
    EXPECT_NE(s.find(a), std::string::npos) << a;
    s.replace(s.find(a), a.size(), b);
  }
  return s;
}

class RunCommand : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-run");
    std::ofstream(dir_ / "t3.toml") << deckScenario();
    run_ = runFlexdyn("run t3.toml", dir_);
    ASSERT_EQ(run_.status, 0) << run_.err;
    ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
        {"simulate t3.toml --out sim.h5 -q --listing sim_listing.txt"}, dir_));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path dir_;
  static Result run_;
};

fs::path RunCommand::dir_;
Result RunCommand::run_;

} // namespace

TEST_F(RunCommand, ResultsEqualSimulateBitForBit) {
  const flexdyn::solve::ResultsReader run(dir_ / "t3.run/t3.h5"), sim(dir_ / "sim.h5");
  EXPECT_EQ(run.status(), "complete");
  EXPECT_GT(flexdyn::test::expectSameSeries(run, sim), 10u);
  EXPECT_EQ(run.time().size(), 201u); // 2 s at 0.01 s
  EXPECT_EQ(slurp(dir_ / "t3.run/listing.txt"), slurp(dir_ / "sim_listing.txt"));
  EXPECT_EQ(run.rootAttribute("cache_entries"), sim.rootAttribute("cache_entries"));
  EXPECT_EQ(run.rootAttribute("command").value_or(""), "flexdyn run t3.toml");
  // The run built the cache entry, simulate reused it.
  EXPECT_NE(run_.err.find("flexdyn run: cache: built appendage[1] (component beam"),
            std::string::npos)
      << run_.err;
  EXPECT_NE(slurp(dir_ / "stderr.txt").find("flexdyn simulate: cache: reused appendage[1]"),
            std::string::npos);
}

TEST_F(RunCommand, PlotsAndReportNameTheRun) {
  for (const char* line : {"results  t3.run/t3.h5\n", "listing  t3.run/listing.txt\n",
                           "plots    t3.run/plots\n", "report   t3.run/t3.html\n"})
    EXPECT_NE(run_.out.find(line), std::string::npos) << run_.out;
  // Panels: one figure for the beam's interface, and the attitude (planar: rate only).
  EXPECT_TRUE(fs::is_regular_file(dir_ / "t3.run/plots/loads_beam.png"));
  EXPECT_FALSE(fs::exists(dir_ / "t3.run/plots/loads_beam_force_x.png"));
  const std::string page = slurp(dir_ / "t3.run/t3.html");
  for (const char* want : {"Loads report: t3.h5", "flexdyn run t3.toml", "t3.cache.h5",
                           "5 modes kept", "MPF ty", "TIME = 2.0000 s"})
    EXPECT_NE(page.find(want), std::string::npos) << want;
  EXPECT_EQ(page.find("class=\"banner"), std::string::npos);
  flexdyn::test::expectNoTemporaries(dir_ / "t3.run");
  flexdyn::test::expectNoTemporaries(dir_);
}

TEST_F(RunCommand, BadScenarioLeavesNoFolder) {
  const std::string typo = deckScenario({{"rtol = 1e-10", "rtol = 1e-10\nspeed = 2"}});
  std::ofstream(dir_ / "typo.toml") << typo;
  const auto line = 1 + std::count(typo.begin(), typo.begin() + typo.find("speed"), '\n');
  std::ofstream(dir_ / "nodeck.toml")
      << deckScenario({{"/table1_table3_cantilever.bdf\"", "/no_such.bdf\""}});
  fs::create_directories(dir_ / "kept");
  std::ofstream(dir_ / "kept/mine.txt") << "a user's file\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"run typo.toml", "typo.toml:" + std::to_string(line) + ":1: simulation.speed: unknown key"},
      {"run nodeck.toml", "appendage[1].deck: no such deck"},
      {"run nodeck.toml --out kept", "appendage[1].deck: no such deck"},
      {"run missing.toml", "missing.toml"}};
  for (const auto& [args, message] : cases) {
    const Result r = runFlexdyn(args, dir_);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find("flexdyn: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  }
  for (const char* debris : {"typo.run", "nodeck.run", "missing.run"})
    EXPECT_FALSE(fs::exists(dir_ / debris)) << debris;
  EXPECT_EQ(slurp(dir_ / "kept/mine.txt"), "a user's file\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "kept"), fs::directory_iterator()), 1);
  flexdyn::test::expectNoTemporaries(dir_);
  // Bad options are said before anything runs.
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"run t3.toml --out bad --format gif", "--format must be png, svg or both"},
           {"run t3.toml --out bad --listing-times 1,x", "--listing-times: 'x' is not a time"}}) {
    const Result usage = runFlexdyn(args, dir_);
    EXPECT_EQ(usage.status, 2) << args;
    EXPECT_NE(usage.err.find(message), std::string::npos) << usage.err;
    EXPECT_EQ(usage.err.find("flexdyn run: cache"), std::string::npos) << usage.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << args;
  }
  const Result help = runFlexdyn("run --help", dir_);
  EXPECT_EQ(help.status, 0);
  for (const char* option : {"--out", "--csv", "--listing", "--checkpoint-interval",
                             "--listing-times", "--format", "<stem>.run/"})
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
}

TEST_F(RunCommand, InterruptedRunStillGetsItsReport) {
  // The same model by Newmark at a tiny step over a long time: the signal lands mid-run.
  std::ofstream(dir_ / "long.toml")
      << deckScenario({{"duration = 2.0", "duration = 2000.0\nstep = 0.0001"},
                       {"integrator = \"adams\"", "integrator = \"newmark\""},
                       {"summary_interval = 1.0", "summary_interval = 100.0"}});
  const pid_t pid = flexdyn::test::spawnFlexdyn(dir_, {"run", "long.toml", "-q"}, "long.err");
  const auto streaming = [&] {
    if (!fs::is_directory(dir_ / "long.run")) return false;
    for (const auto& e : fs::directory_iterator(dir_ / "long.run"))
      if (e.path().filename().string().rfind(".long.h5.tmp-", 0) == 0) return true;
    return false;
  };
  const int status =
      flexdyn::test::signalWhen(pid, streaming, SIGINT, std::chrono::milliseconds(200));
  ASSERT_TRUE(WIFEXITED(status)) << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT) << slurp(dir_ / "long.err");
  const flexdyn::solve::ResultsReader cut(dir_ / "long.run/long.h5");
  EXPECT_EQ(cut.status(), "interrupted");
  EXPECT_LT(cut.time().back(), 2000.0);
  const std::string page = slurp(dir_ / "long.run/long.html");
  EXPECT_NE(page.find("<div class=\"banner warning\">The run is interrupted"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "long.run/plots/loads_beam.png"));
  flexdyn::test::expectNoTemporaries(dir_ / "long.run");
}
