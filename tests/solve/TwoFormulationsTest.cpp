// Two formulations of one motion (issue 11): a station spinning steadily with the eq. 40 mass
// appendage, perturbed by a small step force. The artificial-G solver (every complex mode of the
// spinning appendage, Z coordinates of eq. 21-23) and the zero-G solver (every real mode of the
// same appendage at rest, with its motion-dependent terms, eq. 9/12's [G] and [B], and the
// centrifugal load of the undeformed positions) must give the same interaction loads, and the
// same section loads at a cut inside a two-mass appendage.
#include "solve/ArtificialGravitySystem.hpp"

#include "RungeKutta4.hpp"
#include "solve/CoupledSystem.hpp"

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/GeometricStiffnessInvariants.hpp"
#include "synth/SpinningSystem.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <memory>

using namespace flexdyn;
using Eigen::Index;
using Eigen::Vector3d;

namespace {

constexpr double kW = 4.0; // spin, rad/s
const std::string kEq40 = "$ flexdyn units: length=m mass=kg time=s force=N\n"
                          "GRID,1,,0.,0.,0.\nGRID,2,,2.,0.,0.\nMAT1,1,1000.,,0.3,0.\n"
                          "PBAR,1,1,1.,0.08,0.08,0.1\nCBAR,1,1,1,2,0.,1.,0.\nCONM2,2,2,,3.\n"
                          "SPC1,1,123456,1\nSPC1,1,3456,2\n";

// Two masses on a two-bar cantilever bending in the spin plane (T1, T2, R3 at grids 2 and 3, the
// masses with a small rotary inertia): a cut at grid 2 has grid 3 outboard of it. Unlike eq. 40's
// guided mass, nothing but the clamp holds it, so the moments of the two methods are comparable.
const std::string kTwoMasses = "$ flexdyn units: length=m mass=kg time=s force=N\n"
                               "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\n"
                               "MAT1,1,1000.,,0.3,0.\nPBAR,1,1,1.,0.8,0.8,0.1\n"
                               "CBAR,1,1,1,2,0.,1.,0.\nCBAR,2,1,2,3,0.,1.,0.\n"
                               "CONM2,12,2,,1.5\n,,,,,,0.05\nCONM2,13,3,,3.\n,,,,,,0.05\n"
                               "SPC1,1,123456,1\nSPC1,1,345,2,3\n";

/// The appendage's n real modes at rest and, with `spinning`, its n complex modes at kW
/// (Coriolis and softening, and stiffening if asked).
synth::ComponentModes appendage(bool spinning, bool stiffening, const std::string& deck, int n) {
  const fem::Model model = fem::readDeckText(deck, "appendage.bdf");
  const fem::StructuralMatrices g = fem::assemble(model);
  synth::ModeExtractionOptions o;
  o.component = "mass";
  o.nmodes = n;
  o.spcSet = 1;
  const fem::ConstrainedSystem a = synth::constrainForModes(model, g, o);
  synth::ComponentModes c = synth::extractComponentModes(model, g, a, o);
  if (stiffening) c.geometricStiffness = synth::geometricStiffnessInvariants(model, g, a, c);
  if (spinning) {
    synth::SpinOptions s;
    s.spin.omega = Vector3d(0, 0, kW);
    s.stiffening = stiffening;
    s.interfaceGrid = 1;
    c.complexModes =
        synth::extractComplexModes(model, g, a, s, eig::ModeRequest::lowest(n), 0.0, {});
  }
  return c;
}

solve::StationForce stepForce(const Vector3d& f) {
  solve::StationForce s;
  s.force = f;
  s.history = solve::ForceHistory::parse("step:1");
  return s;
}

} // namespace

/// Runs both formulations from their steady states under the same step and checks the largest
/// difference of the interaction forces' changes, by each method, relative to the peak, and the
/// same for every cut's section force and moment.
void compareFormulations(bool stiffening, const std::string& deck, int n, bool moments,
                         const std::vector<solve::SectionCut>& cuts = {}, double dt = 2e-4) {
  // A centre of 1e9 times the appendage, spinning at kW about z: the step force (station y,
  // through the centre of mass) translates it and barely turns it, so both solvers see the same
  // base acceleration and the same steady spin.
  const double Mc = 3e9, Ic = 1e12, a0 = 0.1;
  const Vector3d F(0, Mc * a0, 0);

  // Artificial G.
  solve::SpinningStation st;
  st.mass = Mc;
  st.inertia = Ic * Eigen::Matrix3d::Identity();
  st.nominalSpin = Vector3d(0, 0, kW);
  solve::SpinningAppendage sa;
  sa.name = "mass";
  sa.component = appendage(true, stiffening, deck, n);
  sa.cuts = cuts;
  solve::ArtificialGravitySystem art(st, {sa}, {stepForce(F)});
  Eigen::VectorXd ya = art.steadyState();

  // Zero G with the motion-dependent terms: the rigid station turning at kW, the appendage's
  // real modes started at their steady deflection under the spin (found by Newton on the modal
  // accelerations).
  synth::StationModel sm;
  sm.rigid.mass = Mc;
  sm.rigid.inertia = Ic * Eigen::Matrix3d::Identity();
  solve::AppendageInput ai;
  ai.model.name = "mass";
  ai.model.component =
      std::make_shared<const synth::ComponentModes>(appendage(false, stiffening, deck, n));
  for (int k = 0; k < n; ++k) ai.model.modes.push_back(k);
  ai.cuts = cuts;
  solve::CoupledOptions co;
  co.motionDependentTerms = true;
  co.spinStiffening = stiffening;
  solve::CoupledSystem zero(sm, {ai}, {stepForce(F)}, {}, co);
  solve::CoupledSystem rest(sm, {ai}, {}, {}, co);
  Eigen::VectorXd yz = zero.restState();
  const Index nq = zero.nq();
  yz.head<3>() = ya.head<3>();               // the same state of the rigid station
  yz.segment<3>(nq) = ya.segment<3>(7);      // v_o
  yz.segment<3>(nq + 3) = ya.segment<3>(10); // omega
  const Index xi = zero.modeOffset(0) + 1, xid = nq + zero.modeOffset(0);
  for (int it = 0; it < 4; ++it) {
    Eigen::VectorXd f0(yz.size()), f1(yz.size());
    rest.derivatives(0, yz.data(), f0.data());
    Eigen::MatrixXd J(n, n);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd yp = yz;
      yp[xi + j] += 1e-6;
      rest.derivatives(0, yp.data(), f1.data());
      J.col(j) = (f1.segment(xid, n) - f0.segment(xid, n)) / 1e-6;
    }
    yz.segment(xi, n) -= J.partialPivLu().solve(f0.segment(xid, n));
  }
  {
    Eigen::VectorXd f0(yz.size());
    rest.derivatives(0, yz.data(), f0.data());
    ASSERT_LT(f0.segment(xid, n).norm(), 1e-10) << "steady deflection";
  }

  solve::SpinningSnapshot sa0;
  solve::Snapshot sz0;
  ASSERT_EQ(art.snapshot(0, ya, sa0), solve::EvaluationStatus::Ok);
  ASSERT_EQ(rest.snapshot(0, yz, sz0), solve::EvaluationStatus::Ok);
  // The steady pull M1 w^2 r1 by both formulations (zero G: the modal acceleration sum).
  EXPECT_NEAR(sz0.modalAcceleration[0].force.x(), sa0.modalAcceleration[0].force.x(), 1e-6);

  // Integrate both; compare the loads' changes from the steady state.
  const int steps = static_cast<int>(std::lround(4.0 / dt));
  // Per output: the interface force by both methods, then each cut's force and moment by both.
  const std::size_t nc = cuts.size();
  auto loads = [&](const auto& s, const auto& s0) {
    std::vector<Vector3d> v{s.modalAcceleration[0].force - s0.modalAcceleration[0].force,
                            s.modalDisplacement[0].force - s0.modalDisplacement[0].force,
                            s.modalAcceleration[0].moment - s0.modalAcceleration[0].moment,
                            s.modalDisplacement[0].moment - s0.modalDisplacement[0].moment};
    for (std::size_t c = 0; c < nc; ++c) {
      v.push_back(s.sections[0][c].force - s0.sections[0][c].force);
      v.push_back(s.sections[0][c].moment - s0.sections[0][c].moment);
      v.push_back(s.sectionsModalDisplacement[0][c].force -
                  s0.sectionsModalDisplacement[0][c].force);
      v.push_back(s.sectionsModalDisplacement[0][c].moment -
                  s0.sectionsModalDisplacement[0][c].moment);
    }
    return v;
  };
  std::vector<std::vector<Vector3d>> art_;
  test::rungeKutta4(art, ya, dt, steps, [&](double t, const Eigen::VectorXd& y) {
    solve::SpinningSnapshot s;
    ASSERT_EQ(art.snapshot(t, y, s), solve::EvaluationStatus::Ok);
    art_.push_back(loads(s, sa0));
  });
  const std::size_t nl = 4 + 4 * nc;
  std::vector<double> peak(nl, 0.0), worst(nl, 0.0);
  std::size_t k = 0;
  test::rungeKutta4(zero, yz, dt, steps, [&](double t, const Eigen::VectorXd& y) {
    solve::Snapshot s;
    ASSERT_EQ(zero.snapshot(t, y, s), solve::EvaluationStatus::Ok);
    const std::vector<Vector3d> z = loads(s, sz0);
    for (std::size_t l = 0; l < nl; ++l) {
      peak[l] = std::max(peak[l], z[l].norm());
      worst[l] = std::max(worst[l], (z[l] - art_[k][l]).norm());
    }
    ++k;
  });
  EXPECT_GT(peak[0], 0.1);
  EXPECT_LT(worst[0], 1e-6 * peak[0]) << "modal acceleration";
  EXPECT_LT(worst[1], 1e-6 * peak[0]) << "modal displacement";
  if (moments) {
    EXPECT_LT(worst[2], 1e-6 * peak[2]) << "modal acceleration moment";
    EXPECT_LT(worst[3], 1e-6 * peak[2]) << "modal displacement moment";
  }
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t l = 0; l < 4; ++l) {
      const std::size_t i = 4 + 4 * c + l;
      EXPECT_GT(peak[i], 1e-3 * peak[0]) << "cut " << cuts[c].name << " load " << l;
      EXPECT_LT(worst[i], 1e-6 * peak[i]) << "cut " << cuts[c].name << (l < 2 ? " (MA) " : " (MD) ")
                                          << (l % 2 ? "moment" : "force");
    }
}

TEST(TwoFormulations, ArtificialGAndZeroGGiveTheSameInteractionLoads) {
  // Coriolis and softening (the zero-G solver's motion-dependent terms).
  compareFormulations(false, kEq40, 2, false); // forces: the guide takes part of the moment
}

TEST(TwoFormulations, SectionLoadsInsideTheAppendage) {
  // The cut at grid 2 (grid 3 outboard) and the cut at the interface (both masses outboard).
  // The bars axially stiff (EA = 1e9 N): the linearisations differ at the order of the steady
  // stretch over the radius (the zero-G solver keeps the products of the steady modal
  // coordinates with the perturbation, the artificial-G solver's undeformed geometry does not),
  // 1e-7 here; with EA = 1000 N the stretch is 10 % of the radius and so are the moments'
  // differences.
  std::string stiff = kTwoMasses;
  stiff.replace(stiff.find("PBAR,1,1,1.,"), 12, "PBAR,1,1,1.e6,");
  compareFormulations(false, stiff, 6, true, {{"mid", 2, {3}}, {"root", 1, {2, 3}}}, 5e-5);
}

TEST(TwoFormulations, WithSpinStiffeningInBoth) {
  // With the centrifugal tension: the zero-G invariants take it from K u = f, the complex modes
  // from (K - Omega^2 M_c) u = f (docs/theory.md), which differ by M1 w^2 / k1 in relative terms;
  // a radially stiff bar (AE/r1 = 5e8 N/m) makes that 1e-7, and the two then agree as before.
  std::string stiff = kEq40;
  stiff.replace(stiff.find("PBAR,1,1,1.,"), 12, "PBAR,1,1,1.e6,");
  compareFormulations(true, stiff, 2, false);
}
