// A planar (PS = 345) flexible station: the Figures 17-18 "T" with the planar centre member as
// the station and planar = "xy" against the same T with the generator's 3-D centre member (no
// constraints, 6 rigid-body modes, the free-free path) under the same mask, appendages and
// loads. The 3-D model is the reference: its in-plane modes are the same physics, so the system
// frequencies, the accelerations at t = 0 and the interaction loads after 0.5 s agree. A planar
// station that keeps an out-of-plane rigid coordinate, and a cantilever station, are refused.
#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "solve/CoupledSystem.hpp"
#include "solve/Scenario.hpp"
#include "solve/Simulation.hpp"
#include "solve/SimulationSetup.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/LinearAssembly.hpp"
#include "synth/ModalDatabase.hpp"
#include "synth/StationBoundary.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <memory>
#include <unistd.h>

using namespace flexdyn;
namespace fs = std::filesystem;

namespace {

synth::ComponentModes tBeamPart(fem::TBeamSpec::Part part, bool planar, int nmodes,
                                const std::string& name) {
  fem::TBeamSpec s;
  s.part = part;
  s.planar = planar;
  synth::ModeExtractionOptions o;
  o.component = name;
  o.nmodes = nmodes;
  if (part == fem::TBeamSpec::Part::Appendage) o.interfaceGrid = fem::tBeamGrids(s).appendageRoot;
  return synth::extractComponentModes(fem::readDeckText(fem::tBeamDeck(s), name + ".bdf"), o);
}

/// `text` with its one occurrence of `from` replaced.
std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  EXPECT_EQ(text.find(from, p + 1), std::string::npos) << from;
  return p == std::string::npos ? text : text.replace(p, from.size(), to);
}

const std::string kPlanarModes = "[4, 5, 6, 7, 8, 9, 10, 11, 12, 13]"; // after 3 rigid
const std::string k3dModes = "[7, 8, 9, 10, 11, 12, 13, 14, 15, 16]";  // after 6 rigid

class PlanarStationTest : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("flexdyn-planar-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    using Part = fem::TBeamSpec::Part;
    planar_ = std::make_shared<const synth::ComponentModes>(
        tBeamPart(Part::Centre, true, 13, "centre_planar"));
    full_ = std::make_shared<const synth::ComponentModes>(
        tBeamPart(Part::Centre, false, 16, "centre_3d"));
    appendage_ = std::make_shared<const synth::ComponentModes>(
        tBeamPart(Part::Appendage, true, 2, "appendage"));
    synth::ModalDatabase db =
        synth::ModalDatabase::create(dir_ / "t_beam.h5", {"ft", "slug", "s", "lbf"});
    db.writeComponent(*planar_);
    db.writeComponent(*full_);
    db.writeComponent(*appendage_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static solve::Scenario scenario(const std::string& component, const std::string& modes,
                                  const std::string& mask) {
    // The shipped Figures 17-18 scenario, with an in-plane load that also excites ty and rz
    // and a 0.5 s run.
    std::string text =
        test::slurp(fs::path(FLEXDYN_SOURCE_DIR) / "data/scenarios/fig18_t_beam.toml");
    text = replaceOnce(text, "component = \"centre\"", "component = \"" + component + "\"");
    text = replaceOnce(text, "modes = [7, 8, 9, 10, 11, 12, 13, 14, 15, 16]", "modes = " + modes);
    text = replaceOnce(text, "planar = \"xy\"", mask);
    text = replaceOnce(text, "force = [1.0, 0.0, 0.0]",
                       "force = [1.0, 0.5, 0.0]\ntorque = [0.0, 0.0, 0.3]");
    text = replaceOnce(text, "duration = 3.0", "duration = 0.5");
    text = replaceOnce(text, "output_interval = 0.001", "output_interval = 0.25");
    return solve::parseScenario(text, dir_ / "planar.toml");
  }

  /// The ScenarioError message of building `s` ("" if it builds), and its key.
  static std::pair<std::string, std::string> buildError(const solve::Scenario& s) {
    try {
      solve::buildStructure(s);
    } catch (const solve::ScenarioError& e) {
      return {e.key(), e.message()};
    }
    return {"", ""};
  }

  static fs::path dir_;
  static std::shared_ptr<const synth::ComponentModes> planar_, full_, appendage_;
};

fs::path PlanarStationTest::dir_;
std::shared_ptr<const synth::ComponentModes> PlanarStationTest::planar_;
std::shared_ptr<const synth::ComponentModes> PlanarStationTest::full_;
std::shared_ptr<const synth::ComponentModes> PlanarStationTest::appendage_;

double relativeDifference(const Eigen::Vector3d& a, const Eigen::Vector3d& ref, double scale) {
  return (a - ref).norm() / scale;
}

} // namespace

TEST_F(PlanarStationTest, TheDecksAreWhatTheComparisonNeeds) {
  EXPECT_EQ(planar_->boundary, synth::Boundary::Constrained);
  EXPECT_EQ(planar_->rigidBodyModes, 3);
  EXPECT_EQ(full_->boundary, synth::Boundary::FreeFree);
  EXPECT_EQ(full_->rigidBodyModes, 6);
  ASSERT_EQ(planar_->dofs, full_->dofs);
  // The retained modes are the same axial modes (1.000 .. 9.718 Hz, fig18_t_beam.toml).
  for (int i = 0; i < 10; ++i) {
    const Eigen::VectorXd a = planar_->shapes.col(3 + i), b = full_->shapes.col(6 + i);
    const double cosine =
        a.dot(full_->mass * b) / std::sqrt(a.dot(planar_->mass * a) * b.dot(full_->mass * b));
    EXPECT_NEAR(std::abs(cosine), 1.0, 1e-8) << "mode " << i;
    EXPECT_NEAR(planar_->frequencyHz[3 + i], full_->frequencyHz[6 + i],
                1e-8 * full_->frequencyHz[6 + i]);
  }
  EXPECT_NEAR(planar_->frequencyHz[3], 1.0, 0.005);
}

TEST_F(PlanarStationTest, PlanarStationMatchesThe3dStationWithThePlanarMask) {
  const solve::Scenario sp = scenario("centre_planar", kPlanarModes, "planar = \"xy\"");
  const solve::Scenario s3 = scenario("centre_3d", k3dModes, "planar = \"xy\"");

  // Linear assembly: the system frequencies.
  const synth::SystemModes mp = solve::buildStructure(sp).assembly.modes();
  const synth::SystemModes m3 = solve::buildStructure(s3).assembly.modes();
  EXPECT_EQ(mp.rigidBodyModes, 3);
  ASSERT_EQ(mp.frequencyHz.size(), m3.frequencyHz.size());
  ASSERT_EQ(mp.frequencyHz.size(), 3 + 10 + 2 * 2);
  for (Eigen::Index i = 3; i < mp.frequencyHz.size(); ++i)
    EXPECT_NEAR(mp.frequencyHz[i], m3.frequencyHz[i], 1e-6 * m3.frequencyHz[i]) << i;

  // Coupled system: accelerations at t = 0 and interaction loads at 0.25 s and 0.5 s.
  solve::SimulationSetup up = solve::buildSimulation(sp), u3 = solve::buildSimulation(s3);
  const solve::SimulationResult rp = solve::simulate(*up.system, up.initialState, up.options);
  const solve::SimulationResult r3 = solve::simulate(*u3.system, u3.initialState, u3.options);
  ASSERT_EQ(rp.status, solve::SimulationStatus::Success) << rp.message;
  ASSERT_EQ(r3.status, solve::SimulationStatus::Success) << r3.message;
  ASSERT_EQ(rp.snapshots.size(), 3u);
  ASSERT_EQ(r3.snapshots.size(), 3u);

  // Station mode signs are arbitrary: the sign of each planar mode against its 3-D twin.
  Eigen::VectorXd sign(10);
  for (int i = 0; i < 10; ++i)
    sign[i] = planar_->shapes.col(3 + i).dot(full_->mass * full_->shapes.col(6 + i)) > 0 ? 1 : -1;

  const Eigen::VectorXd& ap = rp.snapshots[0].acceleration;
  const Eigen::VectorXd& a3 = r3.snapshots[0].acceleration;
  ASSERT_EQ(ap.size(), a3.size());
  const double aScale = a3.cwiseAbs().maxCoeff();
  ASSERT_GT(std::abs(a3[1]), 1e-3 * aScale); // ty and rz are excited
  ASSERT_GT(std::abs(a3[5]), 1e-3 * aScale);
  for (Eigen::Index i = 0; i < ap.size(); ++i) {
    const double s = i >= 6 && i < 16 ? sign[i - 6] : 1.0;
    EXPECT_NEAR(s * ap[i], a3[i], 1e-6 * aScale) << "u'[" << i << "] at t = 0";
  }
  for (int a : {2, 3, 4}) EXPECT_EQ(ap[a], 0.0); // locked: tz rx ry

  for (std::size_t k = 0; k < rp.snapshots.size(); ++k)
    for (std::size_t j = 0; j < 2; ++j) {
      const solve::Wrench& wp = rp.snapshots[k].modalAcceleration[j];
      const solve::Wrench& w3 = r3.snapshots[k].modalAcceleration[j];
      const double scale = w3.force.norm() + w3.moment.norm();
      ASSERT_GT(scale, 1e-3);
      EXPECT_LT(relativeDifference(wp.force, w3.force, scale), 1e-6) << "t " << rp.time[k];
      EXPECT_LT(relativeDifference(wp.moment, w3.moment, scale), 1e-6) << "t " << rp.time[k];
      const solve::Wrench& dp = rp.snapshots[k].modalDisplacement[j];
      const solve::Wrench& d3 = r3.snapshots[k].modalDisplacement[j];
      EXPECT_LT(relativeDifference(dp.force, d3.force, scale), 1e-6) << "t " << rp.time[k];
      EXPECT_LT(relativeDifference(dp.moment, d3.moment, scale), 1e-6) << "t " << rp.time[k];
    }
}

TEST_F(PlanarStationTest, AnyNormalisationOfTheRigidModesIsAccepted) {
  // Phi_r need not be mass-normalised: mixed, scaled rigid modes span the same motions.
  synth::ComponentModes c = *planar_;
  Eigen::Matrix3d mix;
  mix << 3.0, 0.5, 0.0, -1.0, 0.2, 4.0, 0.0, 1.5, -0.7;
  c.shapes.leftCols(3) = (c.shapes.leftCols(3) * mix).eval();
  EXPECT_FALSE(synth::stationBoundaryProblem(c, {true, true, false, false, false, true}));
  // ... but one rigid mode fewer blocks a motion.
  c.rigidBodyModes = 2;
  EXPECT_TRUE(synth::stationBoundaryProblem(c, {true, true, false, false, false, true}));
}

TEST_F(PlanarStationTest, KeepingAnOutOfPlaneRigidCoordinateIsRefused) {
  // All six rigid coordinates: tz, rx, ry are blocked by the PS = 345 constraints.
  const auto [key, message] = buildError(scenario("centre_planar", kPlanarModes, ""));
  EXPECT_EQ(key, "station.component");
  EXPECT_NE(message.find("block the rigid motions tz, rx, ry kept by the scenario"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("planar = \"xy\""), std::string::npos) << message;
  EXPECT_NE(message.find("rigid_dofs = [\"tx\", \"ty\", \"rz\"]"), std::string::npos) << message;

  // One out-of-plane coordinate kept: only it is named.
  const auto [key1, message1] = buildError(
      scenario("centre_planar", kPlanarModes, "rigid_dofs = [\"tx\", \"ty\", \"rz\", \"rx\"]"));
  EXPECT_EQ(key1, "station.component");
  EXPECT_NE(message1.find("block the rigid motion rx kept"), std::string::npos) << message1;
  EXPECT_EQ(message1.find("tz"), std::string::npos) << message1;

  // A subset of the in-plane coordinates is fine (the report's eq. 30-36 keeps only ty).
  EXPECT_EQ(buildError(scenario("centre_planar", kPlanarModes, "rigid_dofs = [\"ty\"]")).second,
            "");

  // The linear assembly and the coupled system refuse it too, in their own error types.
  synth::StationModel st;
  st.name = "centre";
  st.component = planar_;
  st.modes = {3, 4};
  try {
    synth::LinearAssembly a(st, {});
    ADD_FAILURE() << "the linear assembly accepted it";
  } catch (const synth::AssemblyError& e) {
    EXPECT_NE(std::string(e.what()).find("station centre: component centre_planar"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("tz, rx, ry"), std::string::npos) << e.what();
  }
  try {
    solve::CoupledSystem sys(st, {}, {}, {});
    ADD_FAILURE() << "the coupled system accepted it";
  } catch (const solve::CoupledSystemError& e) {
    EXPECT_NE(std::string(e.what()).find("tz, rx, ry"), std::string::npos) << e.what();
  }
  st.rigidDofs = {true, true, false, false, false, true};
  EXPECT_NO_THROW((void)synth::LinearAssembly(st, {}));
  EXPECT_NO_THROW((void)solve::CoupledSystem(st, {}, {}, {}));
}

TEST_F(PlanarStationTest, CantileverStationIsStillRefused) {
  for (const std::string mask : {"", "planar = \"xy\"", "rigid_dofs = []"}) {
    const auto [key, message] = buildError(scenario("appendage", "[1, 2]", mask));
    EXPECT_EQ(key, "station.component") << mask;
    EXPECT_NE(message.find("cantilever modes; the station needs free-free modes"),
              std::string::npos)
        << mask << ": " << message;
  }
  synth::StationModel st;
  st.component = appendage_;
  st.rigidDofs = {false, false, false, false, false, false};
  EXPECT_THROW((void)synth::LinearAssembly(st, {}), synth::AssemblyError);
  EXPECT_THROW((void)solve::CoupledSystem(st, {}, {}, {}), solve::CoupledSystemError);
}
