// The flexdyn program end to end: help on every command, one-line errors for bad decks with a
// non-zero exit, and no output left behind.
#include "tests/tools/RunFlexdyn.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <sstream>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;

class Cli : public ::testing::Test {
protected:
  void SetUp() override { dir_ = flexdyn::test::emptyDirectory("flexdyn-cli", true); }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

  /// Runs summary with --export-matrices on a bad deck and checks the contract.
  void expectDeckError(const std::string& text, const std::string& pattern) {
    const fs::path deck = write("deck.bdf", text);
    const fs::path outDir = dir_ / "matrices";
    const Result r =
        runFlexdyn("summary " + deck.string() + " --export-matrices " + outDir.string(), dir_);
    EXPECT_NE(r.status, 0) << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex("^flexdyn: error: " + pattern)))
        << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(outDir));
    flexdyn::test::expectNoTemporaries(dir_);
  }

  fs::path dir_;
};

const std::string kGood = "MAT1,1,7.0E10,,0.3,2700.\nPBAR,1,1,0.01,2.0E-5,3.0E-5,1.0E-5\n"
                          "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\n"
                          "CBAR,1,1,1,2,0.,1.,0.\nCBAR,2,1,2,3,0.,1.,0.\n";

} // namespace

TEST_F(Cli, HelpOnEveryCommand) {
  const Result top = runFlexdyn("--help", dir_);
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.out.find("summary"), std::string::npos);
  const Result sub = runFlexdyn("summary --help", dir_);
  EXPECT_EQ(sub.status, 0);
  EXPECT_NE(sub.out.find("--export-matrices"), std::string::npos);
  EXPECT_NE(runFlexdyn("no-such-command", dir_).status, 0);
  EXPECT_NE(runFlexdyn("summary --no-such-option", dir_).status, 0);
}

TEST_F(Cli, GoodDeckSummaryAndExport) {
  const fs::path deck = write("deck.bdf", kGood);
  const Result r =
      runFlexdyn("summary " + deck.string() + " --export-matrices " + (dir_ / "m").string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("grids:    3"), std::string::npos) << r.out;
  // Mass 2700 * 0.01 * 2 = 54, CG at x = 1.
  EXPECT_NE(r.out.find("total mass: 54"), std::string::npos) << r.out;
  for (const char* f : {"K.mtx", "M.mtx", "KG.mtx", "dofs.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "m" / f)) << f;
}

TEST_F(Cli, UnknownCard) {
  expectDeckError(kGood + "CHEXA,9,1,1,2,3,1\n", ".*deck\\.bdf:8: CHEXA( 9)?: .*unknown");
}

TEST_F(Cli, MissingProperty) {
  expectDeckError(kGood + "CBAR,3,99,1,3,0.,1.,0.\n",
                  ".*deck\\.bdf:8: CBAR 3: property 99 does not exist");
}

TEST_F(Cli, MissingMaterial) {
  expectDeckError(kGood + "PROD,5,42,1.0\nCROD,4,5,1,3\n",
                  ".*deck\\.bdf:8: PROD 5: material 42 does not exist");
}

TEST_F(Cli, MissingGrid) {
  expectDeckError(kGood + "CBAR,3,1,1,77,0.,1.,0.\n",
                  ".*deck\\.bdf:8: CBAR 3: grid 77 does not exist");
}

TEST_F(Cli, MalformedNumber) {
  expectDeckError(kGood + "GRID,4,,3.0x,0.,0.\n", ".*deck\\.bdf:8: GRID 4: .*3\\.0x");
}

TEST_F(Cli, DuplicateId) {
  expectDeckError(kGood + "GRID,2,,5.,0.,0.\n", ".*deck\\.bdf:8: GRID 2: .*duplicate");
}

TEST_F(Cli, MissingDeckFile) {
  const Result r = runFlexdyn("summary " + (dir_ / "nope.bdf").string(), dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("nope.bdf"), std::string::npos) << r.err;
}

TEST_F(Cli, ModesOfAMasslessDeckNameTheDeckAndWriteNothing) {
  // A grounded spring with no mass anywhere: no finite mode exists. The error names the deck
  // and the fix, and no database is left.
  const fs::path deck =
      write("spring.bdf", "$ flexdyn units: length=ft mass=slug time=s force=lbf\n"
                          "GRID,1,,0.,0.,0.,,23456\nCELAS2,1,400.,1,1,0,0\n");
  const Result r =
      runFlexdyn("modes " + deck.string() + " --out db.h5 --component c --nmodes 3", dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(std::regex_search(
      r.err, std::regex("^flexdyn: error: .*spring\\.bdf: no mass on any of the 1 a-set DOFs")))
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "db.h5"));
}

TEST_F(Cli, ModesOfASingleDofDeck) {
  // data/decks/sdof_spring_mass.bdf: k = 400 lbf/ft to ground, m = 1 slug, f = sqrt(k/m)/2pi =
  // 3.1830989 Hz, the only finite mode (ARPACK cannot run on one DOF). The spring holds the
  // only rigid motion, so the component is constrained.
  const std::string deck = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/sdof_spring_mass.bdf";
  const Result r = runFlexdyn("modes " + deck + " --out db.h5 --component c --nmodes 3", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("component c (constrained)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 more held elastically (springs to ground)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("every finite mode: 1"), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\\n +1 +3\\.1830989 "))) << r.out;
}

TEST_F(Cli, ModesOptionsOutOfRangeAreUsageErrors) {
  // Checked before the deck is read: exit 2, the option named, nothing written.
  const fs::path deck =
      write("beam.bdf", "$ flexdyn units: length=m mass=kg time=s force=N\n" + kGood);
  for (const char* bad : {"--nmodes 0", "--nmodes -3", "--fmax -1", "--fmax nan", "--damping nan",
                          "--damping -0.1"}) {
    const Result r =
        runFlexdyn("modes " + deck.string() + " --out db.h5 --component c " + bad, dir_);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    const std::string option = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_NE(r.err.find("error: " + option), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "db.h5")) << bad;
  }
}
