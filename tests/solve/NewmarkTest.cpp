// The fixed-step Newmark integrator of the coupled system (solve/NewmarkIntegrator.hpp) against
// independent references: CVODE Adams at rtol 1e-12 for second-order convergence on the hinged,
// free-floating station (nonlinear, large hinge angles); the exact energy conservation of the
// trapezoidal rule on a linear undamped system with modes far above 1 / h (unconditional
// stability); step loads against the closed form of a rigid body; the frozen-mass option; no heap
// allocation per step; whole steps per print interval; bad options.
#include "AllocationCounter.hpp"
#include "CoupledModels.hpp"

#include "solve/NewmarkIntegrator.hpp"
#include "solve/Simulation.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <memory>

using namespace flexdyn;

namespace {

/// Newmark (rho = 1) or generalized-alpha with that rho_infinity.
solve::SimulationOptions newmark(double duration, double step, double outputInterval,
                                 double rho = 1.0) {
  solve::SimulationOptions o;
  o.duration = duration;
  o.outputInterval = outputInterval;
  o.integrator =
      rho < 1.0 ? solve::IntegratorKind::GeneralizedAlpha : solve::IntegratorKind::Newmark;
  o.rhoInfinity = rho;
  o.step = step;
  o.rtol = 1e-12; // the Newton test: iteration error far below the discretisation error
  o.atol = 1e-14;
  return o;
}

} // namespace

TEST(Newmark, ConvergesAtSecondOrderOnTheHingedFloatingStation) {
  test::FloatingStation fs = test::floatingStation(false);
  solve::SimulationOptions ref;
  ref.duration = 2.0;
  ref.outputInterval = 2.0;
  ref.rtol = 1e-12;
  ref.atol = 1e-14;
  const solve::SimulationResult a = solve::simulate(*fs.system, fs.y0, ref);
  ASSERT_EQ(a.status, solve::SimulationStatus::Success) << a.message;
  const Eigen::VectorXd& yRef = a.states.back();
  ASSERT_GT(std::abs(yRef[fs.system->hingeOffset(0) + 1] - fs.y0[fs.system->hingeOffset(0) + 1]),
            0.1); // the hinge really turned

  // Trapezoidal, and generalized-alpha: error ~ h^2. With rho_inf = 0 the strongest damping of
  // the modes near h omega ~ 1 leaves h = 0.04 pre-asymptotic (measured order 1.5, then 1.95).
  for (double rho : {1.0, 0.5, 0.0}) {
    std::vector<double> err;
    const double h0 = rho > 0.0 ? 0.04 : 0.02;
    for (double h : {h0, h0 / 2, h0 / 4}) {
      const solve::SimulationResult r =
          solve::simulate(*fs.system, fs.y0, newmark(2.0, h, 2.0, rho));
      ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
      err.push_back((r.states.back() - yRef).cwiseAbs().maxCoeff());
      std::printf("rho_inf %.1f, h = %.3f: %ld steps, %ld evaluations, max |y - y_ref| = %.3e\n",
                  rho, h, r.steps, r.rhsEvaluations, err.back());
    }
    for (std::size_t k = 1; k < err.size(); ++k) {
      const double order = std::log2(err[k - 1] / err[k]);
      EXPECT_NEAR(order, 2.0, 0.15) << "rho_inf " << rho << ", h halved " << k << " times";
    }
  }
}

TEST(Newmark, MomentaAndEnergyDriftShrinkWithTheSquareOfTheStep) {
  // The free-floating station over 20 s: the trapezoidal rule does not conserve the momenta of
  // the nonlinear system exactly, but its drift is a discretisation error, O(h^2).
  test::FloatingStation fs = test::floatingStation(false);
  solve::CoupledSystem& sys = *fs.system;
  const Eigen::Vector3d P0 = sys.linearMomentum(fs.y0);
  const Eigen::Vector3d c0 = sys.centreOfMass(fs.y0);
  const Eigen::Vector3d H0 = sys.angularMomentum(fs.y0, c0);
  const double E0 = sys.energy(fs.y0);
  std::vector<double> dP, dH, dE;
  for (double h : {0.02, 0.01}) {
    const solve::SimulationResult r = solve::simulate(sys, fs.y0, newmark(20.0, h, 1.0));
    ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
    double p = 0, a = 0, e = 0;
    for (std::size_t k = 0; k < r.time.size(); ++k) {
      const Eigen::Vector3d c = c0 + r.time[k] * P0 / sys.totalMass();
      p = std::max(p, (sys.linearMomentum(r.states[k]) - P0).norm() / P0.norm());
      a = std::max(a, (sys.angularMomentum(r.states[k], c) - H0).norm() / H0.norm());
      e = std::max(e, std::abs(sys.energy(r.states[k]) - E0) / E0);
    }
    dP.push_back(p);
    dH.push_back(a);
    dE.push_back(e);
    std::printf("Newmark h = %.2f, 20 s: |dP|/|P| = %.2e, |dH|/|H| = %.2e, |dE|/E = %.2e\n", h, p,
                a, e);
  }
  EXPECT_LT(dH[0], 1e-3);
  EXPECT_LT(dE[0], 1e-3);
  EXPECT_GT(dH[0] / dH[1], 3.0);
  EXPECT_GT(dE[0] / dE[1], 3.0);
  EXPECT_LT(dP[1], std::max(dP[0], 1e-12) * 1.01); // no growth with a shorter step
}

namespace {

/// Station held in inertial space (every rigid speed locked), fixed flexible appendages, no
/// damping: M constant, K diagonal, a linear undamped system. Its elastic block's modes (K, M)
/// dense are the independent reference.
struct HeldStation {
  std::unique_ptr<solve::CoupledSystem> sys;
  Eigen::Index nq = 0, nu = 0, ne = 0;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes;
};

HeldStation heldStation() {
  const auto core = test::beamComponent("core", test::beamSpec(false, 2.0, 60.0, 20.0, 1.5), 12);
  const auto wing = test::beamComponent("wing", test::beamSpec(true, 1.0, 6.0, 8.0, 1.5), 4);
  synth::StationModel st;
  st.name = "core";
  st.component = core;
  st.modes = {6, 7, 8, 9, 10, 11};
  st.rigidDofs = {false, false, false, false, false, false};
  const Eigen::Matrix3d toY =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<solve::AppendageInput> in{
      {{"right", wing, {0, 1, 2, 3}, 11, {}, toY}, {}, std::nullopt, {}},
      {{"left", wing, {0, 1, 2, 3}, 1, {}, toY.transpose()}, {}, std::nullopt, {}}};
  HeldStation h;
  h.sys = std::make_unique<solve::CoupledSystem>(st, in, std::vector<solve::StationForce>{},
                                                 std::vector<std::vector<solve::ForceHistory>>{});
  h.nq = h.sys->nq();
  h.nu = h.sys->nu();
  h.ne = h.nu - 6;
  const Eigen::MatrixXd M = h.sys->massMatrix(h.sys->restState()).bottomRightCorner(h.ne, h.ne);
  const Eigen::MatrixXd K = h.sys->speedStiffness().tail(h.ne).asDiagonal();
  h.modes.compute(K, M);
  return h;
}

/// Spectral radius of generalized-alpha on x'' = -w^2 x at h w = W, from its amplification
/// matrix: (x, v, a)_n+1 = A (x, v, a)_n from the three relations of NewmarkIntegrator.hpp,
/// written out here for one degree of freedom.
Eigen::Matrix3d amplification(double W, double rho) {
  const double am = (2 * rho - 1) / (rho + 1), af = rho / (rho + 1), g = 0.5 + af - am,
               b = 0.25 * (g + 0.5) * (g + 0.5);
  // Unknowns (x1, v1, a1) with h = 1 and w = W (the method is invariant under that scaling).
  Eigen::Matrix3d L, R;
  L << 1, 0, -b, 0, 1, -g, (1 - af) * W * W, 0, 1 - am;
  R << 1, 1, 0.5 - b, 0, 1, 1 - g, -af * W * W, 0, -am;
  return L.inverse() * R;
}

} // namespace

TEST(Newmark, KeepsTheEnergyOfALinearSystemWithModesFarAboveTheStep) {
  // The trapezoidal rule conserves the energy of a linear undamped system exactly (Newmark
  // beta = 1/4, gamma = 1/2) whatever h omega; the step here leaves the top system mode at
  // h omega > 5.
  HeldStation held = heldStation();
  solve::CoupledSystem& sys = *held.sys;
  Eigen::VectorXd y = sys.restState();
  for (Eigen::Index i = 6; i < held.nu; ++i) {
    y[i + 1] = 0.01 * std::cos(static_cast<double>(i));
    y[held.nq + i] = 0.05 * std::sin(static_cast<double>(i));
  }
  const double wMax = std::sqrt(held.modes.eigenvalues().maxCoeff());
  const double h = 5.5 / wMax;

  const double E0 = sys.energy(y);
  const solve::SimulationResult r = solve::simulate(sys, y, newmark(400 * h, h, 40 * h));
  ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  double drift = 0;
  for (const Eigen::VectorXd& yk : r.states)
    drift = std::max(drift, std::abs(sys.energy(yk) - E0) / E0);
  std::printf("h omega_max = 5.5, 400 steps: |dE|/E = %.2e\n", drift);
  EXPECT_LT(drift, 1e-10);
  EXPECT_GT((r.states.back() - y).norm(), 0.01); // it moved
  for (const Eigen::VectorXd& yk : r.states) EXPECT_EQ(yk.segment(held.nq, 6).norm(), 0.0);
}

TEST(Newmark, GeneralizedAlphaDampsAnUnresolvedModeAtItsSpectralRadius) {
  // The top system mode alone (h omega = 5.5 and 200), released from a deflection: each modal
  // coordinate of the linear system follows the one-degree-of-freedom recurrence, so its energy
  // after n steps is that of A^n (x0, 0, -w^2 x0) (amplification(), an independent form of the
  // method). Energy falls by about rho(A)^2 per step, and with rho_inf = 1 not at all; the lowest
  // mode (h omega = 0.06) keeps its energy to O((h omega)^3) per step.
  HeldStation held = heldStation();
  solve::CoupledSystem& sys = *held.sys;
  const Eigen::Index top = held.ne - 1;
  for (Eigen::Index mode : {top, Eigen::Index{0}})
    for (double Wt : {5.5, 200.0}) {
      if (mode == 0 && Wt > 10) continue;
      const double w = std::sqrt(held.modes.eigenvalues()(mode));
      const double h = (mode == top ? Wt : 0.06) / w;
      Eigen::VectorXd y = sys.restState();
      y.segment(7, held.ne) = 0.01 * held.modes.eigenvectors().col(mode);
      const double E0 = sys.energy(y);
      for (double rho : {1.0, 0.8, 0.3, 0.0}) {
        const int n = 20;
        const solve::SimulationResult r = solve::simulate(sys, y, newmark(n * h, h, n * h, rho));
        ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
        const double W = w * h;
        const Eigen::Matrix3d A = amplification(W, rho);
        Eigen::Vector3d x(1.0, 0.0, -W * W); // x0 = 1, at rest, a0 = u'0 (time in units of h)
        for (int k = 0; k < n; ++k) x = A * x;
        const double expected = (x[1] * x[1] + W * W * x[0] * x[0]) / (W * W); // E / E0
        const double got = sys.energy(r.states.back()) / E0;
        const double radius = A.eigenvalues().cwiseAbs().maxCoeff();
        std::printf("mode %ld, h omega %.2f, rho_inf %.1f: spectral radius %.4f, energy after %d "
                    "steps %.6e (one-DOF recurrence %.6e)\n",
                    static_cast<long>(mode), w * h, rho, radius, n, got, expected);
        EXPECT_NEAR(got, expected, 1e-8 + 1e-6 * expected);
        if (mode == top && W > 100) {
          EXPECT_NEAR(radius, rho, 0.03); // -> rho_inf as h omega -> infinity
        }
        if (rho == 1.0) {
          EXPECT_NEAR(got, 1.0, 1e-9);
        }
        if (mode == 0) { // measured 1e-5 (rho_inf 0.8) to 1e-3 (0) over the 20 steps
          EXPECT_NEAR(got, 1.0, 2e-3);
        }
      }
    }
}

TEST(Newmark, StepsWithoutHeapAllocation) {
  test::FloatingStation fs = test::floatingStation(false);
  for (double rho : {1.0, 0.6}) {
    solve::NewmarkIntegrator nm(*fs.system, 1e-8, 1e-10, 0, rho);
    ASSERT_EQ(nm.start(0.0, fs.y0), solve::EvaluationStatus::Ok);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(nm.step(0.01), solve::StepStatus::Ok);
    const long before = test::allocationCount();
    for (int k = 0; k < 20; ++k) // alternating steps: the iteration matrix is rebuilt each time
      ASSERT_EQ(nm.step(k % 2 ? 0.01 : 0.011), solve::StepStatus::Ok);
    EXPECT_EQ(test::allocationCount() - before, 0) << "rho_inf " << rho;
    EXPECT_GE(nm.statistics().matrixUpdates, 20);
  }
}

TEST(Newmark, FillsEachPrintIntervalWithWholeSteps) {
  test::FloatingStation fs = test::floatingStation(false);
  const solve::SimulationResult r = solve::simulate(*fs.system, fs.y0, newmark(1.0, 0.03, 0.1));
  ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  EXPECT_EQ(r.steps, 40); // 4 steps of 0.025 per interval
  ASSERT_EQ(r.time.size(), 11u);
  EXPECT_NEAR(r.time.back(), 1.0, 1e-15);
  // A last, shorter interval (1.05 s): two steps of 0.025; a step longer than the interval: one.
  const solve::SimulationResult p = solve::simulate(*fs.system, fs.y0, newmark(1.05, 0.03, 0.1));
  ASSERT_EQ(p.status, solve::SimulationStatus::Success) << p.message;
  EXPECT_EQ(p.steps, 42);
  ASSERT_EQ(p.time.size(), 12u);
  EXPECT_EQ(p.time.back(), 1.05);
  const solve::SimulationResult l = solve::simulate(*fs.system, fs.y0, newmark(1.0, 0.5, 0.1));
  ASSERT_EQ(l.status, solve::SimulationStatus::Success) << l.message;
  EXPECT_EQ(l.steps, 10);
}

TEST(Newmark, ReportsAnIterationThatDoesNotConverge) {
  // A Newton test no iteration can pass (tolerances far below round-off): the run stops at the
  // first step with IntegratorFailure naming the step, and keeps only what it computed.
  test::FloatingStation fs = test::floatingStation(false);
  solve::SimulationOptions o = newmark(1.0, 0.01, 0.1);
  o.rtol = o.atol = 1e-300;
  const solve::SimulationResult r = solve::simulate(*fs.system, fs.y0, o);
  EXPECT_EQ(r.status, solve::SimulationStatus::IntegratorFailure);
  EXPECT_NE(r.message.find("did not converge in a step of 0.01 (shorten step)"), std::string::npos)
      << r.message;
  EXPECT_EQ(r.failureTime, 0.0);
  ASSERT_EQ(r.states.size(), 1u); // the initial state only
  EXPECT_TRUE(r.states[0].allFinite());
}

TEST(Newmark, RejectsABadStep) {
  test::FloatingStation fs = test::floatingStation(false);
  EXPECT_THROW(solve::simulate(*fs.system, fs.y0, newmark(1.0, 0.0, 0.1)), std::invalid_argument);
  EXPECT_THROW(solve::simulate(*fs.system, fs.y0, newmark(1.0, -0.01, 0.1)), std::invalid_argument);
  solve::NewmarkIntegrator nm(*fs.system, 1e-8, 1e-10);
  ASSERT_EQ(nm.start(0.0, fs.y0), solve::EvaluationStatus::Ok);
  EXPECT_THROW(nm.step(0.0), std::invalid_argument);
  EXPECT_THROW(solve::NewmarkIntegrator(*fs.system, 0.0, 1e-10), std::invalid_argument);
  for (double rho : {-0.1, 1.5, std::nan("")}) {
    EXPECT_THROW(solve::NewmarkIntegrator(*fs.system, 1e-8, 1e-10, 0, rho), std::invalid_argument);
    solve::SimulationOptions o = newmark(1.0, 0.01, 0.1);
    o.integrator = solve::IntegratorKind::GeneralizedAlpha;
    o.rhoInfinity = rho;
    EXPECT_THROW(solve::simulate(*fs.system, fs.y0, o), std::invalid_argument);
  }
}

TEST(Newmark, StepLoadsAreIntegratedExactly) {
  // A rigid body pushed by a force switched on and off: between steps of 0.05 s (0.3337, 0.71 s:
  // the print intervals are cut at the jumps), and at print times that 0.1 k misses by round-off
  // (0.3, 0.7). Each jump is taken on a step end with the force's left and right values, so the
  // trapezoidal rule integrates the piecewise-constant acceleration exactly, and so does
  // generalized-alpha (a = u' between jumps, and a jumps with u'). Reference: closed form,
  // x = a/2 (t - t_on)^2 - a/2 (t - t_off)^2 (for t past each).
  synth::StationModel st;
  st.rigid.mass = 2.0;
  st.rigid.inertia = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  struct Case {
    double on, off;
    long steps; // 20 steps of 0.05, and one more in each interval cut by a jump
  };
  for (const double rho : {1.0, 0.6, 0.0})
    for (const Case c : {Case{0.3337, 0.71, 22}, Case{0.3, 0.7, 20}}) {
      solve::StationForce f;
      f.force = Eigen::Vector3d(3.0, 0.0, 0.0);
      f.history = solve::ForceHistory::parse("step:1@" + std::to_string(c.on) + " + step:-1@" +
                                             std::to_string(c.off));
      solve::CoupledSystem sys(st, {}, {f}, {});
      EXPECT_EQ(sys.forceJumps(), (std::vector<double>{c.on, c.off}));
      const solve::SimulationResult r =
          solve::simulate(sys, sys.restState(), newmark(1.0, 0.05, 0.1, rho));
      ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
      const double a = 1.5;
      double worst = 0;
      for (std::size_t k = 0; k < r.time.size(); ++k) {
        const double t = r.time[k], ton = std::max(t - c.on, 0.0), toff = std::max(t - c.off, 0.0);
        const double x = 0.5 * a * (ton * ton - toff * toff), v = a * (ton - toff);
        worst =
            std::max({worst, std::abs(r.states[k][0] - x), std::abs(r.states[k][sys.nq()] - v)});
      }
      EXPECT_LT(worst, 1e-12) << "on " << c.on << ", rho_inf " << rho;
      EXPECT_EQ(r.steps, c.steps) << "on " << c.on;
    }
}

TEST(Newmark, FrozenMassForSomeStepsIsTheReportsApproximation) {
  // mass_update_steps = k (the report's "updated at multiples of this interval") holds M(theta)
  // for k steps: on the hinged station (hinge rates 0.1-0.3 rad/s) the result departs from the
  // every-step update by an amount that grows with k (measured 1.2e-2 and 5.9e-2 at k = 4, 16:
  // more than the step's own error, 6.3e-3 at h = 0.01) and stays a perturbation.
  test::FloatingStation fs = test::floatingStation(false);
  const solve::SimulationResult exact = solve::simulate(*fs.system, fs.y0, newmark(2.0, 0.01, 2.0));
  ASSERT_EQ(exact.status, solve::SimulationStatus::Success) << exact.message;
  std::vector<double> dev;
  for (int k : {4, 16}) {
    solve::SimulationOptions o = newmark(2.0, 0.01, 2.0);
    o.massUpdateSteps = k;
    const solve::SimulationResult r = solve::simulate(*fs.system, fs.y0, o);
    ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
    dev.push_back((r.states.back() - exact.states.back()).cwiseAbs().maxCoeff());
  }
  std::printf("frozen M for 4, 16 steps: max |y - y_every_step| = %.2e, %.2e\n", dev[0], dev[1]);
  EXPECT_GT(dev[0], 1e-9);
  EXPECT_GT(dev[1], dev[0]);
  EXPECT_LT(dev[1], 0.1); // of states of order 1 (positions 1-2, angles 0.3-0.6 rad)
}
