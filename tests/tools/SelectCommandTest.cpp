// flexdyn select end to end: the Table 2 cantilever in a database, each criterion from the
// command line, the printed table, what is written, and one-line errors that leave the
// database byte-identical.
#include "tests/synth/DenseComponent.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include "synth/ModalDatabase.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace flexdyn;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;

class SelectCommand : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-select", true);
    db_ = dir_ / "modes.h5";
    static const synth::ComponentModes beam = test::denseComponent(
        std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/table2_cantilever_planar.bdf",
        {"beam", 1, std::make_pair(41, 2), 16});
    static const synth::ComponentModes station = test::planarFreeBeam("station", 16);
    synth::ModalDatabase db = synth::ModalDatabase::create(db_, beam.units);
    db.writeComponent(beam);
    db.writeComponent(station);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& args) {
    return runFlexdyn("select " + db_.string() + " " + args, dir_);
  }

  synth::ComponentModes read(const std::string& name) {
    return synth::ModalDatabase::open(db_).readComponent(name);
  }

  /// The fixture's planar free beam as `flexdyn modes` stores it, as component 'deck':
  /// constrained (SPC 345 at every grid), its 3 rigid-body modes (tx, ty, rz) first.
  void addConstrainedDeck() {
    synth::ComponentModes c = read("station");
    c.name = "deck";
    c.boundary = synth::Boundary::Constrained;
    synth::ModalDatabase::open(db_).writeComponent(c);
  }

  /// Non-zero exit, one line "flexdyn: error: ..." matching `pattern`, database untouched.
  void expectError(const std::string& args, const std::string& pattern) {
    const std::string before = slurp(db_);
    const Result r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_TRUE(std::regex_search(r.err, std::regex("^flexdyn: error: " + pattern)))
        << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(slurp(db_) == before) << "database changed by a failed run: " << args;
    flexdyn::test::expectNoTemporaries(dir_);
  }

  fs::path dir_, db_;
};

using Modes = std::vector<std::int64_t>;

} // namespace

TEST_F(SelectCommand, MpfTargetWritesParticipationAndSelectionAndPrintsTheTable) {
  const Result r = run("--component beam --interface 1 --criterion mpf --target 0.9 "
                       "--directions y,rz");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("participation of 'beam' at grid 1"), std::string::npos) << r.out;
  for (const char* col : {"f [Hz]", "M_eq", "V_y", "m_eff,y", "MPF_y", "cum_y", "M_rz"})
    EXPECT_NE(r.out.find(col), std::string::npos) << col << "\n" << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(\n\s+1\*\s+2\s+1\.25\s+1\.95748\s+3\.06538)")))
      << r.out;
  EXPECT_NE(r.out.find("residual (rigid) 0.40395"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("selection: mpf y,rz, target 0.9, achieved 0.91921; 5 modes: 1 3 5 8 11"),
            std::string::npos)
      << r.out;
  const synth::ComponentModes c = read("beam");
  ASSERT_TRUE(c.participation && c.selection);
  EXPECT_EQ(c.selection->modes, (Modes{0, 2, 4, 7, 10}));
  EXPECT_EQ(c.selection->criterion, "mpf y,rz");
  EXPECT_DOUBLE_EQ(c.selection->target, 0.9);
  EXPECT_NEAR(c.selection->achieved, 0.91921, 1e-4);
  EXPECT_NEAR(c.participation->modalForce(0, 1), 1.957479, 1e-5);
  EXPECT_NEAR(c.participation->mpf(0, 1), 0.6131, 1e-4);
  // inspect-free check that the other component is untouched
  EXPECT_FALSE(read("station").selection);
}

TEST_F(SelectCommand, EachCriterionFromTheCommandLine) {
  struct Case {
    std::string args;
    Modes modes;
    std::string criterion;
  };
  const Case cases[] = {
      {"--threshold 0.01 --directions y", {0, 2, 4, 7, 10, 14}, "threshold mpf y"},
      {"--fmax 40", {0, 1, 2, 3, 4}, "fmax"},
      {"--modes 1,3,8", {0, 2, 7}, "list"},
      {"--nmodes 2", {0, 1}, "nmodes"},
  };
  for (const Case& k : cases) {
    const Result r = run("--component beam " + k.args); // interface: the clamped grid
    ASSERT_EQ(r.status, 0) << k.args << ": " << r.err;
    const synth::ComponentModes c = read("beam");
    ASSERT_TRUE(c.selection) << k.args;
    EXPECT_EQ(c.selection->modes, k.modes) << k.args;
    EXPECT_EQ(c.selection->criterion, k.criterion) << k.args;
  }
}

TEST_F(SelectCommand, FreeFreeGainRanking) {
  const Result r = run("--component station --forcing 11 --attach 1 --forcing-directions y "
                       "--attach-directions y --target 0.9");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("modal gain of 'station'"), std::string::npos) << r.out;
  const synth::ComponentModes c = read("station");
  ASSERT_TRUE(c.selection && c.participation);
  EXPECT_EQ(c.selection->criterion, "gain y/y");
  EXPECT_GE(c.selection->achieved, 0.9);
  EXPECT_EQ(c.selection->modes.front(), 3); // the rigid-body modes are not selected
}

TEST_F(SelectCommand, BadInputIsAOneLineErrorAndLeavesTheDatabaseAlone) {
  expectError("--component beam --interface 999 --target 0.9",
              ".*modes\\.h5: grid 999 is not in component 'beam'");
  expectError("--component beam --interface 5 --target 0.9", ".*clamped at grid 1");
  expectError("--component nosuch --interface 1", ".*no component 'nosuch' \\(components: beam, "
                                                  "station\\)");
  expectError("--component beam --target 0.99 --directions y",
              ".*target 0.99 is unreachable in y: all 16 modes give 0.93.*achievable");
  expectError("--component beam --threshold 0.99", ".*no mode has a mpf share of 0.99 in x,y,rz");
  expectError("--component beam --nmodes 40", ".*asked for 40 modes; 16 are available");
  expectError("--component beam --modes 1,99", ".*mode 99 is not selectable");
  expectError("--component beam --directions y,q", ".*unknown direction 'q'");
  expectError("--component station --interface 1 --target 0.9", ".*free-free");
}

TEST_F(SelectCommand, UsageErrorsExitNonZero) {
  const std::string before = slurp(db_);
  const Result r = run("--component beam --fmax 10 --nmodes 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("give one of"), std::string::npos) << r.err;
  EXPECT_TRUE(slurp(db_) == before);
  EXPECT_EQ(run("--help").status, 0);
}

// The users' pipeline: `flexdyn modes --normalize grid:41,2` (unit tip deflection), then select.
TEST_F(SelectCommand, FromTheModesCommandWithUnitTipNormalisation) {
  const fs::path db = dir_ / "pipeline.h5";
  const std::string modes = std::string(FLEXDYN_BINARY) + " modes " + FLEXDYN_SOURCE_DIR +
                            "/data/decks/table2_cantilever_planar.bdf --out " + db.string() +
                            " --component beam --nmodes 16 --normalize grid:41,2 -q >" +
                            (dir_ / "modes.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(modes.c_str()), 0) << slurp(dir_ / "modes.txt");
  const std::string sel = std::string(FLEXDYN_BINARY) + " select " + db.string() +
                          " --component beam --interface 1 --target 0.9 --directions y >" +
                          (dir_ / "select.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(sel.c_str()), 0) << slurp(dir_ / "select.txt");
  const synth::ComponentModes c = synth::ModalDatabase::open(db).readComponent("beam");
  ASSERT_TRUE(c.participation && c.selection);
  EXPECT_EQ(c.selection->modes, (Modes{0, 2, 4, 7, 10}));
  const double V[] = {1.957479, -1.084840, 0.636063, -0.454745, 0.353677};
  for (size_t k = 0; k < 5; ++k) {
    const auto i = static_cast<Eigen::Index>(c.selection->modes[k]);
    EXPECT_NEAR(c.participation->modalForce(i, 1), V[k], 2e-3 * std::abs(V[k])) << k;
    EXPECT_NEAR(c.generalizedMass[i], 1.25, 2e-3 * 1.25) << k;
  }
  EXPECT_NE(slurp(dir_ / "select.txt").find("residual (rigid) 0.40395"), std::string::npos)
      << slurp(dir_ / "select.txt");
}

// A constrained (planar) station has rigid-body modes and free elastic modes like a free-free
// one restricted to its plane: the modal gain ranks it, and it picks what the same beam labelled
// free-free picks.
TEST_F(SelectCommand, ConstrainedStationGainRanking) {
  addConstrainedDeck();
  const std::string gain = " --forcing 11 --attach 1 --forcing-directions y --attach-directions "
                           "y,rz --target 0.9";
  const Result r = run("--component deck" + gain);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("modal gain of 'deck'"), std::string::npos) << r.out;
  ASSERT_EQ(run("--component station" + gain).status, 0);
  const synth::ComponentModes c = read("deck"), f = read("station");
  ASSERT_TRUE(c.selection && f.selection);
  EXPECT_EQ(c.selection->criterion, "gain y/y,rz/y");
  EXPECT_GE(c.selection->achieved, 0.9);
  EXPECT_EQ(c.selection->modes, f.selection->modes);
  EXPECT_GE(c.selection->modes.front(), 3);
}

// The rigid-body modes of a constrained component are never ranked or selected.
TEST_F(SelectCommand, ConstrainedStationNeverSelectsRigidBodyModes) {
  addConstrainedDeck();
  struct Case {
    std::string args;
    Modes modes;
  };
  const Case cases[] = {
      {"--fmax 40", {3, 4, 5, 6}}, // 0, 0, 0 (rigid), 12.7, 17.9 (axial), 35.1, 35.9 (axial) Hz
      {"--nmodes 2", {3, 4}},
      {"--modes 4,6", {3, 5}},
  };
  for (const Case& k : cases) {
    const Result r = run("--component deck --interface 1 " + k.args);
    ASSERT_EQ(r.status, 0) << k.args << ": " << r.err;
    const synth::ComponentModes c = read("deck");
    ASSERT_TRUE(c.selection) << k.args;
    EXPECT_EQ(c.selection->modes, k.modes) << k.args;
  }
  expectError("--component deck --interface 1 --modes 1,4",
              ".*mode 1 is not selectable \\(modes 4\\.\\.16, rigid-body modes excluded\\)");
  // ty carries all of the y mass: MPF does not rank the elastic modes.
  expectError("--component deck --interface 1 --target 0.9 --directions y",
              ".*component 'deck' is constrained: its 3 rigid-body modes carry .*y");
  expectError("--component deck --interface 1 --threshold 0.01",
              ".*component 'deck' is constrained: its 3 rigid-body modes carry");
  // A cantilever has no rigid-body modes: the modal gain of a free station does not apply.
  expectError("--component beam --forcing 41 --attach 1", ".*component 'beam' is a cantilever");
}

// The users' pipeline for a planar station: mesh, modes (constrained, 3 rigid-body modes), select
// by modal gain; the same modes as the fixture's free-free-labelled copy of the same beam.
TEST_F(SelectCommand, PlanarStationFromTheModesCommand) {
  const fs::path db = dir_ / "planar.h5";
  ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
      {"mesh beam --free --planar --elements 20 --out planar.bdf",
       "modes planar.bdf --out " + db.string() + " --component deck --nmodes 16 -q",
       "select " + db.string() +
           " --component deck --forcing 11 --attach 1 --forcing-directions y "
           "--attach-directions y --target 0.9"},
      dir_));
  ASSERT_EQ(run("--component station --forcing 11 --attach 1 --forcing-directions y "
                "--attach-directions y --target 0.9")
                .status,
            0);
  const synth::ComponentModes c = synth::ModalDatabase::open(db).readComponent("deck");
  EXPECT_EQ(c.boundary, synth::Boundary::Constrained);
  EXPECT_EQ(c.rigidBodyModes, 3);
  ASSERT_TRUE(c.selection);
  EXPECT_EQ(c.selection->criterion, "gain y/y");
  EXPECT_EQ(c.selection->modes, read("station").selection->modes);
  EXPECT_GE(c.selection->modes.front(), 3);
}
