// The modal geometric-stiffness invariants of a cantilever (synth/GeometricStiffnessInvariants):
// the uniform beam's centrifugal invariant gives Southwell's coefficient of its first bending
// mode, the unit loads' symmetries of a straight beam along x, the acceleration loads are the
// mass coupling -Psi^T M D, and the group round-trips through the database and is validated.
#include "synth/GeometricStiffnessInvariants.hpp"

#include "fem/DeckReader.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/ModalDatabase.hpp"

#include <filesystem>
#include <gtest/gtest.h>
#include <numbers>
#include <sstream>
#include <unistd.h>

using namespace flexdyn;
using Eigen::Index;

namespace {

/// EI = mu = L = 1 along x from grid 1 (the interface), 20 CBARs, coupled mass; flap (x-z) EI 1,
/// lead-lag EI 1.25.
struct Beam {
  fem::Model model;
  fem::StructuralMatrices g;
  fem::ConstrainedSystem a;
  synth::ComponentModes c;
  synth::GeometricStiffnessReport report;
  explicit Beam(fem::Model m) : model(std::move(m)), g(fem::assemble(model)) {}
};

Beam beam(int nmodes) {
  std::ostringstream d;
  d << "$ flexdyn units: length=m mass=kg time=s force=N\nPARAM,COUPMASS,1\n"
    << "MAT1,1,1.e5,,0.3,1.\nPBAR,1,1,1.,1.25e-5,1.e-5,1.e-5\n";
  for (int i = 0; i <= 20; ++i) d << "GRID," << i + 1 << ",," << i / 20.0 << ",0.,0.\n";
  for (int i = 1; i <= 20; ++i) d << "CBAR," << i << ",1," << i << "," << i + 1 << ",0.,1.,0.\n";
  Beam b(fem::readDeckText(d.str(), "beam.bdf"));
  synth::ModeExtractionOptions o;
  o.component = "beam";
  o.interfaceGrid = 1;
  o.nmodes = nmodes;
  b.a = synth::constrainForModes(b.model, b.g, o);
  b.c = synth::extractComponentModes(b.model, b.g, b.a, o);
  b.c.geometricStiffness = synth::geometricStiffnessInvariants(b.model, b.g, b.a, b.c, &b.report);
  return b;
}

/// Index of a load by name.
int load(const std::string& name) {
  const auto& n = synth::geometricLoadNames();
  return static_cast<int>(std::find(n.begin(), n.end(), name) - n.begin());
}

} // namespace

TEST(GeometricStiffnessInvariants, SouthwellCoefficientOfTheFirstFlapMode) {
  const Beam b = beam(6);
  const synth::GeometricStiffness& k = *b.c.geometricStiffness;
  ASSERT_EQ(k.invariants.size(), 12u);
  ASSERT_EQ(synth::geometricLoadNames().size(), 12u);
  // Mode 0 is the first flap mode (EI 1); spin about z gives the beam the tension
  // mu Omega^2 (L^2 - x^2) / 2, whose Rayleigh quotient on the non-rotating mode is 1.1933
  // (Southwell's coefficient): w^2 = w0^2 + 1.1933 Omega^2 to first order.
  const double m0 = b.c.generalizedMass[0];
  const double southwell = k.invariants[static_cast<std::size_t>(load("bzbz"))](0, 0) / m0;
  std::printf("Southwell coefficient from the bzbz invariant: %.5f; largest unit-load tension "
              "%.4f, %.3f s\n",
              southwell, b.report.maxTension, b.report.seconds);
  EXPECT_NEAR(southwell, 1.1933, 2e-3);
  // The root tension of a unit b_z^2 is mu L^2 / 2.
  EXPECT_NEAR(b.report.maxTension, 0.5, 0.5 * 0.06); // element-midpoint forces of 20 elements
  // Straight beam along x: b_y^2 pulls as b_z^2 does, b_x^2 and the cross products carry no
  // axial force, and a frame acceleration along x compresses it (d'Alembert load -m a).
  const double scale = k.invariants[static_cast<std::size_t>(load("bzbz"))].norm();
  EXPECT_LT((k.invariants[static_cast<std::size_t>(load("byby"))] -
             k.invariants[static_cast<std::size_t>(load("bzbz"))])
                .norm(),
            1e-9 * scale);
  for (const char* zero : {"bxbx", "bxby", "bybz", "bzbx", "accel_y", "accel_z"})
    EXPECT_LT(k.invariants[static_cast<std::size_t>(load(zero))].norm(), 1e-9 * scale) << zero;
  EXPECT_LT(k.invariants[static_cast<std::size_t>(load("accel_x"))](0, 0), 0.0);
  // Each invariant is symmetric.
  for (const Eigen::MatrixXd& m : k.invariants)
    EXPECT_LT((m - m.transpose()).norm(), 1e-12 * (1 + m.norm()));
}

TEST(GeometricStiffnessInvariants, AccelerationLoadsAreTheMassCoupling) {
  const Beam b = beam(8);
  const synth::GeometricStiffness& k = *b.c.geometricStiffness;
  const Eigen::MatrixXd D = synth::rigidBodyVectors(b.c.dofs, b.c.nodes, k.point);
  const Eigen::MatrixXd L = b.c.shapes.transpose() * (b.c.mass * D);
  EXPECT_LT((k.modalLoads.leftCols(6) + L).norm(), 1e-12 * L.norm());
  EXPECT_LT(k.point.norm(), 1e-15); // grid 1 at the origin
}

TEST(GeometricStiffnessInvariants, RoundTripThroughTheDatabaseAndValidation) {
  const Beam b = beam(6);
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("flexdyn_kg_" + std::to_string(::getpid()) + ".h5");
  std::filesystem::remove(file);
  {
    synth::ModalDatabase db = synth::ModalDatabase::openOrCreate(file, b.c.units);
    db.writeComponent(b.c);
  }
  {
    const synth::ModalDatabase db = synth::ModalDatabase::open(file);
    const synth::ComponentModes r = db.readComponent("beam");
    ASSERT_TRUE(r.geometricStiffness.has_value());
    const synth::GeometricStiffness &x = *b.c.geometricStiffness, &y = *r.geometricStiffness;
    ASSERT_EQ(y.invariants.size(), 12u);
    for (std::size_t p = 0; p < 12; ++p) EXPECT_EQ(x.invariants[p], y.invariants[p]) << p;
    EXPECT_EQ(x.modalLoads, y.modalLoads);
    EXPECT_EQ(x.point, y.point);
  }
  // A component without them reads back without them.
  synth::ComponentModes plain = b.c;
  plain.name = "plain";
  plain.geometricStiffness.reset();
  {
    synth::ModalDatabase db = synth::ModalDatabase::open(file);
    db.writeComponent(plain);
    EXPECT_FALSE(db.readComponent("plain").geometricStiffness.has_value());
  }
  // Wrong sizes are refused on write, naming the group.
  synth::ComponentModes bad = b.c;
  bad.name = "bad";
  bad.geometricStiffness->invariants.pop_back();
  {
    synth::ModalDatabase db = synth::ModalDatabase::open(file);
    try {
      db.writeComponent(bad);
      FAIL() << "no error";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("geometric_stiffness"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(file);
}

TEST(GeometricStiffnessInvariants, OnlyForACantilever) {
  Beam b = beam(4);
  synth::ComponentModes free = b.c;
  free.boundary = synth::Boundary::FreeFree;
  EXPECT_THROW(synth::geometricStiffnessInvariants(b.model, b.g, b.a, free),
               synth::ModeExtractionError);
}
