// The spinning station (artificial G): the report's Figure 19 (a very large spinning centre with
// the eq. 40 mass appendage under a step force) against the simultaneous solution of eq. 40, the
// two load methods against each other with every pair retained, the steady spin as an
// equilibrium, and the inputs it refuses.
#include "solve/ArtificialGravitySystem.hpp"

#include "Eq40Reference.hpp"
#include "HalfRange.hpp"
#include "RungeKutta4.hpp"

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/SpinningSystem.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <gtest/gtest.h>
#include <iostream>
#include <random>
#include <sstream>

using namespace flexdyn;
using Eigen::Index;
using Eigen::Vector3d;

namespace {

/// The deck's component with its complex modes at spin omega e_z about the root (grid 1).
synth::ComponentModes spinningComponent(const std::string& deck, double omega, bool stiffening,
                                        int pairs) {
  const fem::Model model = fem::readDeckText(deck, "appendage.bdf");
  const fem::StructuralMatrices g = fem::assemble(model);
  synth::ModeExtractionOptions o;
  o.component = "appendage";
  o.nmodes = pairs;
  o.spcSet = 1;
  const fem::ConstrainedSystem a = synth::constrainForModes(model, g, o);
  synth::ComponentModes c = synth::extractComponentModes(model, g, a, o);
  synth::SpinOptions s;
  s.spin.omega = Vector3d(0, 0, omega);
  s.stiffening = stiffening;
  s.interfaceGrid = 1;
  c.complexModes =
      synth::extractComplexModes(model, g, a, s, eig::ModeRequest::lowest(pairs), 0.0, {});
  return c;
}

// Eq. 40: M1 = 3 kg at r1 = 2 m, AE/r1 = 500 N/m, 12EI/r1^3 = 120 N/m (data/decks/eq40_...).
constexpr double kM1 = 3.0, kR1 = 2.0, kK1 = 500.0, kK2 = 120.0, kW = 4.0;
const std::string kEq40 = "$ flexdyn units: length=m mass=kg time=s force=N\n"
                          "GRID,1,,0.,0.,0.\nGRID,2,,2.,0.,0.\nMAT1,1,1000.,,0.3,0.\n"
                          "PBAR,1,1,1.,0.08,0.08,0.1\nCBAR,1,1,1,2,0.,1.,0.\nCONM2,2,2,,3.\n"
                          "SPC1,1,123456,1\nSPC1,1,3456,2\n";

/// A 6-element coupled-mass cantilever along x from grid 2, hung on grid 1 by a massless stub (so
/// the clamped grid carries no mass of its own and the two load methods can agree exactly).
std::string beamDeck() {
  std::ostringstream d;
  d << "$ flexdyn units: length=m mass=kg time=s force=N\nPARAM,COUPMASS,1\n"
    << "MAT1,1,2.e5,,0.3,1.\nMAT1,2,2.e7,,0.3,0.\n"
    << "PBAR,1,1,0.01,1.e-4,2.e-4,1.e-4\nPBAR,2,2,0.01,1.e-4,2.e-4,1.e-4\n"
    << "GRID,1,,0.,0.,0.\n";
  for (int i = 0; i <= 6; ++i) d << "GRID," << i + 2 << ",," << 0.05 + 0.5 * i << ",0.,0.\n";
  d << "CBAR,1,2,1,2,0.,1.,0.\n";
  for (int i = 0; i < 6; ++i)
    d << "CBAR," << i + 2 << ",1," << i + 2 << "," << i + 3 << ",0.,1.,0.\n";
  d << "SPC1,1,123456,1\n";
  return d.str();
}

solve::StationForce stepForce(const Vector3d& f) {
  solve::StationForce s;
  s.force = f;
  s.history = solve::ForceHistory::parse("step:1");
  return s;
}

} // namespace

TEST(ArtificialGravity, Figure19LoadsMatchTheSimultaneousSolutionOfEq40) {
  // A centre of 1e9 M1 spinning at 4 rad/s about z through its centre of mass; the eq. 40 mass
  // attached there; a step force in station y gives the centre R''_o2 = a0 (eq. 40's input).
  const double Mc = 1e9 * kM1, a0 = 0.1;
  solve::SpinningStation st;
  st.mass = Mc;
  st.inertia = 1e12 * Eigen::Matrix3d::Identity();
  st.nominalSpin = Vector3d(0, 0, kW);
  solve::SpinningAppendage ap;
  ap.name = "mass";
  ap.component = spinningComponent(kEq40, kW, false, 2); // eq. 40 has no centrifugal tension
  solve::ArtificialGravitySystem sys(st, {ap}, {stepForce(Vector3d(0, Mc * a0, 0))});

  // Eq. 40 directly, with the same base acceleration.
  const test::Eq40Reference reference(kM1, kK1, kK2, kW, a0);

  Eigen::VectorXd y = sys.steadyState();
  solve::SpinningSnapshot snap;
  ASSERT_EQ(sys.snapshot(0, y, snap), solve::EvaluationStatus::Ok);
  // Steady pull outward, by both methods: the mass at its deflected radius r1 + u_s,
  // (k1 - M1 w^2) u_s = M1 w^2 r1, pulls with k1 u_s = M1 w^2 (r1 + u_s) (to 1e-9: the centre
  // of mass sits 2e-9 m off the hub).
  const double us = kM1 * kW * kW * kR1 / (kK1 - kM1 * kW * kW), pull = kK1 * us;
  EXPECT_NEAR(snap.modalAcceleration[0].force.x(), pull, 2e-9 * pull);
  EXPECT_NEAR(snap.modalDisplacement[0].force.x(), pull, 2e-9 * pull);
  const Eigen::Vector2d steady(pull, 0);

  double peak = 0, worstA = 0, worstD = 0;
  test::rungeKutta4(sys, y, 2e-4, 25000, [&](double t, const Eigen::VectorXd& yt) {
    ASSERT_EQ(sys.snapshot(t, yt, snap), solve::EvaluationStatus::Ok);
    const Eigen::Vector2d ref = reference(t);
    peak = std::max(peak, ref.norm());
    const Eigen::Vector2d fa = snap.modalAcceleration[0].force.head<2>() - steady;
    const Eigen::Vector2d fd = snap.modalDisplacement[0].force.head<2>() - steady;
    worstA = std::max(worstA, (fa - ref).norm());
    worstD = std::max(worstD, (fd - ref).norm());
  });
  EXPECT_GT(peak, 0.1);
  EXPECT_LT(worstA, 1e-6 * peak) << "modal acceleration";
  EXPECT_LT(worstD, 1e-6 * peak) << "modal displacement";
}

/// Every pair of the stubbed beam spun at 1.5 rad/s: the clamp reaction -(K + K_G) q and the
/// inertial sum are the same load at any state (no mass at the clamped grid), with random
/// coordinates on every pair and on the `low` lowest pairs only (where the high pairs' w^2 times
/// their backward errors does not hide the moment of the steady load). Without the tension the
/// moments differ by that moment, which the model's K then lacks: compare the forces only.
void bothLoadMethodsAgree(bool stiffening, Index low) {
  solve::SpinningStation st;
  st.mass = 2.0;
  st.cg = Vector3d(-0.3, 0, 0);
  st.inertia = Eigen::Vector3d(0.5, 0.6, 0.7).asDiagonal();
  st.nominalSpin = Vector3d(0, 0, 1.5);
  solve::SpinningAppendage ap;
  ap.name = "beam";
  ap.component = spinningComponent(beamDeck(), 1.5, stiffening, 42);
  ASSERT_EQ(ap.component.complexModes->frequencyHz.size(), 42);
  // The component spins about its root at O_B: put the system's centre of mass there.
  const synth::RigidProperties& r = ap.component.rigid;
  st.cg = Vector3d(-r.mass * r.cg.x() / st.mass, 0, 0);
  solve::ArtificialGravitySystem sys(st, {ap}, {stepForce(Vector3d(0.2, 0.5, 0.3))});
  // The centre of mass at O_B but for the beam's steady centrifugal stretch (about 1e-6 m).
  EXPECT_LT(sys.systemCentreOfMass().norm(), 1e-5);

  Eigen::VectorXd y = sys.steadyState();
  Eigen::VectorXd yd(y.size());
  solve::ArtificialGravitySystem rest(st, {ap}, {});
  ASSERT_EQ(rest.derivatives(0, y.data(), yd.data()), solve::EvaluationStatus::Ok);
  EXPECT_LT(yd.tail(y.size() - 13).norm(), 1e-12) << "the steady spin is an equilibrium";
  EXPECT_LT(yd.segment<3>(10).norm(), 1e-12);

  // The identity holds at any state: random elastic coordinates, rates off the nominal spin.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  solve::SpinningSnapshot snap;
  const Index N = sys.pairCount(0);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd yt = y;
    for (Index k = 0; k < N; ++k)
      if (trial < 5 || k < low) {
        yt[13 + k] = 1e-3 * u(rng);
        yt[13 + N + k] = 1e-3 * u(rng);
      }
    yt.segment<3>(10) += 0.05 * Vector3d(u(rng), u(rng), u(rng));
    ASSERT_EQ(sys.snapshot(0.1, yt, snap), solve::EvaluationStatus::Ok);
    const auto& a = snap.modalAcceleration[0];
    const auto& d = snap.modalDisplacement[0];
    Eigen::Matrix<double, 6, 1> ea, ed;
    ea << a.force, a.moment;
    ed << d.force, d.moment;
    if (!stiffening) {
      ea.tail<3>().setZero();
      ed.tail<3>().setZero();
    }
    // Measured 5e-8 with every pair (those up to 1e4 rad/s carry their backward errors times
    // w^2), 2e-6 with the lowest four; the moment of the steady load is 1e-3 of the loads there.
    EXPECT_LT((ea - ed).norm(), 1e-5 * ed.norm()) << "trial " << trial << "\n"
                                                  << ea.transpose() << "\n"
                                                  << ed.transpose();
  }
}

TEST(ArtificialGravity, BothLoadMethodsAgreeWithEveryPair) {
  // Coriolis and softening, no tension.
  bothLoadMethodsAgree(false, 4);
}

TEST(ArtificialGravity, BothLoadMethodsAgreeWithEveryPairUnderTheCentrifugalTension) {
  // With the tension, the clamp reaction carries D^T K_G q, the moment of the prestress turned
  // with the points, and the inertial sum the moment of the steady centrifugal load about the
  // points' displacements (docs/theory.md): the same moment, from K_G's element tensions on one
  // side and from the steady force on the other.
  bothLoadMethodsAgree(true, 4);
}

TEST(ArtificialGravity, ModesAtAnotherSpinAreRefusedByName) {
  solve::SpinningStation st;
  st.mass = 1e6;
  st.inertia = 1e6 * Eigen::Matrix3d::Identity();
  st.nominalSpin = Vector3d(0, 0, 5.0);
  solve::SpinningAppendage ap;
  ap.name = "mass";
  ap.component = spinningComponent(kEq40, kW, false, 2);
  try {
    solve::ArtificialGravitySystem sys(st, {ap}, {});
    FAIL() << "no error";
  } catch (const solve::CoupledSystemError& e) {
    EXPECT_NE(std::string(e.what()).find("appendage mass (component appendage): its complex "
                                         "modes are at the spin (0, 0, 4)"),
              std::string::npos)
        << e.what();
  }
  st.nominalSpin = Vector3d(0, 0, kW);
  ap.attach = Vector3d(0, 1, 0); // the root 1 m off the axis through the centre of mass
  EXPECT_THROW(solve::ArtificialGravitySystem(st, {ap}, {}), solve::CoupledSystemError);
  ap.attach.setZero();
  ap.component.complexModes->interface.reset();
  EXPECT_THROW(solve::ArtificialGravitySystem(st, {ap}, {}), solve::CoupledSystemError);
}

namespace {

/// Amplitude of the transverse rate's nutation over [t0, t1]: half its range in omega_x.
struct Nutation {
  std::vector<double> t, wx;
  double momentumDrift = 0; // max |H(t) - H(0)| / |H(0)|, H the total angular momentum in N
  double amplitude(double t0, double t1) const { return test::halfRange(t, wx, t0, t1); }
};

/// A rigid station spinning at 1 rad/s about its major axis z (I = 600, 600, 1000), started with
/// a transverse rate of 0.05 rad/s: the body-frame nutation frequency is (1000 - 600)/600 rad/s.
Nutation nutate(const std::optional<solve::WobbleDamper>& damper, double duration,
                double* linearTau = nullptr) {
  solve::SpinningStation st;
  st.mass = 100;
  st.inertia = Eigen::Vector3d(600, 600, 1000).asDiagonal();
  st.nominalSpin = Vector3d(0, 0, 1.0);
  solve::ArtificialGravitySystem sys(st, {}, {}, damper);
  Eigen::VectorXd y = sys.steadyState();
  y[10] += 0.05;
  Nutation n;
  // No external torque: H = C_0 (I omega + h + J (n . omega + alpha') n) is constant (O_B is the
  // centre of mass and the station does not translate), damped or not.
  auto momentum = [&](const Eigen::VectorXd& yt) {
    Vector3d H = st.inertia * yt.segment<3>(10);
    if (damper) {
      const double a = yt[sys.damperOffset()], ad = yt[sys.damperOffset() + 1];
      const Vector3d e1 = damper->momentumDirection.normalized(), e2 = Vector3d::UnitZ().cross(e1);
      H += damper->momentum * (std::cos(a) * e1 + std::sin(a) * e2) +
           damper->gimbalInertia * (yt[12] + ad) * Vector3d::UnitZ();
    }
    return Vector3d(solve::CoupledSystem::attitude(yt.data()) * H);
  };
  const Vector3d H0 = momentum(y);
  test::rungeKutta4(
      sys, y, 0.01, static_cast<int>(duration / 0.01), [&](double t, const Eigen::VectorXd& yt) {
        n.t.push_back(t);
        n.wx.push_back(yt[10]);
        n.momentumDrift = std::max(n.momentumDrift, (momentum(yt) - H0).norm() / H0.norm());
      });
  if (linearTau) { // the nutation pair of the Jacobian at the final (settled) state
    const Index m = y.size();
    Eigen::MatrixXd J(m, m);
    Eigen::VectorXd f0(m), f1(m), yp = y;
    sys.derivatives(duration, y.data(), f0.data());
    for (Index j = 0; j < m; ++j) {
      const double h = 1e-7 * std::max(1.0, std::abs(y[j]));
      yp = y;
      yp[j] += h;
      sys.derivatives(duration, yp.data(), f1.data());
      J.col(j) = (f1 - f0) / h;
    }
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(J).eigenvalues();
    double slowest = 0; // the least damped oscillatory pair near the nutation frequency
    for (Index k = 0; k < m; ++k)
      if (std::abs(ev[k].imag()) > 1e-3 && ev[k].real() < -1e-6) // not the attitude kinematics
        slowest = slowest == 0 ? ev[k].real() : std::max(slowest, ev[k].real());
    *linearTau = slowest < 0 ? -1 / slowest : 0;
  }
  return n;
}

} // namespace

TEST(WobbleDamper, NutationDecaysWithTheDamperAndPersistsWithout) {
  // Without a damper the torque-free axisymmetric body keeps its transverse rate (Euler).
  const Nutation off = nutate(std::nullopt, 120);
  EXPECT_NEAR(off.amplitude(100, 120), 0.05, 1e-6);
  EXPECT_LT(off.momentumDrift, 1e-9);
  solve::WobbleDamper d;
  d.momentum = 20; // 2 % of the spin momentum
  d.gimbalInertia = 1;
  d.spring = 0.45; // gimbal frequency near the body-frame nutation frequency 0.667 rad/s
  // With damping it decays exponentially; the time constant from the decay of the amplitude
  // between two windows agrees with the nutation pair of the linearised system.
  d.damping = 0.4;
  double tauLinear = 0;
  const Nutation on = nutate(d, 240, &tauLinear);
  const double a1 = on.amplitude(40, 60), a2 = on.amplitude(100, 120);
  ASSERT_GT(a1, a2);
  const double tau = 60 / std::log(a1 / a2);
  RecordProperty("time_constant_s", std::to_string(tau));
  RecordProperty("time_constant_linearised_s", std::to_string(tauLinear));
  std::cout << "wobble damper: nutation time constant " << tau << " s (linearised " << tauLinear
            << " s)\n";
  EXPECT_LT(on.amplitude(200, 240), 1e-3 * 0.05);
  EXPECT_LT(on.momentumDrift, 1e-9); // the damper dissipates energy, not momentum
  EXPECT_NEAR(tau, tauLinear, 0.1 * tauLinear);
}

TEST(WobbleDamper, BadParametersAreNamed) {
  solve::SpinningStation st;
  st.mass = 1;
  st.inertia = Eigen::Matrix3d::Identity();
  st.nominalSpin = Vector3d(0, 0, 1);
  solve::WobbleDamper d;
  d.gimbalInertia = 0;
  EXPECT_THROW(solve::ArtificialGravitySystem(st, {}, {}, d), solve::CoupledSystemError);
  d.gimbalInertia = 1;
  d.momentumDirection = Vector3d(0, 0, 2); // on the spin axis
  EXPECT_THROW(solve::ArtificialGravitySystem(st, {}, {}, d), solve::CoupledSystemError);
  d.momentumDirection = Vector3d(1, 0, 0);
  d.damping = -1;
  EXPECT_THROW(solve::ArtificialGravitySystem(st, {}, {}, d), solve::CoupledSystemError);
}
