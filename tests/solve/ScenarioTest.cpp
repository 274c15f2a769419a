// Scenario file, structural part: a good file reads and builds; every bad key, type or value is
// reported with file:line:column and the key.
#include "solve/Scenario.hpp"
#include "solve/SweepDefinition.hpp"
#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/ModalDatabase.hpp"

#include "ScenarioErrors.hpp"

#include <filesystem>
#include <gtest/gtest.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace flexdyn;

namespace {

synth::ComponentModes beamModes(bool cantilever, int elements, int nmodes,
                                const std::string& name) {
  fem::UniformBeamSpec s;
  s.elements = elements;
  s.boundary = fem::UniformBeamSpec::Boundary::Free;
  synth::ModeExtractionOptions o;
  o.component = name;
  o.nmodes = nmodes;
  if (cantilever) o.interfaceGrid = 1;
  return synth::extractComponentModes(fem::readDeckText(fem::uniformBeamDeck(s), name + ".bdf"), o);
}

const std::string kGood = R"([units]
length = "ft"
mass = "slug"
time = "s"
force = "lbf"

[station]
name = "core"
database = "station.h5"
component = "core"
modes = "all"

[[appendage]]
name = "arm"
database = "arm.h5"
component = "beam"
attach_grid = 3
orientation = { axis = [0.0, 0.0, 1.0], angle_deg = 90.0 }
hinge_axes = [[0.0, 0.0, 2.0]]
modes = [1, 2]

[load]
grid = 5
direction = [0.0, 3.0, 0.0]
magnitude = 2.0
)";

class ScenarioTest : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("flexdyn-scenario-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const synth::Units u{"ft", "slug", "s", "lbf"};
    synth::ModalDatabase::create(dir_ / "station.h5", u)
        .writeComponent(beamModes(false, 4, 16, "core")); // grids 1..5, free-free
    synth::ModalDatabase::create(dir_ / "arm.h5", u)
        .writeComponent(beamModes(true, 6, 6, "beam")); // grids 1..7, cantilever at 1
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string replace(const std::string& text, const std::string& from,
                             const std::string& to) {
    return test::replaced(text, from, to);
  }

  /// Reads and builds `text`; expects a ScenarioError at the first occurrence of `at` (line and
  /// column of its first character), for `key`, with `message` in it.
  void expectError(const std::string& text, const std::string& key, const std::string& at,
                   const std::string& message) {
    const fs::path file = dir_ / "case.toml";
    test::expectScenarioError([&] { solve::buildStructure(solve::parseScenario(text, file)); },
                              text, file.string(), key, at, message);
  }

  static fs::path dir_;
};

fs::path ScenarioTest::dir_;

} // namespace

TEST_F(ScenarioTest, GoodScenarioReadsAndBuilds) {
  const solve::Scenario s = solve::parseScenario(kGood, dir_ / "case.toml");
  EXPECT_EQ(s.units, (synth::Units{"ft", "slug", "s", "lbf"}));
  ASSERT_TRUE(s.station.flexible);
  EXPECT_EQ(s.station.flexible->database, dir_ / "station.h5");
  EXPECT_EQ(s.station.flexible->modes.kind, solve::ModeChoice::Kind::All);
  ASSERT_EQ(s.appendages.size(), 1u);
  const solve::AppendageSpec& a = s.appendages[0];
  EXPECT_EQ(a.attachGrid, 3);
  EXPECT_LT((a.orientation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  ASSERT_EQ(a.hingeAxes.size(), 1u);
  EXPECT_LT((a.hingeAxes[0] - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_EQ(a.ref.modes.numbers, (std::vector<std::int64_t>{1, 2}));
  ASSERT_TRUE(s.load);
  EXPECT_LT((s.load->force() - Eigen::Vector3d(0, 2, 0)).norm(), 1e-15);

  const solve::Structure st = solve::buildStructure(s);
  EXPECT_EQ(st.assembly.rigidCount(), 6);
  EXPECT_EQ(st.assembly.stationModeCount(), 10); // 16 modes, 6 of them rigid-body modes
  EXPECT_EQ(st.assembly.appendageModeCount(0), 2);
  ASSERT_TRUE(st.load);
  EXPECT_DOUBLE_EQ((*st.load)[1], 2.0); // the resultant on ty
  EXPECT_EQ(st.assembly.modes().rigidBodyModes, 6);
}

TEST_F(ScenarioTest, RigidMasslessAndPlanarStations) {
  std::string text =
      replace(kGood, "database = \"station.h5\"\ncomponent = \"core\"\nmodes = \"all\"",
              "mass = 0.0\nplanar = \"xy\"");
  text = replace(text, "attach_grid = 3", "attach_point = [1.0, 0.0, 0.0]");
  text = replace(text, "grid = 5", "point = [0.0, 0.0, 0.0]");
  const solve::Structure st = solve::buildStructure(solve::parseScenario(text, dir_ / "c.toml"));
  EXPECT_EQ(st.assembly.rigidCount(), 3); // tx ty rz
  EXPECT_EQ(st.assembly.coordinates()[2].label, "rz");
  const std::string rigid =
      replace(replace(text, "planar = \"xy\"", "rigid_dofs = [\"ty\"]"), "mass = 0.0",
              "mass = 5.0\ncg = [0.0, 0.1, 0.0]\n"
              "inertia = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], "
              "[0.0, 0.0, 2.5]]");
  const solve::Structure r = solve::buildStructure(solve::parseScenario(rigid, dir_ / "c.toml"));
  EXPECT_EQ(r.assembly.rigidCount(), 1);
}

// Every shipped scenario reads, and every shipped sweep (*_sweep.toml, docs/sweep.md) reads with
// its base scenario.
TEST_F(ScenarioTest, ShippedScenariosRead) {
  for (const auto& e : fs::directory_iterator(fs::path(FLEXDYN_SOURCE_DIR) / "data/scenarios"))
    if (e.path().extension() == ".toml") {
      if (e.path().stem().string().ends_with("_sweep"))
        EXPECT_NO_THROW(solve::readSweep(e.path())) << e.path();
      else
        EXPECT_NO_THROW(solve::readScenario(e.path())) << e.path();
    }
}

TEST_F(ScenarioTest, UnknownKey) {
  expectError(replace(kGood, "modes = [1, 2]", "modes = [1, 2]\ncolour = \"red\""),
              "appendage[1].colour", "colour", "unknown key");
  expectError(kGood + "\n[integration]\nstep = 1\n", "integration", "integration", "unknown key");
}

TEST_F(ScenarioTest, WrongTypes) {
  expectError(replace(kGood, "magnitude = 2.0", "magnitude = \"big\""), "load.magnitude", "\"big\"",
              "expected a number");
  expectError(replace(kGood, "attach_grid = 3", "attach_grid = 3.5"), "appendage[1].attach_grid",
              "3.5", "expected an integer");
  expectError(replace(kGood, "direction = [0.0, 3.0, 0.0]", "direction = [0.0, 3.0]"),
              "load.direction", "[0.0, 3.0]", "array of 3");
  expectError(replace(kGood, "modes = [1, 2]", "modes = [1, \"two\"]"), "appendage[1].modes[2]",
              "\"two\"", "expected an integer");
}

TEST_F(ScenarioTest, SyntaxError) {
  expectError(replace(kGood, "magnitude = 2.0", "magnitude = = 2.0"), "", "= 2.0", "");
}

TEST_F(ScenarioTest, MissingDatabaseAndComponent) {
  expectError(replace(kGood, "\"arm.h5\"", "\"nope.h5\""), "appendage[1].database", "\"nope.h5\"",
              "no such database");
  expectError(replace(kGood, "component = \"beam\"", "component = \"boom\""),
              "appendage[1].component", "\"boom\"", "no component 'boom'");
  expectError(
      replace(kGood, "\"station.h5\"\ncomponent = \"core\"", "\"arm.h5\"\ncomponent = \"beam\""),
      "station.component", "\"beam\"", "free-free");
  expectError(
      replace(kGood, "\"arm.h5\"\ncomponent = \"beam\"", "\"station.h5\"\ncomponent = \"core\""),
      "appendage[1].component", "\"core\"\nattach", "cantilever");
}

TEST_F(ScenarioTest, GridsNotInTheModel) {
  expectError(replace(kGood, "attach_grid = 3", "attach_grid = 99"), "appendage[1].attach_grid",
              "99", "grid 99 is not in station component core");
  expectError(replace(kGood, "grid = 5", "grid = 77"), "load.grid", "77", "grid 77 is not in");
}

TEST_F(ScenarioTest, BadValues) {
  expectError(replace(kGood, "[[0.0, 0.0, 2.0]]", "[[0.0, 0.0, 0.0]]"),
              "appendage[1].hinge_axes[1]", "[0.0, 0.0, 0.0]]", "zero-length hinge axis");
  expectError(replace(kGood, "[[0.0, 0.0, 2.0]]", "[[0.0, 0.0, 2.0], [0.0, 0.0, -1.0]]"),
              "appendage[1].hinge_axes[2]", "[0.0, 0.0, -1.0]", "parallel");
  expectError(replace(kGood, "{ axis = [0.0, 0.0, 1.0], angle_deg = 90.0 }",
                      "{ matrix = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]] }"),
              "appendage[1].orientation.matrix", "[[1.0, 0.0, 0.0]", "reflection");
  expectError(replace(kGood, "modes = [1, 2]", "modes = [1, 99]"), "appendage[1].modes", "[1, 99]",
              "mode 99 is not among the 6 modes");
  expectError(replace(kGood, "modes = [1, 2]", "modes = \"selected\""), "appendage[1].modes",
              "\"selected\"", "no stored selection");
  expectError(replace(kGood, "modes = \"all\"", "modes = [2]"), "station.modes", "[2]",
              "rigid-body mode");
  expectError(replace(kGood, "modes = \"all\"", "modes = \"all\"\nplanar = \"xq\""),
              "station.planar", "\"xq\"", "expected \"xy\", \"yz\" or \"zx\"");
  expectError(replace(kGood, "modes = \"all\"", "modes = \"all\"\nmass = 1.0"), "station.mass",
              "1.0\n", "not both");
  expectError(replace(kGood, "direction = [0.0, 3.0, 0.0]", "direction = [0.0, 0.0, 0.0]"),
              "load.direction", "[0.0, 0.0, 0.0]", "zero-length");
  const std::string second =
      kGood.substr(kGood.find("[[appendage]]"), kGood.find("[load]") - kGood.find("[[appendage]]"));
  expectError(replace(kGood, "[load]", replace(second, "\"arm\"", "\"arm\" # again") + "[load]"),
              "appendage[2].name", "\"arm\" # again", "duplicate appendage name");
}

TEST_F(ScenarioTest, UnitsThatDisagreeWithTheDatabase) {
  expectError(replace(kGood, "length = \"ft\"", "length = \"m\""), "station.database",
              "\"station.h5\"", "units disagree");
}

TEST_F(ScenarioTest, MissingSections) {
  expectError(replace(kGood, "[units]", "[unit]"), "units", "[unit]", "missing");
  try {
    solve::readScenario(dir_ / "does-not-exist.toml");
    ADD_FAILURE();
  } catch (const solve::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos);
  }
}
