// SimplifiedCmg (Figure 9) against closed forms (docs/theory.md, "Control systems: reaction
// jets and the simplified CMG"), integrated here by RK4 with the limiter's events located:
//   lead-lag step (from rest):  c(t) = K I theta0 (1 + (r - 1) e^(-t / tau_lag)),
//     r = tau_lead / tau_lag, so with r K I theta0 > T_max > K I theta0 the limiter starts
//     saturated and lets go at t_s = -tau_lag ln((T_max / (K I theta0) - 1) / (r - 1));
//   lead-lag ramp theta = alpha t:  c(t) = K I alpha (t + (r - 1) tau_lag (1 - e^(-t / tau_lag)));
//   CMG loop step:  T_g(t) = T_c (1 - e^(-s t) (cos w_d t + (s / w_d) sin w_d t)),
//     s = zeta w_n, w_d = w_n sqrt(1 - zeta^2), and H(t) - H0 = -integral T_g =
//     -T_c (t - 2 zeta / w_n
//           + e^(-s t) ((2 zeta / w_n) cos w_d t + ((2 zeta^2 - 1) / w_d) sin w_d t));
//   a rigid axis in the linear regime: x(t) = V exp(Lambda t) V^-1 x(0), from the closed-loop
//     state matrix's eigen-decomposition.
#include "control/SimplifiedCmg.hpp"
#include "tests/control/BlockAllocations.hpp" // evaluation must not allocate
#include "tests/control/HybridIntegrator.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <numbers>

namespace flexdyn::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A measured number for the test's XML record (--gtest_output=xml).
std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// No plant states: the error (and the rate, loop on) are given functions of time.
struct OpenLoop {
  std::function<double(double)> theta;
  bool rateInputs = false;
  int size() const { return 0; }
  void sensors(double t, const double*, double* u) const {
    u[0] = theta(t);
    if (rateInputs) u[1] = u[2] = u[3] = 0;
  }
  void derivatives(double, const double*, const double*, double*) const {}
};

// A rigid single axis about x: z = (attitude, rate); error = -attitude.
struct RigidAxis {
  double inertia;
  bool rateInputs;
  int size() const { return 2; }
  void sensors(double, const double* z, double* u) const {
    u[0] = -z[0];
    if (rateInputs) {
      u[1] = z[1];
      u[2] = u[3] = 0;
    }
  }
  void derivatives(double, const double* z, const double* y, double* zdot) const {
    zdot[0] = z[1];
    zdot[1] = y[0] / inertia;
  }
};

SimplifiedCmgParameters oneAxis(double inertia, double gain, double lead, double lag, double limit,
                                bool loop) {
  SimplifiedCmgParameters p;
  p.channels = {{0, inertia, gain, lead, lag, limit}};
  p.cmgLoop = loop;
  return p;
}

TEST(SimplifiedCmg, RejectsBadParametersByName) {
  const auto bad = [](auto edit, const char* name) {
    SimplifiedCmgParameters p = oneAxis(1e6, 0.01, 10, 1, 1000, true);
    edit(p);
    try {
      SimplifiedCmg cmg(p);
      ADD_FAILURE() << name << " accepted";
    } catch (const CmgError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  bad([](auto& p) { p.channels.clear(); }, "channels");
  bad([](auto& p) { p.channels[0].axis = -1; }, "channels[0].axis");
  bad([](auto& p) { p.channels.push_back(p.channels[0]); }, "channels[1].axis");
  bad([](auto& p) { p.channels[0].inertia = 0; }, "channels[0].inertia");
  bad([](auto& p) { p.channels[0].gain = kInf; }, "channels[0].gain");
  bad([](auto& p) { p.channels[0].leadTime = -1; }, "channels[0].leadTime");
  bad([](auto& p) { p.channels[0].lagTime = 0; }, "channels[0].lagTime");
  bad([](auto& p) { p.channels[0].torqueLimit = NAN; }, "channels[0].torqueLimit");
  bad([](auto& p) { p.naturalFrequency = 0; }, "naturalFrequency");
  bad([](auto& p) { p.dampingRatio = -0.7; }, "dampingRatio");
  bad([](auto& p) { p.initialMomentum[1] = NAN; }, "initialMomentum");
}

TEST(SimplifiedCmg, SignalsAndNames) {
  SimplifiedCmgParameters p;
  p.channels = {{2, 3e6, 0.01, 10, 1, 500}, {0, 1e6, 0.02, 10, 1, 1000}};
  EXPECT_EQ(SimplifiedCmg(p).stateCount(), 2);
  EXPECT_EQ(SimplifiedCmg(p).inputCount(), 2);
  p.cmgLoop = true;
  SimplifiedCmg cmg(p);
  EXPECT_EQ(cmg.stateCount(), 9);
  EXPECT_EQ(cmg.inputCount(), 5);
  EXPECT_EQ(cmg.outputCount(), 5);
  EXPECT_EQ(cmg.stateNames(),
            (std::vector<std::string>{"leadlag_z", "leadlag_x", "cmg_torque_z", "cmg_torque_rate_z",
                                      "cmg_torque_x", "cmg_torque_rate_x", "cmg_momentum_x",
                                      "cmg_momentum_y", "cmg_momentum_z"}));
  EXPECT_EQ(cmg.outputNames(),
            (std::vector<std::string>{"torque_x", "torque_y", "torque_z", "commanded_torque_z",
                                      "commanded_torque_x"}));
  // z: 10 x 3e6 x 0.01 x 0.001 = 300 (linear); x: 10 x 1e6 x 0.02 x 0.01 = 2000 (saturated).
  const double u[5] = {0.001, 0.01, 0.1, 0.2, 0.3};
  double x[9], y[5], xdot[9], g[2];
  cmg.initialize(0, u, x);
  x[2] = 50;                    // T_g,z
  x[4] = -20;                   // T_g,x
  x[6] = 1, x[7] = 2, x[8] = 3; // H
  EXPECT_EQ(test::evaluationAllocations(cmg, 0, x, u, xdot, y, g), 0);
  EXPECT_EQ(cmg.saturation(0), 0);
  EXPECT_EQ(cmg.saturation(1), 1);
  EXPECT_NEAR(y[3], 300, 1e-9);
  EXPECT_EQ(y[4], 1000);
  // Station torque T_g - omega x H, omega = (0.1, 0.2, 0.3), H = (1, 2, 3): omega x H = 0.
  EXPECT_NEAR(y[0], -20, 1e-12);
  EXPECT_NEAR(y[1], 0, 1e-12);
  EXPECT_NEAR(y[2], 50, 1e-12);
  EXPECT_EQ(xdot[6], 20);
  EXPECT_EQ(xdot[7], 0);
  EXPECT_EQ(xdot[8], -50);
  EXPECT_NEAR(g[0], 300 - 500, 1e-9);
  EXPECT_NEAR(g[1], 2000 - 1000, 1e-9);
}

TEST(SimplifiedCmg, LeadLagStepResponse) {
  const double inertia = 2e6, gain = 0.01, lead = 8, lag = 2, theta0 = 0.01;
  SimplifiedCmg cmg(oneAxis(inertia, gain, lead, lag, kInf, false));
  OpenLoop plant{[&](double) { return theta0; }};
  test::ClosedLoop<OpenLoop> loop(plant, cmg);
  Eigen::VectorXd y(loop.size());
  loop.initialize(0, y);
  double worst = 0;
  test::integrateHybrid(loop, 0, y, 10, 0.01, [&](double t, const Eigen::VectorXd& s) {
    const double exact = gain * inertia * theta0 * (1 + (lead / lag - 1) * std::exp(-t / lag));
    worst = std::max(worst, std::abs(loop.outputs(t, s)[0] - exact));
  });
  RecordProperty("leadlag_max_error", sci(worst));
  EXPECT_LT(worst, 1e-9 * gain * inertia * theta0);
}

TEST(SimplifiedCmg, LimiterSaturationInstants) {
  const double inertia = 2e6, gain = 0.01, lead = 8, lag = 2, limit = 500;
  const double r = lead / lag, kI = gain * inertia;
  // A step: starts saturated (K I r theta0 = 800), lets go at t_s.
  {
    const double theta0 = 0.01;
    SimplifiedCmg cmg(oneAxis(inertia, gain, lead, lag, limit, false));
    OpenLoop plant{[&](double) { return theta0; }};
    test::ClosedLoop<OpenLoop> loop(plant, cmg);
    Eigen::VectorXd y(loop.size());
    loop.initialize(0, y);
    EXPECT_EQ(cmg.saturation(0), 1);
    bool heldAtLimit = true;
    const auto events = test::integrateHybrid(loop, 0, y, 10, 0.01, [&](double t, auto& s) {
      if (cmg.saturation(0) == 1) heldAtLimit = heldAtLimit && loop.outputs(t, s)[0] == limit;
    });
    const double ts = -lag * std::log((limit / (kI * theta0) - 1) / (r - 1));
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].crossed[0], -1);
    RecordProperty("desaturation", sci(events[0].t - ts));
    EXPECT_NEAR(events[0].t, ts, 1e-9);
    EXPECT_EQ(cmg.saturation(0), 0);
    EXPECT_TRUE(heldAtLimit);
  }
  // A negative ramp: saturates at -T_max where c(t) = -T_max (Newton on the closed form).
  {
    const double alpha = -0.002;
    SimplifiedCmg cmg(oneAxis(inertia, gain, lead, lag, limit, false));
    OpenLoop plant{[&](double t) { return alpha * t; }};
    test::ClosedLoop<OpenLoop> loop(plant, cmg);
    Eigen::VectorXd y(loop.size());
    loop.initialize(0, y);
    EXPECT_EQ(cmg.saturation(0), 0);
    const auto events = test::integrateHybrid(loop, 0, y, 20, 0.01, [](double, auto&) {});
    const auto c = [&](double t) {
      return kI * alpha * (t + (r - 1) * lag * (1 - std::exp(-t / lag)));
    };
    const auto dc = [&](double t) { return kI * alpha * (1 + (r - 1) * std::exp(-t / lag)); };
    double ts = 1;
    for (int i = 0; i < 50; ++i) ts -= (c(ts) + limit) / dc(ts);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].crossed[0], 1);
    RecordProperty("saturation", sci(events[0].t - ts));
    EXPECT_NEAR(events[0].t, ts, 1e-9);
    EXPECT_EQ(cmg.saturation(0), -1);
    EXPECT_EQ(loop.outputs(20, y)[0], -limit);
  }
}

TEST(SimplifiedCmg, CmgLoopStepResponseAndMomentum) {
  const double inertia = 1e6, gain = 0.02, theta0 = 0.005, h0 = 300;
  SimplifiedCmgParameters p = oneAxis(inertia, gain, 3, 3, kInf, true); // r = 1: y = theta
  p.initialMomentum = {h0, -40, 7};
  SimplifiedCmg cmg(p);
  OpenLoop plant{[&](double) { return theta0; }, true};
  test::ClosedLoop<OpenLoop> loop(plant, cmg);
  Eigen::VectorXd y(loop.size());
  loop.initialize(0, y);
  const double tc = gain * inertia * theta0;
  const double wn = 2 * std::numbers::pi * 1.414, zeta = 0.707;
  const double s = zeta * wn, wd = wn * std::sqrt(1 - zeta * zeta);
  double worstTorque = 0, worstMomentum = 0;
  test::integrateHybrid(loop, 0, y, 5, 1e-3, [&](double t, const Eigen::VectorXd& x) {
    const double e = std::exp(-s * t);
    const double tg = tc * (1 - e * (std::cos(wd * t) + s / wd * std::sin(wd * t)));
    const double integral =
        tc *
        (t - 2 * zeta / wn +
         e * (2 * zeta / wn * std::cos(wd * t) + (2 * zeta * zeta - 1) / wd * std::sin(wd * t)));
    worstTorque = std::max(worstTorque, std::abs(loop.outputs(t, x)[0] - tg));
    worstMomentum = std::max(worstMomentum, std::abs(x[cmg.momentumIndex()] - (h0 - integral)));
  });
  RecordProperty("cmg_step", sci(worstTorque / tc) + " " + sci(worstMomentum / tc));
  EXPECT_LT(worstTorque, 1e-8 * tc);
  EXPECT_LT(worstMomentum, 1e-8 * tc);
  EXPECT_EQ(y[cmg.momentumIndex() + 1], -40); // uncontrolled axes keep their momentum
  EXPECT_EQ(y[cmg.momentumIndex() + 2], 7);
}

// A rigid station J omega' = tau - omega x J omega with a three-axis CMG: |J omega + H| is the
// magnitude of the (conserved) total angular momentum.
struct RigidStation {
  Eigen::Matrix3d J;
  int size() const { return 3; }
  void sensors(double t, const double* z, double* u) const {
    u[0] = 0.01 * std::sin(0.7 * t);
    u[1] = -0.02 * std::cos(0.3 * t);
    u[2] = 0.015;
    u[3] = z[0], u[4] = z[1], u[5] = z[2];
  }
  void derivatives(double, const double* z, const double* y, double* zdot) const {
    const Eigen::Map<const Eigen::Vector3d> w(z), tau(y);
    Eigen::Map<Eigen::Vector3d> wdot(zdot);
    wdot = J.ldlt().solve(tau - w.cross(J * w));
  }
};

TEST(SimplifiedCmg, StationAndCmgConserveAngularMomentum) {
  SimplifiedCmgParameters p;
  p.channels = {
      {0, 4e5, 0.05, 10, 1, 3000}, {1, 5e5, 0.05, 10, 1, 3000}, {2, 8e5, 0.05, 10, 1, 3000}};
  p.cmgLoop = true;
  p.initialMomentum = {2000, -1500, 4000};
  SimplifiedCmg cmg(p);
  RigidStation plant;
  plant.J << 4e5, 1e4, 0, 1e4, 5e5, -2e4, 0, -2e4, 8e5;
  test::ClosedLoop<RigidStation> loop(plant, cmg);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(loop.size());
  y.head<3>() << 0.01, -0.005, 0.02;
  loop.initialize(0, y);
  const auto total = [&](const Eigen::VectorXd& s) {
    return (plant.J * s.head<3>() + s.segment<3>(3 + cmg.momentumIndex())).norm();
  };
  const double l0 = total(y);
  double worst = 0;
  int saturated = 0;
  test::integrateHybrid(loop, 0, y, 30, 2e-3, [&](double, const Eigen::VectorXd& s) {
    worst = std::max(worst, std::abs(total(s) - l0));
    saturated += cmg.saturation(0) != 0 || cmg.saturation(1) != 0 || cmg.saturation(2) != 0;
  });
  RecordProperty("momentum_drift", sci(worst / l0));
  EXPECT_LT(worst, 1e-10 * l0);
  EXPECT_GT(saturated, 0); // the limiter took part
}

// The closed loop on a rigid axis, linear regime, against the state matrix's eigen-solution.
void checkAgainstEigenSolution(bool cmgLoop) {
  // Unit inertia keeps the state matrix (and its eigenvectors) well scaled; the command is
  // K I y all the same.
  const double inertia = 1, gain = 0.01, lead = 10, lag = 1, theta0 = 0.01;
  const double r = lead / lag;
  SimplifiedCmg cmg(oneAxis(inertia, gain, lead, lag, kInf, cmgLoop));
  RigidAxis plant{inertia, cmgLoop};
  test::ClosedLoop<RigidAxis> loop(plant, cmg);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(loop.size());
  y[0] = theta0;
  loop.initialize(0, y);
  // States (attitude, rate, w[, T_g, T_g']): error = -attitude, c = K I (r e + (1 - r) w).
  const int n = loop.size();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A(0, 1) = 1;
  A(2, 0) = -1 / lag;
  A(2, 2) = -1 / lag;
  if (!cmgLoop) {
    A(1, 0) = -gain * r;
    A(1, 2) = gain * (1 - r);
  } else {
    const double wn = 2 * std::numbers::pi * 1.414, zeta = 0.707;
    A(1, 3) = 1 / inertia;
    A(3, 4) = 1;
    A(4, 0) = -wn * wn * gain * inertia * r;
    A(4, 2) = wn * wn * gain * inertia * (1 - r);
    A(4, 3) = -wn * wn;
    A(4, 4) = -2 * zeta * wn;
    A(5, 3) = -1; // H_x' = -T_g
  }
  Eigen::EigenSolver<Eigen::MatrixXd> eig(A);
  const Eigen::VectorXcd lambda = eig.eigenvalues();
  const Eigen::MatrixXcd V = eig.eigenvectors();
  const Eigen::VectorXcd c0 = V.partialPivLu().solve(y.cast<std::complex<double>>());
  const auto exact = [&](double t) {
    return (V * (lambda.array() * t).exp().matrix().asDiagonal() * c0).real().eval();
  };
  double worst = 0;
  test::integrateHybrid(loop, 0, y, 200, cmgLoop ? 2e-3 : 0.01,
                        [&](double t, const Eigen::VectorXd& s) {
                          worst = std::max(worst, (s - exact(t)).cwiseAbs().maxCoeff());
                        });
  ::testing::Test::RecordProperty("eigen_solution_max_error", sci(worst));
  EXPECT_LT(worst, 1e-9 * theta0);
  // The attitude error's decay rate: the slowest mode's real part, measured over the last
  // damped period of that (complex) pair.
  Eigen::Index slow = -1; // of the attitude loop's modes (not H's zero eigenvalues)
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::abs(lambda[i]) > 1e-12 && (slow < 0 || lambda[i].real() > lambda[slow].real()))
      slow = i;
  ASSERT_GE(slow, 0);
  ASSERT_GT(std::abs(lambda[slow].imag()), 0);
  const double sigma = lambda[slow].real(),
               period = 2 * std::numbers::pi / std::abs(lambda[slow].imag());
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  z[0] = theta0;
  loop.initialize(0, z);
  double before = 0;
  const double t1 = 150;
  test::integrateHybrid(loop, 0, z, t1, 0.01, [](double, auto&) {});
  before = std::hypot(z[0], z[1] / std::abs(lambda[slow]));
  test::integrateHybrid(loop, t1, z, t1 + period, 0.01, [](double, auto&) {});
  const double after = std::hypot(z[0], z[1] / std::abs(lambda[slow]));
  const double measured = std::log(after / before) / period;
  ::testing::Test::RecordProperty("decay_rate", sci(measured) + " vs " + sci(sigma));
  EXPECT_NEAR(measured, sigma, 1e-3 * std::abs(sigma));
  EXPECT_LT(sigma, 0);
}

TEST(SimplifiedCmg, ClosedLoopRigidAxisMatchesEigenvalues) {
  checkAgainstEigenSolution(false);
}

TEST(SimplifiedCmg, ClosedLoopWithCmgLoopMatchesEigenvalues) {
  checkAgainstEigenSolution(true);
}

} // namespace
} // namespace flexdyn::control
