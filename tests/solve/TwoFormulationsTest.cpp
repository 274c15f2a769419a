// Two formulations of one motion (issue 11): a station spinning steadily with the eq. 40 mass
// appendage, perturbed by a small step force. The artificial-G solver (every complex mode of the
// spinning appendage, Z coordinates of eq. 21-23) and the zero-G solver (every real mode of the
// same appendage at rest, with its motion-dependent terms, eq. 9/12's [G] and [B], and the
// centrifugal load of the undeformed positions) must give the same interaction loads.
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

/// The eq. 40 appendage: its real modes at rest and, with `spinning`, its complex modes at kW
/// (Coriolis and softening, no stiffening: the zero-G solver's level without spin stiffening).
synth::ComponentModes appendage(bool spinning, bool stiffening = false,
                                const std::string& deck = kEq40) {
  const fem::Model model = fem::readDeckText(deck, "eq40.bdf");
  const fem::StructuralMatrices g = fem::assemble(model);
  synth::ModeExtractionOptions o;
  o.component = "mass";
  o.nmodes = 2;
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
        synth::extractComplexModes(model, g, a, s, eig::ModeRequest::lowest(2), 0.0, {});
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

/// Runs both formulations from their steady states under the same step and returns the largest
/// difference of the interaction forces' changes, by each method, relative to the peak.
void compareFormulations(bool stiffening, const std::string& deck) {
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
  sa.component = appendage(true, stiffening, deck);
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
      std::make_shared<const synth::ComponentModes>(appendage(false, stiffening, deck));
  ai.model.modes = {0, 1};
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
    Eigen::Matrix2d J;
    for (int j = 0; j < 2; ++j) {
      Eigen::VectorXd yp = yz;
      yp[xi + j] += 1e-6;
      rest.derivatives(0, yp.data(), f1.data());
      J.col(j) = (f1.segment<2>(xid) - f0.segment<2>(xid)) / 1e-6;
    }
    yz.segment<2>(xi) -= J.partialPivLu().solve(f0.segment<2>(xid));
  }
  {
    Eigen::VectorXd f0(yz.size());
    rest.derivatives(0, yz.data(), f0.data());
    ASSERT_LT(f0.segment<2>(xid).norm(), 1e-10) << "steady deflection";
  }

  solve::SpinningSnapshot sa0;
  solve::Snapshot sz0;
  ASSERT_EQ(art.snapshot(0, ya, sa0), solve::EvaluationStatus::Ok);
  ASSERT_EQ(rest.snapshot(0, yz, sz0), solve::EvaluationStatus::Ok);
  // The steady pull M1 w^2 r1 by both formulations (zero G: the modal acceleration sum).
  EXPECT_NEAR(sz0.modalAcceleration[0].force.x(), sa0.modalAcceleration[0].force.x(), 1e-6);

  // Integrate both; compare the loads' changes from the steady state.
  const double dt = 2e-4;
  const int steps = 20000;
  std::vector<Eigen::Vector3d> accA, dispA;
  test::rungeKutta4(art, ya, dt, steps, [&](double t, const Eigen::VectorXd& y) {
    solve::SpinningSnapshot s;
    ASSERT_EQ(art.snapshot(t, y, s), solve::EvaluationStatus::Ok);
    accA.push_back(s.modalAcceleration[0].force - sa0.modalAcceleration[0].force);
    dispA.push_back(s.modalDisplacement[0].force - sa0.modalDisplacement[0].force);
  });
  double peak = 0, worstAcc = 0, worstDisp = 0;
  std::size_t k = 0;
  test::rungeKutta4(zero, yz, dt, steps, [&](double t, const Eigen::VectorXd& y) {
    solve::Snapshot s;
    ASSERT_EQ(zero.snapshot(t, y, s), solve::EvaluationStatus::Ok);
    const Vector3d acc = s.modalAcceleration[0].force - sz0.modalAcceleration[0].force;
    const Vector3d disp = s.modalDisplacement[0].force - sz0.modalDisplacement[0].force;
    peak = std::max(peak, acc.norm());
    worstAcc = std::max(worstAcc, (acc - accA[k]).norm());
    worstDisp = std::max(worstDisp, (disp - dispA[k]).norm());
    ++k;
  });
  EXPECT_GT(peak, 0.1);
  EXPECT_LT(worstAcc, 1e-6 * peak) << "modal acceleration";
  EXPECT_LT(worstDisp, 1e-6 * peak) << "modal displacement";
}

TEST(TwoFormulations, ArtificialGAndZeroGGiveTheSameInteractionLoads) {
  // Coriolis and softening (the zero-G solver's motion-dependent terms).
  compareFormulations(false, kEq40);
}

TEST(TwoFormulations, WithSpinStiffeningInBoth) {
  // With the centrifugal tension: the zero-G invariants take it from K u = f, the complex modes
  // from (K - Omega^2 M_c) u = f (docs/theory.md), which differ by M1 w^2 / k1 in relative terms;
  // a radially stiff bar (AE/r1 = 5e8 N/m) makes that 1e-7, and the two then agree as before.
  std::string stiff = kEq40;
  stiff.replace(stiff.find("PBAR,1,1,1.,"), 12, "PBAR,1,1,1.e6,");
  compareFormulations(true, stiff);
}
