// Interface participation against the report's Table 2 (uniform cantilever, 5 slug, 10 ft,
// f1 = 2 Hz) and its properties: every MPF column sums to 1 over all modes when the interface
// carries no mass, the all-mode sum is M_rr less the interface's Schur complement otherwise
// (and converges with the mesh), beta L (eq. 39), the free-free modal gain, and typed errors.
#include "tests/synth/DenseComponent.hpp"

#include "fem/ModelGenerators.hpp"
#include "synth/ModalGain.hpp"
#include "synth/Participation.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <sstream>

using namespace flexdyn;
using synth::Direction;

namespace {

const std::string kSource = FLEXDYN_SOURCE_DIR;

struct Table2Row {
  int mode = 0;
  double f = 0, V = 0, Meq = 0, eff = 0, mpf = 0;
  std::optional<double> residual, residualMpf;
};

/// data/reference/table2_cantilever.csv: '#' comment, header, one row per mode.
std::vector<Table2Row> readTable2() {
  std::ifstream in(kSource + "/data/reference/table2_cantilever.csv");
  EXPECT_TRUE(in.good());
  std::vector<Table2Row> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line,
                "mode,f_hz,V_slug,M_eq_slug,V2_over_M_eq_slug,MPF,residual_slug,residual_mpf");
      header = true;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    f.resize(8);
    Table2Row r;
    r.mode = std::stoi(f[0]);
    r.f = std::stod(f[1]);
    r.V = std::stod(f[2]);
    r.Meq = std::stod(f[3]);
    r.eff = std::stod(f[4]);
    r.mpf = std::stod(f[5]);
    if (!f[6].empty()) r.residual = std::stod(f[6]);
    if (!f[7].empty()) r.residualMpf = std::stod(f[7]);
    rows.push_back(r);
  }
  return rows;
}

/// The shipped planar Table 2 deck, every mode, unit tip deflection (grid 41, T2 = +1).
const synth::ComponentModes& table2Beam() {
  static const synth::ComponentModes c = test::denseComponent(
      kSource + "/data/decks/table2_cantilever_planar.bdf", {"beam", 1, std::make_pair(41, 2)});
  return c;
}

/// Columns of the y-bending modes (the planar deck also has axial modes), in frequency order.
std::vector<Eigen::Index> bendingModes(const synth::InterfaceParticipation& p) {
  std::vector<Eigen::Index> out;
  for (Eigen::Index i = 0; i < p.modes(); ++i)
    if (p.mpf(i, 1) > 1e-9) out.push_back(i);
  return out;
}

void expectRel(double ours, double ref, double tol, const std::string& what) {
  EXPECT_LE(std::abs(ours - ref), tol * std::abs(ref))
      << what << ": ours " << ours << ", report " << ref << " (" << 100 * (ours - ref) / ref
      << " %)";
}

} // namespace

TEST(Participation, Table2CantileverWithinTwoTenthsOfAPercent) {
  const std::vector<Table2Row> ref = readTable2();
  ASSERT_EQ(ref.size(), 6u);
  const synth::InterfaceParticipation p = synth::interfaceParticipation(table2Beam(), 1);
  EXPECT_NEAR(p.rigidTotal[0], 5.0, 1e-12); // M_J
  EXPECT_NEAR(p.rigidTotal[1], 5.0, 1e-12);
  const std::vector<Eigen::Index> bend = bendingModes(p);
  ASSERT_GE(bend.size(), 6u);
  std::vector<std::int64_t> kept;
  for (size_t k = 0; k < 6; ++k) {
    const Table2Row& r = ref[k];
    const Eigen::Index i = bend[k];
    const std::string m = "mode " + std::to_string(r.mode);
    kept.push_back(i);
    expectRel(p.frequencyHz[i], r.f, 2e-3, m + " f");
    expectRel(std::abs(p.L(i, 1)), std::abs(r.V), 2e-3, m + " |V|");
    // Tip-normalised cantilever modes: V_i alternates in sign, + for mode 1. The report prints
    // V_6 positive; modes 1-5 agree with it in sign.
    EXPECT_EQ(p.L(i, 1) > 0, k % 2 == 0) << m;
    if (k < 5) {
      EXPECT_EQ(p.L(i, 1) > 0, r.V > 0) << m;
    }
    expectRel(p.generalizedMass[i], r.Meq, 2e-3, m + " M_eq");
    expectRel(p.effectiveMass(i, 1), r.eff, 2e-3, m + " V^2/M_eq");
    expectRel(p.mpf(i, 1), r.mpf, 2e-3, m + " MPF");
    if (r.residual) {
      expectRel(p.residualOf(kept, Direction::Y), *r.residual, 2e-3, m + " residual");
      // The residual MPF is residual / M_J (the report's 0.080191 after 5 modes is a misprint
      // of 1 - 0.919209 = 0.080791).
      expectRel(1.0 - p.mpfOf(kept, Direction::Y), *r.residual / 5.0, 2e-3, m + " residual MPF");
    }
  }
  EXPECT_NEAR(*ref[5].residualMpf, 1.0 - p.mpfOf(kept, Direction::Y), 2e-3 * 0.067393);
  // The same numbers in the table's own units, tighter: V_i and M_eq,i = M_J / 4 = 1.25.
  const double V[] = {1.957479, -1.084840, 0.636063, -0.454745, 0.353677};
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(p.L(bend[k], 1), V[k], 1e-4) << "mode " << k + 1;
    EXPECT_NEAR(p.generalizedMass[bend[k]], 1.25, 1e-4) << "mode " << k + 1;
  }
}

TEST(Participation, CumulativeAndResidualFollowModeOrder) {
  const synth::InterfaceParticipation p = synth::interfaceParticipation(table2Beam(), 1);
  for (int j = 0; j < 6; ++j) {
    double cum = 0, mass = 0;
    for (Eigen::Index i = 0; i < p.modes(); ++i) {
      cum += p.mpf(i, j);
      mass += p.effectiveMass(i, j);
      EXPECT_NEAR(p.cumulativeMpf(i, j), cum, 1e-12);
      EXPECT_NEAR(p.residualMass(i, j), p.rigidTotal[j] - mass, 1e-9 * (1 + p.rigidTotal[j]));
    }
  }
  // Planar: no participation out of plane, and the defaults skip those columns.
  const auto dirs = synth::participatingDirections(p);
  EXPECT_EQ(dirs, (std::vector<Direction>{Direction::X, Direction::Y, Direction::RZ}));
  EXPECT_LT(p.mpf.col(2).sum(), 1e-20);
}

// eq. 39: beta_i L = M_i / V_i, the lever arm of the modal force about the root, in (0, L].
TEST(Participation, BetaLIsTheModalLeverArm) {
  const synth::InterfaceParticipation p = synth::interfaceParticipation(table2Beam(), 1);
  const std::vector<Eigen::Index> bend = bendingModes(p);
  for (size_t k = 0; k < 6; ++k) {
    const Eigen::Index i = bend[k];
    const double bl = synth::betaL(p, i, Direction::Y, Direction::RZ);
    EXPECT_NEAR(bl, p.L(i, 5) / p.L(i, 1), 1e-14 * std::abs(bl));
    EXPECT_NEAR(p.leverArm(i, 0), bl, 1e-12 * std::abs(bl)); // V x M / |V|^2 along the beam
    EXPECT_NEAR(p.leverArm(i, 1), 0.0, 1e-8 * bl);           // round-off axial coupling
  }
  // Mode 1 of the uniform cantilever: M_1 / V_1 = 7.2648 ft (continuous beam, 0.7265 L).
  EXPECT_NEAR(synth::betaL(p, bend[0], Direction::Y, Direction::RZ), 7.2648, 1e-3);
  // The sum over all modes of V_i M_i / M_eq,i is the static moment M_J L / 2 (less the root's).
  double s = 0;
  for (Eigen::Index i = 0; i < p.modes(); ++i) s += p.L(i, 1) * p.L(i, 5) / p.generalizedMass[i];
  EXPECT_NEAR(s, 25.0, 0.01 * 25.0);
  EXPECT_THROW(synth::betaL(p, bend[0], Direction::RZ, Direction::Y), synth::ParticipationError);
  synth::InterfaceParticipation q = p;
  q.L(bend[1], 1) = 0.0; // a mode without modal force in y
  EXPECT_THROW(synth::betaL(q, bend[1], Direction::Y, Direction::RZ), synth::ParticipationError);
}

// A model whose interface grid carries no mass: every one of the six MPF columns sums to 1 over
// all its modes. Massless beams, CONM2 masses with rotary inertia and offsets (so that every
// direction couples), in 3-D, clamped at grid 1.
TEST(Participation, EveryMpfColumnSumsToOneOverAllModes) {
  std::ostringstream d;
  d << "SPC = 1\nBEGIN BULK\nMAT1,1,1.0E4,,0.3,0.\nPBAR,1,1,0.5,0.02,0.03,0.04\n";
  for (int g = 1; g <= 6; ++g)
    d << "GRID," << g << ",,0.," << 0.4 * (g - 1) << "," << 0.1 * (g % 3) << "\n";
  for (int e = 1; e <= 5; ++e) d << "CBAR," << e << ",1," << e << "," << e + 1 << ",1.,0.,0.\n";
  for (int g = 2; g <= 6; ++g)
    d << "CONM2," << 100 + g << "," << g << ",," << 0.3 + 0.1 * g << ",0.05," << 0.0 << ","
      << -0.02 * g << "\n," << 0.01 * g << ",," << 0.02 << ",,," << 0.015 << "\n";
  d << "SPC1,1,123456,1\nENDDATA\n";
  const fem::Model model = fem::readDeckText(d.str(), "massless-root.bdf");
  const synth::ComponentModes c = test::denseComponent(model, {"tree", 1, std::nullopt});
  ASSERT_EQ(c.shapes.cols(), 30); // 5 grids x 6 DOFs: every mode
  const synth::InterfaceParticipation p = synth::interfaceParticipation(c, 1);
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(p.rigidTotal[j], 0) << j;
    EXPECT_NEAR(p.cumulativeMpf(p.modes() - 1, j), 1.0, 1e-6) << synth::kDirectionNames[j];
    EXPECT_NEAR(p.residualMass(p.modes() - 1, j), 0.0, 1e-6 * p.rigidTotal[j]);
  }
  // And the whole 6 x 6: sum_i L_i^T L_i / M_eq,i = M_rr.
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, 6);
  for (Eigen::Index i = 0; i < p.modes(); ++i)
    S += p.L.row(i).transpose() * p.L.row(i) / p.generalizedMass[i];
  EXPECT_LT((S - p.rigidMass).norm(), 1e-8 * p.rigidMass.norm());
}

// With mass on the interface grid (consistent-mass beam), the all-mode sum is M_rr less the
// Schur complement of the clamped DOFs' mass, M_cc - M_ca M_aa^-1 M_ac in the rigid directions.
// That remainder is O(h): the MPF sums converge to 1 as the mesh is refined.
TEST(Participation, AllModeSumIsRigidMassLessTheInterfaceSchurComplement) {
  std::vector<double> remainder;
  for (const int n : {10, 20, 40}) {
    fem::UniformBeamSpec s;
    s.elements = n;
    const fem::Model model = fem::readDeckText(fem::uniformBeamDeck(s), "beam.bdf");
    const synth::ComponentModes c = test::denseComponent(model, {"beam", 1, std::nullopt});
    const synth::InterfaceParticipation p = synth::interfaceParticipation(c, 1);
    const Eigen::MatrixXd D = synth::rigidBodyVectors(c, p.point);
    const Eigen::MatrixXd M(c.mass);
    std::vector<Eigen::Index> a, cc;
    for (size_t k = 0; k < c.dofs.size(); ++k)
      (c.dofs[k].grid == 1 ? cc : a).push_back(static_cast<Eigen::Index>(k));
    const Eigen::MatrixXd Y = M(a, Eigen::all) * D; // y = (M D_r) on the free DOFs
    const Eigen::MatrixXd expected = Y.transpose() * M(a, a).ldlt().solve(Y);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, 6);
    for (Eigen::Index i = 0; i < p.modes(); ++i)
      S += p.L.row(i).transpose() * p.L.row(i) / p.generalizedMass[i];
    EXPECT_LT((S - expected).norm(), 1e-8 * expected.norm()) << n;
    const double schur = (p.rigidMass - S)(1, 1) / 5.0;
    EXPECT_NEAR(1.0 - p.cumulativeMpf(p.modes() - 1, 1), schur, 1e-9);
    EXPECT_GT(schur, 0);
    remainder.push_back(schur);
  }
  EXPECT_NEAR(remainder[0] / remainder[1], 2.0, 0.1); // O(h): halves with the element size
  EXPECT_NEAR(remainder[1] / remainder[2], 2.0, 0.1);
  EXPECT_LT(remainder[2], 0.008); // 40 elements: y MPF over all modes > 0.992
}

TEST(Participation, TypedErrors) {
  const synth::ComponentModes& c = table2Beam();
  EXPECT_THROW(synth::interfaceParticipation(c, 999), synth::ParticipationError);
  try {
    synth::interfaceParticipation(c, 5);
    FAIL();
  } catch (const synth::ParticipationError& e) {
    EXPECT_NE(std::string(e.what()).find("clamped at grid 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(synth::parseDirections("y, RZ,y"),
            (std::vector<Direction>{Direction::Y, Direction::RZ}));
  EXPECT_EQ(synth::parseDirections("rotations").size(), 3u);
  EXPECT_EQ(synth::parseDirections("all").size(), 6u);
  EXPECT_THROW(synth::parseDirections("y,w"), synth::ParticipationError);
  synth::ComponentModes bad = c;
  bad.shapes.col(0).setZero();
  EXPECT_THROW(synth::interfaceParticipation(bad, 1), synth::ParticipationError);
}

// Free-free beam: modal gain between mid-span (forcing) and an end (attachment). Rigid-body
// modes are left out; antisymmetric modes have no deflection at mid-span and get no share; the
// first symmetric bending mode leads; translation gains are reciprocal.
TEST(ModalGain, FreeFreeBeamRanking) {
  const synth::ComponentModes c = test::planarFreeBeam("free");
  ASSERT_EQ(c.rigidBodyModes, 3); // x, y, rz in the plane
  synth::ModalGainRequest q;
  q.forcingGrid = 11;
  q.attachGrid = 1;
  q.forcing = {Direction::Y};
  q.attach = {Direction::Y, Direction::RZ};
  const synth::ModalGain g = synth::modalGain(c, q);
  EXPECT_EQ(g.modes.front(), 3);
  EXPECT_EQ(g.pairLabels, (std::vector<std::string>{"y/y", "rz/y"}));
  for (size_t k = 0; k < g.modes.size(); ++k) {
    const auto i = g.modes[k];
    const double w2 = std::pow(2 * M_PI * c.frequencyHz[i], 2);
    const Eigen::VectorXd phi = c.shapes.col(i);
    const double meq = phi.dot(c.mass * phi);
    const double pa = phi[6 * 0 + 1], pr = phi[6 * 0 + 5], pf = phi[6 * 10 + 1];
    EXPECT_NEAR(g.gain(static_cast<Eigen::Index>(k), 0), pa * pf / (meq * w2), 1e-14);
    EXPECT_NEAR(g.gain(static_cast<Eigen::Index>(k), 1), pr * pf / (meq * w2), 1e-14);
  }
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(g.fraction.col(j).sum(), 1.0, 1e-12);
  // Bending in y: the lowest flexible y-bending mode is symmetric and leads.
  Eigen::Index best = 0;
  g.score.maxCoeff(&best);
  EXPECT_GT(g.score[best], 0.9);
  EXPECT_EQ(best, 0);
  int zero = 0;
  for (size_t k = 0; k < g.modes.size(); ++k)
    if (std::abs(c.shapes(6 * 10 + 1, g.modes[k])) < 1e-9) {
      EXPECT_LT(g.score[static_cast<Eigen::Index>(k)], 1e-8);
      ++zero;
    }
  EXPECT_GT(zero, 3); // antisymmetric and axial modes
  // Reciprocity: y at 1 per force at 11 equals y at 11 per force at 1.
  synth::ModalGainRequest r{1, 11, {Direction::Y}, {Direction::Y}};
  const synth::ModalGain h = synth::modalGain(c, r);
  EXPECT_LT((h.gain.col(0) - g.gain.col(0)).norm(), 1e-12 * g.gain.col(0).norm());
  q.attachGrid = 77;
  EXPECT_THROW(synth::modalGain(c, q), synth::ParticipationError);
}
