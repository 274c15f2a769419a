// A deck spinning steadily, end to end (fem spin matrices -> static preloads -> K' -> complex
// modes): the report's eq. 40 against its 2-DOF closed form, a rotating uniform cantilever
// against the published non-dimensional frequencies, the Table 7 trend without stiffening, the
// softening instability named, the Sturm count, and the Campbell table's mode tracking.
#include "synth/SpinningSystem.hpp"

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "synth/ComponentModeBuilder.hpp"

#include <cmath>
#include <complex>
#include <gtest/gtest.h>
#include <numbers>
#include <sstream>

using namespace flexdyn;
using Eigen::Index;

namespace {

constexpr double kPi = std::numbers::pi;

// --- eq. 40: a mass M1 at radius r1 on a massless guided bar (AE/r1 radial, 12EI/r1^3
// transverse), spinning about z through the root. ---
constexpr double kM1 = 3.0, kR1 = 2.0, kE = 1000.0, kA = 1.0, kI = 0.08;
constexpr double kK1 = kE * kA / kR1;                    // 500
constexpr double kK2 = 12 * kE * kI / (kR1 * kR1 * kR1); // 120

fem::Model eq40Deck() {
  std::ostringstream d;
  d << "$ flexdyn units: length=m mass=kg time=s force=N\n"
    << "GRID,1,,0.,0.,0.\nGRID,2,," << kR1 << ",0.,0.\n"
    << "MAT1,1," << kE << ",,0.3,0.\n"
    << "PBAR,1,1," << kA << "," << kI << "," << kI << ",0.1\n"
    << "CBAR,1,1,1,2,0.,1.,0.\n"
    << "CONM2,2,2,," << kM1 << "\n"
    << "SPC1,1,123456,1\nSPC1,1,3456,2\n";
  return fem::readDeckText(d.str(), "eq40.bdf");
}

/// Frequencies [rad/s] of (M s^2 + k1)(M s^2 + k2) + 4 M^2 w^2 s^2 = 0 (eq. 40), ascending.
std::array<double, 2> eq40ClosedForm(double k1, double k2, double w, bool coriolis = true) {
  const double M = kM1, c = coriolis ? 4 * M * M * w * w : 0.0;
  const double a = M * M, b = M * (k1 + k2) + c, e = k1 * k2; // a p^2 + b p + e = 0, p = s^2
  const double disc = std::sqrt(b * b - 4 * a * e);
  const double p1 = (-b + disc) / (2 * a), p2 = (-b - disc) / (2 * a); // both negative
  return {std::sqrt(-p1), std::sqrt(-p2)};
}

struct Spun {
  synth::ComplexModes modes;
  synth::ComplexModeReport report;
  synth::SpinningSystem system;
};

Spun spin(const fem::Model& model, double omegaZ, bool coriolis, bool softening, bool stiffening,
          int pairs, std::optional<int> spc = 1) {
  const fem::StructuralMatrices g = fem::assemble(model);
  fem::ConstraintOptions co;
  co.spcSet = spc;
  const fem::ConstrainedSystem a = fem::applyConstraints(model, g, co);
  synth::SpinOptions o;
  o.spin.omega = Eigen::Vector3d(0, 0, omegaZ);
  o.coriolis = coriolis;
  o.softening = softening;
  o.stiffening = stiffening;
  Spun s;
  s.system = synth::spinningSystem(model, g, a, o);
  s.modes = synth::extractComplexModes(model, g, a, o, eig::ModeRequest::lowest(pairs), 0.0, {},
                                       &s.report);
  return s;
}

} // namespace

TEST(SpinningSystem, Eq40EigenvaluesMatchTheClosedForm) {
  // Without stiffening the deck is exactly eq. 40's 2-DOF model.
  for (const double w : {0.0, 1.5, 4.0, 6.0}) {
    const Spun s = spin(eq40Deck(), w, true, true, false, 2);
    const auto exact = eq40ClosedForm(kK1 - kM1 * w * w, kK2 - kM1 * w * w, w);
    ASSERT_EQ(s.modes.frequencyHz.size(), 2);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(2 * kPi * s.modes.frequencyHz[k], exact[k], 1e-10 * exact[k]) << "w " << w;
      EXPECT_LE(std::abs(s.modes.eigenvalues(k, 0)), 1e-10 * exact[k]); // conservative
    }
    EXPECT_EQ(s.modes.sturmCount, 2);
  }
}

TEST(SpinningSystem, Eq40WithoutCoriolisIsTwoSoftenedOscillators) {
  const double w = 4.0;
  const Spun s = spin(eq40Deck(), w, false, true, false, 2);
  const double f1 = std::sqrt((kK2 - kM1 * w * w) / kM1), f2 = std::sqrt((kK1 - kM1 * w * w) / kM1);
  EXPECT_NEAR(2 * kPi * s.modes.frequencyHz[0], f1, 1e-10 * f1);
  EXPECT_NEAR(2 * kPi * s.modes.frequencyHz[1], f2, 1e-10 * f2);
}

TEST(SpinningSystem, Eq40StiffeningAddsTheBeamColumnTermOfTheCentrifugalTension) {
  // Static: (k1 - M w^2) u = M w^2 r1 (softening in the static solve), tension N = k1 u; the
  // guided beam-column adds 36 N / (30 r1) transversely (Figure 26's K_G with the tip rotation
  // held).
  const double w = 4.0;
  const Spun s = spin(eq40Deck(), w, true, true, true, 2);
  const double u = kM1 * w * w * kR1 / (kK1 - kM1 * w * w), N = kK1 * u;
  ASSERT_EQ(s.system.axialForces.count(1), 1u);
  EXPECT_NEAR(s.system.axialForces.at(1), N, 1e-10 * N);
  EXPECT_NEAR(s.report.maxTension, N, 1e-10 * N);
  const auto exact = eq40ClosedForm(kK1 - kM1 * w * w, kK2 + 1.2 * N / kR1 - kM1 * w * w, w);
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(2 * kPi * s.modes.frequencyHz[k], exact[k], 1e-10 * exact[k]);
  // Softening off: the static solve is k1 u = M w^2 r1, N = M w^2 r1 exactly.
  const Spun hard = spin(eq40Deck(), w, true, false, true, 2);
  EXPECT_NEAR(hard.system.axialForces.at(1), kM1 * w * w * kR1, 1e-10 * N);
}

TEST(SpinningSystem, SpunPastTheSofteningInstabilityIsNamed) {
  // 12EI/r1^3 = 120 < M1 w^2 = 147 at w = 7: K' is indefinite (the report's model diverges).
  try {
    spin(eq40Deck(), 7.0, true, true, false, 2);
    FAIL() << "no error";
  } catch (const synth::ModeExtractionError& e) {
    EXPECT_NE(std::string(e.what()).find("indefinite"), std::string::npos) << e.what();
  }
}

// --- the rotating uniform cantilever: EI = mu = L = 1, so w and the spin rate are the
// non-dimensional frequency and rotation speed of the literature. ---

/// Beam along x from the spin axis (z), 40 CBARs, coupled mass, EA = 1e8 EI/L^2 (inextensible
/// for these purposes); I1 (plane x-y: lead-lag) and I2 (x-z: flapping) in units of EI.
fem::Model rotatingBeam(double lagI = 1.0, double flapI = 1.0, int n = 40) {
  std::ostringstream d;
  d << "$ flexdyn units: length=m mass=kg time=s force=N\nPARAM,COUPMASS,1\n"
    << "MAT1,1,1.e8,,0.3,1.\n"
    << "PBAR,1,1,1.," << lagI * 1e-8 << "," << flapI * 1e-8 << ",1.e-8\n";
  for (int i = 0; i <= n; ++i)
    d << "GRID," << i + 1 << ",," << static_cast<double>(i) / n << ",0.,0.\n";
  for (int i = 1; i <= n; ++i) d << "CBAR," << i << ",1," << i << "," << i + 1 << ",0.,1.,0.\n";
  d << "SPC1,1,123456,1\n";
  return fem::readDeckText(d.str(), "rotating_beam.bdf");
}

/// Share of a complex shape's squared magnitude in component c (1..6) of every grid.
double componentShare(const synth::ComplexModes& m, Index k, int c) {
  double part = 0;
  for (Index i = c - 1; i < m.shapes.rows(); i += 6) part += std::norm(m.shapes(i, k));
  return part / m.shapes.col(k).squaredNorm();
}

/// The lowest flap (z, ry: `flap` true) or lead-lag (y, rz) dominated pair: non-dimensional w.
double fundamental(const synth::ComplexModes& m, bool flap) {
  for (Index k = 0; k < m.frequencyHz.size(); ++k) {
    const double out = componentShare(m, k, 3) + componentShare(m, k, 5);
    const double in = componentShare(m, k, 2) + componentShare(m, k, 6);
    if (flap ? out > 0.9 : in > 0.9) return 2 * kPi * m.frequencyHz[k];
  }
  return std::nan("");
}

TEST(SpinningSystem, RotatingCantileverFlapMatchesThePublishedFrequencies) {
  // First flapwise frequency of a uniform cantilever rotating about its root, no hub offset:
  // Wright, Smith, Thresher & Wang, J. Appl. Mech. 49 (1982) 197-202; reproduced in Banerjee,
  // J. Sound Vib. 233 (2000) 857-875, Table 1 (5 significant digits).
  const std::vector<std::pair<double, double>> published = {
      {0, 3.5160}, {1, 3.6816}, {2, 4.1373},   {3, 4.7973},  {4, 5.5850},
      {6, 7.3604}, {8, 9.2568}, {10, 11.2023}, {12, 13.1702}};
  for (const auto& [lambda, w] : published) {
    const Spun s = spin(rotatingBeam(), lambda, true, true, true, 4);
    const double flap = fundamental(s.modes, true);
    EXPECT_NEAR(flap, w, 2e-4 * w) << "lambda " << lambda;
    // In the plane of rotation the softening -mu Omega^2 v takes Omega^2 off: w_lag^2 =
    // w_flap^2 - Omega^2 for the uniform beam without hub offset (same references), so the
    // lead-lag fundamental rises less.
    const double lag = fundamental(s.modes, false);
    EXPECT_NEAR(lag, std::sqrt(w * w - lambda * lambda), 3e-4 * w) << "lambda " << lambda;
    if (lambda > 0) {
      EXPECT_LT(lag - 3.5160, flap - 3.5160);
    }
    EXPECT_EQ(s.modes.sturmCount, s.modes.frequencyHz.size());
  }
}

TEST(SpinningSystem, WithoutStiffeningTheInPlaneFrequenciesFallAsInTable7) {
  // Softening and Coriolis only (the report's Gupta program): the out-of-plane (flap) modes do
  // not see the spin, the in-plane fundamental falls as sqrt(w0^2 - Omega^2).
  const double w0 = 3.5160152; // 1.8751040687^2
  double previous = w0;
  for (const double lambda : {1.0, 2.0, 3.0}) {
    const Spun s = spin(rotatingBeam(), lambda, true, true, false, 4);
    EXPECT_NEAR(fundamental(s.modes, true), w0, 1e-4 * w0);
    const double lag = fundamental(s.modes, false);
    EXPECT_NEAR(lag, std::sqrt(w0 * w0 - lambda * lambda), 2e-3 * w0) << "lambda " << lambda;
    EXPECT_LT(lag, previous);
    previous = lag;
  }
  // Past w0 the softened cantilever has no static equilibrium in the plane: named, not
  // returned as a frequency (with stiffening it is stable: the first test).
  EXPECT_THROW(spin(rotatingBeam(), 4.0, true, true, false, 4), synth::ModeExtractionError);
}

TEST(SpinningSystem, ComplexShapesSatisfyTheQuadraticEigenproblem) {
  const Spun s = spin(rotatingBeam(1.0, 1.0, 12), 2.0, true, true, true, 6);
  const fem::Model model = rotatingBeam(1.0, 1.0, 12);
  const fem::StructuralMatrices g = fem::assemble(model);
  fem::ConstraintOptions co;
  co.spcSet = 1;
  const fem::ConstrainedSystem a = fem::applyConstraints(model, g, co);
  // Basic = CD here: the a-set rows of the stored g-set shapes.
  for (Index k = 0; k < s.modes.frequencyHz.size(); ++k) {
    Eigen::VectorXcd x(static_cast<Index>(a.dofs.size()));
    for (std::size_t i = 0; i < a.dofs.size(); ++i)
      x[static_cast<Index>(i)] =
          s.modes.shapes(g.dofs.index(a.dofs[i].grid, a.dofs[i].component), k);
    const std::complex<double> sk(s.modes.eigenvalues(k, 0), s.modes.eigenvalues(k, 1));
    const Eigen::MatrixXd K(s.system.K), G(s.system.G), M(s.system.M);
    const Eigen::VectorXcd r = sk * sk * (M * x) + sk * (G * x) + K * x;
    const double scale = (K.norm() + std::abs(sk) * G.norm() + std::norm(sk) * M.norm()) * x.norm();
    EXPECT_LT(r.norm() / scale, 1e-12) << "pair " << k + 1;
    // Normalisation of eq. 17: (w^2 x^H M x + x^H K' x) / w = 1.
    const double w = sk.imag();
    const double d = (w * w * x.dot(M * x).real() + x.dot(K * x).real()) / w;
    EXPECT_NEAR(d, 1.0, 1e-10);
  }
}

TEST(SpinningSystem, CampbellTableTracksAFlapModeThroughALagCrossing) {
  // Flap stiffness 0.8, lead-lag 1.0: at rest the flap mode is lower; the flap fundamental rises
  // faster with spin and crosses the lag one near lambda = 1.6 (Southwell: w^2 ~ w0^2 + 1.19
  // Omega^2) (Coriolis does not couple them: 2 Omega x w' lies in the plane of rotation). Column 1
  // must follow the flap mode.
  const fem::Model model = rotatingBeam(1.0, 0.8, 20);
  const fem::StructuralMatrices g = fem::assemble(model);
  fem::ConstraintOptions co;
  co.spcSet = 1;
  const fem::ConstrainedSystem a = fem::applyConstraints(model, g, co);
  synth::SpinOptions o;
  o.spin.omega = Eigen::Vector3d::UnitZ();
  Eigen::VectorXd rates(6);
  rates << 0, 0.5, 1, 1.5, 2, 3;
  const synth::CampbellTable t =
      synth::campbellTable(model, g, a, o, rates, eig::ModeRequest::lowest(3), {});
  ASSERT_EQ(t.frequencyHz.rows(), 6);
  for (Index r = 0; r < rates.size(); ++r) {
    const Spun s = spin(model, rates[r], true, true, true, 3);
    const double flap = fundamental(s.modes, true), lag = fundamental(s.modes, false);
    EXPECT_NEAR(2 * kPi * t.frequencyHz(r, 0), flap, 1e-9 * flap) << "rate " << rates[r];
    EXPECT_NEAR(2 * kPi * t.frequencyHz(r, 1), lag, 1e-9 * lag) << "rate " << rates[r];
  }
  EXPECT_LT(t.frequencyHz(0, 0), t.frequencyHz(0, 1)); // flap below lag at rest,
  EXPECT_GT(t.frequencyHz(5, 0), t.frequencyHz(5, 1)); // above it at lambda = 3
}
