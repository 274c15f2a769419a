// Deck -> component modes, end to end: uniform beams against the closed forms (beta L roots),
// eigen residuals and M-orthonormality, the Sturm count, repeated pairs, free-free rigid-body
// modes, a mechanism, unit-tip normalisation and an HDF5 round trip.
#include "synth/ComponentModeBuilder.hpp"
#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "synth/ModalDatabase.hpp"
#include "synth/StationBoundary.hpp"

#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>

using namespace flexdyn;
using Eigen::Index;
using Eigen::MatrixXd;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Roots of cos(bL) cosh(bL) = -1 (cantilever) and = +1 (free-free, elastic).
constexpr double kCantilever[] = {1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349,
                                  14.1371683910};
constexpr double kFree[] = {4.7300407449, 7.8532046241, 10.9956078380, 14.1371654913,
                            17.2787596574};

fem::Model beam(int elements, fem::UniformBeamSpec::Boundary b, bool planar, double ratioI2,
                double area = 1000.0) {
  fem::UniformBeamSpec s;
  s.elements = elements;
  s.boundary = b;
  s.planar = planar;
  s.ratioI2 = ratioI2;
  s.area = area; // large A puts the axial modes far above the bending ones
  return fem::readDeckText(fem::uniformBeamDeck(s), "beam.bdf");
}

/// A free-free steel lattice of 3 x 2 x 2 bays, grid 1 at the origin.
std::string frameDeck() {
  fem::LatticeSpec s;
  s.nx = 3;
  s.ny = 2;
  s.nz = 2;
  return fem::latticeDeck(s);
}

/// The `nmodes` lowest modes of the deck's own constraints.
synth::ComponentModes lowestModes(const fem::Model& model, int nmodes,
                                  synth::ModeExtractionReport* report) {
  synth::ModeExtractionOptions o;
  o.component = "c";
  o.nmodes = nmodes;
  return synth::extractComponentModes(model, o, report);
}

/// Closed form for the report's beam: w = (bL)^2 sqrt(EI / (m L^4)), and EI was set so that
/// the first cantilever root gives f1 = 2 Hz: f_n = 2 (bL_n / bL_1)^2.
double beamHz(double betaL) {
  return 2.0 * std::pow(betaL / kCantilever[0], 2);
}

/// Eigen residual and M-orthonormality over the a-set (the stored shapes are g-set, basic =
/// CD here).
void expectEigenProperties(const fem::Model& model, const synth::ComponentModes& c,
                           const std::optional<int>& clamp = std::nullopt) {
  const fem::StructuralMatrices g = fem::assemble(model);
  fem::ConstraintOptions co;
  if (clamp) co.clampedGrids.push_back(*clamp);
  const fem::ConstrainedSystem a = fem::applyConstraints(model, g, co);
  MatrixXd Pa(a.dofs.size(), c.shapes.cols());
  for (size_t i = 0; i < a.dofs.size(); ++i)
    Pa.row(static_cast<Index>(i)) = c.shapes.row(g.dofs.index(a.dofs[i].grid, a.dofs[i].component));
  const MatrixXd G = Pa.transpose() * (a.M * Pa);
  for (Index j = 0; j < c.shapes.cols(); ++j) {
    const double w2 = std::pow(2 * kPi * c.frequencyHz[j], 2);
    const Eigen::VectorXd Kp = a.K * Pa.col(j), Mp = a.M * Pa.col(j);
    if (j >= c.rigidBodyModes) {
      // ||K phi - w^2 M phi|| / ||K phi|| < 1e-8, or twice the double-precision floor
      // eps || |K||phi| + w^2 |M||phi| || / ||K phi|| where that is larger (about 4e-8 for the
      // fundamental of a 100-element cantilever: see docs/validation.md).
      const Eigen::VectorXd p = Pa.col(j).cwiseAbs();
      const double floor = 1.1102230246251565e-16 *
                           (a.K.cwiseAbs() * p + w2 * (a.M.cwiseAbs() * p)).norm() / Kp.norm();
      EXPECT_LT((Kp - w2 * Mp).norm() / Kp.norm(), std::max(1e-8, 2 * floor)) << "mode " << j + 1;
    } else {
      EXPECT_LT(Kp.norm(), 1e-9 * Mp.norm() * std::pow(2 * kPi * c.frequencyHz.tail(1)[0], 2))
          << "rigid mode " << j + 1;
    }
  }
  // Mass normalisation: Phi^T M Phi = I.
  EXPECT_LT((G - MatrixXd::Identity(G.rows(), G.cols())).norm(), 1e-10);
}

} // namespace

/// Modes whose T2 (bending) content exceeds their T1 (axial) content.
std::vector<double> bendingHz(const synth::ComponentModes& c) {
  std::vector<double> f;
  for (Index j = c.rigidBodyModes; j < c.shapes.cols(); ++j) {
    double axial = 0, bending = 0;
    for (size_t i = 0; i < c.dofs.size(); ++i) {
      const double v = c.shapes(static_cast<Index>(i), j);
      if (c.dofs[i].component == 1) axial += v * v;
      if (c.dofs[i].component == 2) bending += v * v;
    }
    if (bending > axial) f.push_back(c.frequencyHz[j]);
  }
  return f;
}

TEST(ComponentModeBuilder, CantileverBeamMatchesBetaLRoots) {
  // A = 1 ft^2: the axial modes (8.9, 26.8, ... Hz) interleave and are told apart by shape.
  const fem::Model model = beam(100, fem::UniformBeamSpec::Boundary::Cantilever, true, 1.0, 1.0);
  synth::ModeExtractionOptions o;
  o.component = "cantilever";
  o.fmax = 120.0;
  const synth::ComponentModes c = synth::extractComponentModes(model, o);
  EXPECT_EQ(c.boundary, synth::Boundary::Cantilever);
  ASSERT_TRUE(c.interfaceGrid);
  EXPECT_EQ(*c.interfaceGrid, 1);
  EXPECT_EQ(c.rigidBodyModes, 0);
  const std::vector<double> f = bendingHz(c);
  ASSERT_EQ(f.size(), 5u);
  for (int n = 0; n < 5; ++n)
    EXPECT_NEAR(f[n], beamHz(kCantilever[n]), 1e-3 * beamHz(kCantilever[n]));
  expectEigenProperties(model, c);
  EXPECT_NEAR(c.rigid.mass, 5.0, 1e-9);
}

TEST(ComponentModeBuilder, FreeFreeBeamHasRigidModesFirstThenBetaLRoots) {
  const fem::Model model = beam(100, fem::UniformBeamSpec::Boundary::Free, true, 1.0);
  synth::ModeExtractionOptions o;
  o.component = "free";
  o.nmodes = 8; // planar: 3 rigid motions (x, y, rz), then 5 bending modes
  synth::ModeExtractionReport rep;
  const synth::ComponentModes c = synth::extractComponentModes(model, o, &rep);
  EXPECT_EQ(c.boundary, synth::Boundary::Constrained); // out-of-plane SPCs on every grid
  EXPECT_EQ(rep.rigidBodyMotions, 3);
  ASSERT_EQ(c.frequencyHz.size(), 8);
  for (int n = 0; n < 5; ++n)
    EXPECT_NEAR(c.frequencyHz[3 + n], beamHz(kFree[n]), 1e-3 * beamHz(kFree[n]));
  EXPECT_LT(rep.solve.eigenvalues.head(3).cwiseAbs().maxCoeff(),
            1e-8 * rep.solve.eigenvalues[3]); // found, well below 1e-4 of f_1 (in w^2)
  expectEigenProperties(model, c);
}

TEST(ComponentModeBuilder, NmodesBeyondTheMassRankGivesEveryFiniteMode) {
  // A lumped planar free beam of 8 elements: a-set T1, T2, R3 on 9 grids (27 DOFs), mass on the
  // 18 translations only, so 18 finite modes (3 rigid). --nmodes 18 and 100 both return all 18
  // and say so; 17 does not. The top mode against the Sturm count and the eigen residual.
  fem::UniformBeamSpec s;
  s.elements = 8;
  s.boundary = fem::UniformBeamSpec::Boundary::Free;
  s.planar = true;
  s.coupledMass = false;
  const fem::Model model = fem::readDeckText(fem::uniformBeamDeck(s), "lumped.bdf");
  for (int n : {17, 18, 100}) {
    synth::ModeExtractionOptions o;
    o.component = "lumped";
    o.nmodes = n;
    synth::ModeExtractionReport rep;
    const synth::ComponentModes c = synth::extractComponentModes(model, o, &rep);
    EXPECT_EQ(rep.aDofs, 27);
    EXPECT_EQ(rep.everyMode, n >= 18) << n;
    ASSERT_EQ(c.frequencyHz.size(), std::min(n, 18)) << n;
    EXPECT_EQ(rep.solve.sturmCount, std::min(n, 18)) << n;
    EXPECT_EQ(c.rigidBodyModes, 3);
    expectEigenProperties(model, c);
  }
  synth::ModeExtractionOptions none;
  none.component = "lumped";
  none.nmodes = 0;
  EXPECT_THROW(synth::extractComponentModes(model, none), synth::ModeExtractionError);
}

TEST(ComponentModeBuilder, FreeFreeFrameSixRigidModes) {
  const fem::Model model = fem::readDeckText(frameDeck(), "frame.bdf");
  synth::ModeExtractionReport rep;
  const synth::ComponentModes c = lowestModes(model, 12, &rep);
  EXPECT_EQ(c.boundary, synth::Boundary::FreeFree);
  EXPECT_EQ(c.rigidBodyModes, 6);
  EXPECT_LT(rep.rigidResidual, 1e-12);
  // The solver's own zero modes are below 1e-4 of the first elastic frequency.
  const Eigen::VectorXd f = rep.solve.frequenciesHz.cwiseAbs();
  EXPECT_LT(f.head(6).maxCoeff(), 1e-4 * f[6]);
  EXPECT_GT(c.frequencyHz[6], 0.0);
  expectEigenProperties(model, c);
  // Rigid properties from M: total mass of the steel lattice.
  EXPECT_GT(c.rigid.mass, 0.0);
}

TEST(ComponentModeBuilder, SpringsToGroundMakeAConstrainedComponent) {
  // The free-free lattice on one grounded axial spring (CELAS2, G2 blank) and no SPC: five rigid
  // motions are left, tx is held elastically, so the component is not free-free and cannot
  // float as a station keeping tx.
  std::string deck = frameDeck();
  deck.insert(deck.rfind("ENDDATA"), "CELAS2,9001,1.0E6,1,1\n");
  const fem::Model model = fem::readDeckText(deck, "sprung.bdf");
  synth::ModeExtractionReport rep;
  const synth::ComponentModes c = lowestModes(model, 8, &rep);
  EXPECT_EQ(c.boundary, synth::Boundary::Constrained);
  EXPECT_EQ(rep.rigidBodyMotions, 5);
  EXPECT_EQ(rep.groundedRigidMotions, 1);
  EXPECT_EQ(c.rigidBodyModes, 5);
  expectEigenProperties(model, c);
  const auto problem = synth::stationBoundaryProblem(c, {true, true, true, true, true, true});
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("block the rigid motion tx"), std::string::npos) << *problem;
  EXPECT_FALSE(synth::stationBoundaryProblem(c, {false, true, true, true, true, true}));
}

TEST(ComponentModeBuilder, SpringRateZeroOrNegative) {
  // data/decks/sdof_spring_mass.bdf with the spring's rate changed. Rate 0: the mass is free
  // along x, one rigid-body mode. Negative rates: an unstable structure, named, whether the
  // eigenvalue is found (-1e-6) or lies far below every shift tried (-5e3).
  const auto deck = [](const std::string& rate) {
    return fem::readDeckText("$ flexdyn units: length=ft mass=slug time=s force=lbf\n"
                             "GRID,1,,0.,0.,0.,,23456\nCELAS2,1," +
                                 rate + ",1,1,0,0\nCONM2,2,1,,1.0\n",
                             "sdof.bdf");
  };
  synth::ModeExtractionReport rep;
  const synth::ComponentModes free = lowestModes(deck("0."), 3, &rep);
  EXPECT_EQ(rep.rigidBodyMotions, 1);
  EXPECT_EQ(rep.groundedRigidMotions, 0);
  ASSERT_EQ(free.frequencyHz.size(), 1);
  EXPECT_EQ(free.rigidBodyModes, 1);
  EXPECT_EQ(free.frequencyHz[0], 0.0);
  EXPECT_EQ(rep.maxBackwardError, 0.0);
  for (const char* rate : {"-1.E-6", "-5.E3"}) {
    try {
      lowestModes(deck(rate), 3, nullptr);
      ADD_FAILURE() << rate;
    } catch (const synth::ModeExtractionError& e) {
      EXPECT_NE(std::string(e.what()).find("K is not positive semi-definite"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos) << e.what();
    }
  }
}

TEST(ComponentModeBuilder, SquareSectionRepeatedPairsAreResolved) {
  const fem::Model model = beam(60, fem::UniformBeamSpec::Boundary::Cantilever, false, 1.0);
  synth::ModeExtractionOptions o;
  o.component = "square";
  o.nmodes = 6;
  const synth::ComponentModes c = synth::extractComponentModes(model, o);
  ASSERT_EQ(c.frequencyHz.size(), 6);
  for (int p = 0; p < 3; ++p) { // bending pairs in the two planes; torsion is far above
    EXPECT_NEAR(c.frequencyHz[2 * p], c.frequencyHz[2 * p + 1], 1e-8 * c.frequencyHz[2 * p]);
    EXPECT_NEAR(c.frequencyHz[2 * p], beamHz(kCantilever[p]), 2e-3 * beamHz(kCantilever[p]));
  }
  expectEigenProperties(model, c); // M-orthonormal within each pair
}

TEST(ComponentModeBuilder, SturmCountEqualsModesBelowFmax) {
  const fem::Model model = beam(40, fem::UniformBeamSpec::Boundary::Cantilever, false, 2.0);
  synth::ModeExtractionOptions o;
  o.component = "c";
  o.fmax = 60.0;
  const synth::ComponentModes c = synth::extractComponentModes(model, o);
  ASSERT_TRUE(c.sturmCount);
  EXPECT_EQ(*c.sturmCount, c.frequencyHz.size());
  EXPECT_LT(c.frequencyHz.maxCoeff(), 60.0);
  // Bending in plane 1 (2, 12.5, 35.1 Hz) and plane 2 (I2 = 2 I1: x sqrt 2): 6 below 60 Hz.
  EXPECT_EQ(c.frequencyHz.size(), 6);
}

TEST(ComponentModeBuilder, UnitTipNormalisationGivesQuarterMass) {
  // For every cantilever mode of a uniform beam, int m phi^2 dx / phi(L)^2 = M / 4 (Table 2:
  // M_eq = 1.25 slug for M = 5 slug).
  const fem::Model model = beam(100, fem::UniformBeamSpec::Boundary::Cantilever, true, 1.0);
  synth::ModeExtractionOptions o; // A = 1000: the first five modes are all bending
  o.component = "tip";
  o.nmodes = 5;
  o.normalization = "grid:101,2";
  const synth::ComponentModes c = synth::extractComponentModes(model, o);
  for (Index j = 0; j < 5; ++j) EXPECT_NEAR(c.generalizedMass[j], 1.25, 2e-3) << j;
  const Index tip = 6 * 100 + 1; // grid 101, T2
  for (Index j = 0; j < 5; ++j) EXPECT_NEAR(c.shapes(tip, j), 1.0, 1e-12);
}

/// Two free aluminium beams of 1 m, 10 CBARs each, along x: grids 1-11 and 12-22, with grids
/// 11 and 12 coincident (to be joined), coupled mass.
std::string twoFreeBeams() {
  std::string deck = "$ flexdyn units: length=m mass=kg time=s force=N\nPARAM,COUPMASS,1\n"
                     "MAT1,1,7.0E10,,0.3,2700.\nPBAR,1,1,0.01,2.0E-5,3.0E-5,1.0E-5\n";
  for (int i = 0; i <= 10; ++i)
    deck += "GRID," + std::to_string(i + 1) + ",," + std::to_string(0.1 * i) + ",0.,0.\n";
  for (int i = 0; i <= 10; ++i)
    deck += "GRID," + std::to_string(i + 12) + ",," + std::to_string(1.0 + 0.1 * i) + ",0.,0.\n";
  for (int i = 0; i < 10; ++i)
    deck += "CBAR," + std::to_string(i + 1) + ",1," + std::to_string(i + 1) + "," +
            std::to_string(i + 2) + ",0.,1.,0.\n";
  for (int i = 0; i < 10; ++i)
    deck += "CBAR," + std::to_string(i + 21) + ",1," + std::to_string(i + 12) + "," +
            std::to_string(i + 13) + ",0.,1.,0.\n";
  return deck;
}

TEST(ComponentModeBuilder, MechanismIsReportedWithItsDofs) {
  // Two free beams joined at coincident grids 11/12 by an RBE2 on translations only: a hinge
  // free in all three rotations adds three zero modes beyond the six rigid-body motions.
  std::string deck = twoFreeBeams();
  deck += "RBE2,99,11,123,12\n";
  const fem::Model model = fem::readDeckText(deck, "hinge.bdf");
  synth::ModeExtractionOptions o;
  o.component = "hinged";
  o.nmodes = 12;
  try {
    synth::extractComponentModes(model, o);
    FAIL() << "expected a mechanism";
  } catch (const synth::ModeExtractionError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("mechanism: 9 zero-frequency modes"), std::string::npos) << m;
    EXPECT_NE(m.find("6 rigid-body motions"), std::string::npos) << m;
    EXPECT_NE(m.find(" C4"), std::string::npos) << m; // the relative twist
  }
  // With lumped mass the twist about the beams' own axis has neither stiffness nor mass:
  // K - sigma M is singular even for sigma < 0, and the message says why.
  const std::string lumped = deck.substr(0, deck.find("PARAM")) + deck.substr(deck.find("MAT1"));
  try {
    synth::extractComponentModes(fem::readDeckText(lumped, "lumped.bdf"), o);
    FAIL() << "expected a massless mechanism";
  } catch (const synth::ModeExtractionError& e) {
    EXPECT_NE(std::string(e.what()).find("neither stiffness nor mass"), std::string::npos)
        << e.what();
  }
}

TEST(ComponentModeBuilder, RoundTripThroughTheDatabase) {
  const fem::Model model = beam(20, fem::UniformBeamSpec::Boundary::Cantilever, false, 1.5);
  synth::ModeExtractionOptions o;
  o.component = "rt";
  o.nmodes = 4;
  o.damping = 0.002;
  const synth::ComponentModes c = synth::extractComponentModes(model, o);
  const auto path = std::filesystem::temp_directory_path() /
                    ("flexdyn-builder-" + std::to_string(::getpid()) + ".h5");
  std::filesystem::remove(path);
  {
    synth::ModalDatabase db = synth::ModalDatabase::create(path, c.units);
    db.writeComponent(c);
  }
  const synth::ComponentModes r = synth::ModalDatabase::open(path).readComponent("rt");
  std::filesystem::remove(path);
  EXPECT_EQ(r.frequencyHz, c.frequencyHz);
  EXPECT_EQ(r.shapes, c.shapes);
  EXPECT_EQ((r.mass - c.mass).norm(), 0.0);
  EXPECT_EQ(r.damping, c.damping);
  EXPECT_EQ(r.interfaceGrid, c.interfaceGrid);
  EXPECT_EQ(r.units, c.units);
}

// Symmetry conditions through SPC sets: half of a free-free 10-ft beam (x = 0..5 ft, the
// symmetry plane at grid 1). Symmetric: slope and axial motion zero at the plane (SPC 16);
// antisymmetric: deflection zero (SPC 2). Their bending modes are the full free beam's
// alternate roots: symmetric 4.730, 10.996, 17.279; antisymmetric 7.853, 14.137.
TEST(ComponentModeBuilder, SymmetricAndAntisymmetricSpcSets) {
  fem::UniformBeamSpec s;
  s.elements = 50;
  s.length = 5.0;
  s.mass = 2.5;         // same mass per length as the 10-ft, 5-slug beam
  s.cantileverF1 = 8.0; // same EI: f1 scales with 1/L^2 at fixed EI and m
  s.boundary = fem::UniformBeamSpec::Boundary::Free;
  s.planar = true;
  s.area = 1000.0;
  std::string deck = fem::uniformBeamDeck(s);
  deck.replace(deck.find("ENDDATA"), 7, "SPC1,1,16,1\nSPC1,2,2,1\nENDDATA");
  const fem::Model model = fem::readDeckText(deck, "half.bdf");
  synth::ModeExtractionOptions o;
  o.component = "half";
  o.fmax = 200.0;
  struct Case {
    int spc;
    int rigid;
    std::vector<double> roots;
  };
  for (const Case& k :
       {Case{1, 1, {kFree[0], kFree[2], kFree[4]}}, Case{2, 2, {kFree[1], kFree[3]}}}) {
    o.spcSet = k.spc;
    const synth::ComponentModes c = synth::extractComponentModes(model, o);
    EXPECT_EQ(c.boundary, synth::Boundary::Constrained);
    EXPECT_EQ(c.rigidBodyModes, k.rigid) << "SPC " << k.spc;
    const std::vector<double> f = bendingHz(c);
    ASSERT_EQ(f.size(), k.roots.size()) << "SPC " << k.spc;
    for (size_t n = 0; n < f.size(); ++n)
      EXPECT_NEAR(f[n], beamHz(k.roots[n]), 1e-3 * beamHz(k.roots[n])) << "SPC " << k.spc;
  }
}

// Without --nmodes/--fmax/--band the deck's METHOD = n selects its EIGRL (here ND = 6).
TEST(ComponentModeBuilder, EigrlInTheDeckSuppliesTheRequest) {
  const fem::Model model =
      fem::readDeck(std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/table2_cantilever.bdf");
  synth::ModeExtractionOptions o;
  o.component = "eigrl";
  const synth::ComponentModes c = synth::extractComponentModes(model, o);
  EXPECT_EQ(c.frequencyHz.size(), 6);
  EXPECT_NEAR(c.frequencyHz[0], 2.0, 2e-3);
  o.nmodes = 2; // the option overrides the EIGRL
  EXPECT_EQ(synth::extractComponentModes(model, o).frequencyHz.size(), 2);
}

// Numerical faults that do not stop the extraction are named (issue 16): a soft hinge between
// two beams, whose three rotations are held by springs three to five orders weaker than the
// beams; and a spring to ground 10^25 times stiffer than the beam it holds.
TEST(ComponentModeBuilder, NearMechanismIsNamedWithItsDofs) {
  std::string deck = twoFreeBeams();
  deck += "RBE2,99,11,123,12\n";
  // The beams bend at 811 Hz (free-free, EI/L = 1.4e6 N m); the springs let the hinge twist
  // at about 2 Hz (10 N m/rad on a polar inertia of 0.07 kg m^2) and bend at about 2.4 Hz.
  for (int c = 4; c <= 6; ++c)
    deck += "CELAS2," + std::to_string(900 + c) + "," + (c == 4 ? "10." : "1000.") + ",11," +
            std::to_string(c) + ",12," + std::to_string(c) + "\n";
  synth::ModeExtractionOptions o;
  o.component = "soft";
  o.nmodes = 14;
  synth::ModeExtractionReport rep;
  const synth::ComponentModes c =
      synth::extractComponentModes(fem::readDeckText(deck, "soft.bdf"), o, &rep);
  EXPECT_EQ(c.rigidBodyModes, 6);
  ASSERT_EQ(rep.warnings.size(), 3u) << (rep.warnings.empty() ? "" : rep.warnings[0]);
  for (const std::string& w : rep.warnings) {
    EXPECT_NE(w.find("near-mechanism"), std::string::npos) << w;
    EXPECT_NE(w.find("(one of 3)"), std::string::npos) << w;
    EXPECT_NE(w.find("mode 10"), std::string::npos) << w; // the first stiff elastic mode
  }
  EXPECT_NE(rep.warnings[0].find("elastic mode 7"), std::string::npos) << rep.warnings[0];
  // The soft modes are the hinge's: 1e-2 or less of the beams' bending.
  EXPECT_LT(c.frequencyHz[8], 1e-2 * c.frequencyHz[9]);
  EXPECT_GT(c.frequencyHz[6], 0.0);
  // Joined rigidly, the beams have none.
  deck.erase(deck.find("CELAS2"));
  deck.replace(deck.find("RBE2,99,11,123,12"), 17, "RBE2,99,11,123456,12");
  synth::ModeExtractionReport stiff;
  synth::extractComponentModes(fem::readDeckText(deck, "joined.bdf"), o, &stiff);
  EXPECT_TRUE(stiff.warnings.empty()) << stiff.warnings[0];
  EXPECT_GT(stiff.reciprocalCondition, 1e-10);
}

TEST(ComponentModeBuilder, ExtremeStiffnessRatioIsNamedFromTheFactorsPivots) {
  fem::UniformBeamSpec s;
  s.elements = 20;
  s.boundary = fem::UniformBeamSpec::Boundary::Cantilever;
  s.planar = true;
  std::string deck = fem::uniformBeamDeck(s);
  deck.insert(deck.find("ENDDATA"), "CELAS2,900,1.0E25,21,2\n"); // the tip, nearly clamped
  synth::ModeExtractionOptions o;
  o.component = "stiff";
  o.nmodes = 4;
  synth::ModeExtractionReport rep;
  synth::extractComponentModes(fem::readDeckText(deck, "stiff.bdf"), o, &rep);
  ASSERT_EQ(rep.warnings.size(), 1u);
  const std::string& w = rep.warnings[0];
  EXPECT_NE(w.find("extreme stiffness ratio"), std::string::npos) << w;
  EXPECT_NE(w.find("GRID 21 C2 (stiffest"), std::string::npos) << w;
  EXPECT_LT(rep.reciprocalCondition, 1e-13);
  // rcond is the pivots' ratio: the spring's pivot is at least the spring rate.
  EXPECT_LE(rep.solve.largestPivot.value, 1.01e25 + 1e20);
  EXPECT_GE(rep.solve.largestPivot.value, 1e25);
  // The same beam without the spring is well conditioned, and not warned of.
  synth::ModeExtractionReport plain;
  synth::extractComponentModes(fem::readDeckText(fem::uniformBeamDeck(s), "plain.bdf"), o, &plain);
  EXPECT_TRUE(plain.warnings.empty());
  EXPECT_GT(plain.reciprocalCondition, 1e-8);
}
