// The continuous array drive (report Figure 7) on a rigid array, inertia J about the hinge,
// the station fixed: J theta'' = T_A. The closed loop is linear, z = (theta, theta_dot, e_f, m),
//   z' = A_cl z + b theta_c,
// A_cl built here from the block diagram (control/ContinuousArrayDrive.hpp). The block in the
// test's RK4 loop reproduces exp(A_cl t) for a command step and a ramp; the loop is type 1 (no
// step error, ramp error K_B omega_c / A); A_cl is the loop's Jacobian and its eigenvalues are
// the roots of the block diagram's characteristic polynomial. With a torque limit the
// saturation events fall where the exact solution of each mode crosses the limit.
#include "control/ContinuousArrayDrive.hpp"

#include "tests/control/BlockAllocations.hpp"
#include "tests/control/ExpectRejected.hpp"
#include "tests/control/HybridIntegrator.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <complex>
#include <cstdio>

using flexdyn::control::ContinuousArrayDrive;
using flexdyn::control::ContinuousArrayDriveError;
using flexdyn::control::ContinuousDriveParameters;

namespace {

constexpr double kInertia = 5000; // J, kg m^2

// A well-damped drive: K_G G A / J = 0.04 s^-2, back-EMF damping K_G G K_B = 1400 N m s.
ContinuousDriveParameters drive() {
  ContinuousDriveParameters p;
  p.A = 2;
  p.K_B = 14;
  p.T_F = 1;
  p.T_M = 0.5;
  p.G = 0.5;
  p.K_G = 200;
  return p;
}

// The rigid array, y = (theta, theta_dot) before the block's (e_f, m); theta_c = c0 + c1 t.
struct RigidArray {
  double c0 = 0, c1 = 0;

  int size() const { return 2; }
  void sensors(double t, const double* y, double* u) const {
    u[0] = c0 + c1 * t;
    u[1] = y[0];
    u[2] = y[1];
  }
  void derivatives(double, const double* y, const double* out, double* ydot) const {
    ydot[0] = y[1];
    ydot[1] = out[ContinuousArrayDrive::ArrayTorque] / kInertia;
  }
};
using RigidArrayLoop = flexdyn::test::ClosedLoop<RigidArray>;

// A_cl of the linear loop, from Figure 7's equations; `saturated`: the torque row held
// constant (its value enters through the forcing).
Eigen::Matrix4d closedLoop(const ContinuousDriveParameters& p, bool saturated = false) {
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 1) = 1;
  if (!saturated) a(1, 3) = p.K_G * p.G / kInertia;
  a(2, 0) = -1 / p.T_F;
  a(2, 2) = -1 / p.T_F;
  a(3, 1) = -p.K_B / p.T_M;
  a(3, 2) = p.A / p.T_M;
  a(3, 3) = -1 / p.T_M;
  return a;
}

// Exact state at time t of z' = a z + b (c0 + c1 t) + f, by the exponential of the system
// augmented with (c0 + c1 t, c1, 1).
Eigen::Vector4d exact(const Eigen::Matrix4d& a, const Eigen::Vector4d& z0, double c0, double c1,
                      double t, const Eigen::Vector4d& f = Eigen::Vector4d::Zero()) {
  Eigen::Matrix<double, 7, 7> m = Eigen::Matrix<double, 7, 7>::Zero();
  m.topLeftCorner<4, 4>() = a;
  m(2, 4) = 1 / drive().T_F; // b: the command enters the filter
  m.block<4, 1>(0, 6) = f;
  m(4, 5) = 1;
  Eigen::Matrix<double, 7, 1> w;
  w << z0, c0, c1, 1;
  const Eigen::Matrix<double, 7, 7> e = (m * t).exp();
  return (e * w).head<4>();
}

// The first time in (t0, t1) where the unclamped array torque of the exact mode solution
// crosses `level`, by bisection.
template <class Solution> double exactCrossing(Solution&& z, double level, double t0, double t1) {
  const auto g = [&](double t) { return drive().K_G * drive().G * z(t)(3) - level; };
  const double g0 = g(t0);
  for (int i = 0; i < 200 && t1 - t0 > 1e-15 * t1; ++i) {
    const double mid = 0.5 * (t0 + t1);
    ((g(mid) > 0) == (g0 > 0) ? t0 : t1) = mid;
  }
  return t1;
}

} // namespace

TEST(ContinuousArrayDrive, StepResponseIsTheMatrixExponential) {
  ContinuousArrayDrive block(drive());
  const RigidArray array{0.1, 0};
  RigidArrayLoop loop(array, block);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(4);
  const double rest[3] = {0, 0, 0};
  block.initialize(0, rest, y.data() + 2); // at rest, then the command steps to 0.1 rad
  EXPECT_EQ(y.tail<2>().norm(), 0);

  const Eigen::Matrix4d a = closedLoop(drive());
  double worst = 0, worstRate = 0;
  int next = 1;
  flexdyn::test::integrateHybrid(loop, 0, y, 200, 0.01, [&](double t, const Eigen::VectorXd& yy) {
    if (std::abs(t - next) > 1e-9) return;
    const Eigen::Vector4d z = exact(a, Eigen::Vector4d::Zero(), 0.1, 0, t);
    worst = std::max(worst, std::abs(yy(0) - z(0)));
    worstRate = std::max(worstRate, std::abs(yy(1) - z(1)));
    for (int i = 2; i < 4; ++i) EXPECT_NEAR(yy(i), z(i), 1e-10 * (1 + std::abs(z(i)))) << t;
    ++next;
  });
  EXPECT_EQ(next, 201);
  std::printf("step 0.1 rad, dt 0.01 s: max |theta - exact| = %.2e rad, max |rate - exact| = "
              "%.2e rad/s over 200 s\n",
              worst, worstRate);
  EXPECT_LT(worst, 1e-11);
  EXPECT_LT(worstRate, 1e-11);
  // Type 1: no error left from a step (the slowest mode, -0.118 1/s, has decayed by 200 s).
  EXPECT_NEAR(y(0), 0.1, 1e-9);
}

TEST(ContinuousArrayDrive, RampLeavesTheVelocityError) {
  // theta_c = omega_c t (sun tracking at the orbital rate): e -> K_B omega_c / A.
  const double omega = 1.1e-3;
  ContinuousArrayDrive block(drive());
  const RigidArray array{0, omega};
  RigidArrayLoop loop(array, block);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(4);
  const double rest[3] = {0, 0, 0};
  block.initialize(0, rest, y.data() + 2);
  flexdyn::test::integrateHybrid(loop, 0, y, 300, 0.01, [](double, const Eigen::VectorXd&) {});
  const Eigen::Vector4d z = exact(closedLoop(drive()), Eigen::Vector4d::Zero(), 0, omega, 300);
  EXPECT_NEAR(y(0), z(0), 1e-11);
  const double error = omega * 300 - y(0);
  const double closedForm = drive().K_B * omega / drive().A;
  std::printf("ramp %.1e rad/s: error at 300 s %.12e rad, K_B omega / A = %.12e rad\n", omega,
              error, closedForm);
  EXPECT_NEAR(error, closedForm, 1e-12);
  EXPECT_NEAR(y(1), omega, 1e-12);
}

TEST(ContinuousArrayDrive, EigenvaluesAreTheCharacteristicRoots) {
  const ContinuousDriveParameters p = drive();
  ContinuousArrayDrive block(p);
  const RigidArray array{0, 0};
  RigidArrayLoop loop(array, block);
  // The loop's Jacobian by central differences (exact but for round-off: the loop is linear).
  Eigen::Matrix4d jac;
  for (int j = 0; j < 4; ++j) {
    Eigen::Vector4d yp = Eigen::Vector4d::Zero(), ym = yp, fp, fm;
    yp(j) = 1e-3;
    ym(j) = -1e-3;
    loop.derivatives(0, yp.data(), fp.data());
    loop.derivatives(0, ym.data(), fm.data());
    jac.col(j) = (fp - fm) / 2e-3;
  }
  const Eigen::Matrix4d a = closedLoop(p);
  EXPECT_LT((jac - a).norm(), 1e-12 * a.norm());

  // Characteristic polynomial of theta/theta_c = K_G G A / [(1 + T_F s)(J T_M s^3 + J s^2 +
  // K_G G K_B s) + K_G G A], normalised to a monic quartic.
  const double k = p.K_G * p.G;
  const auto poly = [&](std::complex<double> s) {
    return ((1.0 + p.T_F * s) * (kInertia * p.T_M * s * s * s + kInertia * s * s + k * p.K_B * s) +
            k * p.A) /
           (p.T_F * kInertia * p.T_M);
  };
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(a);
  for (int i = 0; i < 4; ++i) {
    const std::complex<double> s = eig.eigenvalues()(i);
    std::printf("closed-loop eigenvalue %+.9f %+.9fi 1/s, |p(s)| = %.1e\n", s.real(), s.imag(),
                std::abs(poly(s)));
    EXPECT_LT(std::abs(poly(s)), 1e-12);
    EXPECT_LT(s.real(), 0); // stable
  }
  // The product of the roots is the constant term: K_G G A / (T_F J T_M).
  std::complex<double> product = 1;
  for (int i = 0; i < 4; ++i) product *= eig.eigenvalues()(i);
  EXPECT_NEAR(product.real(), k * p.A / (p.T_F * kInertia * p.T_M), 1e-14);
}

TEST(ContinuousArrayDrive, TorqueLimitEventsFallOnTheExactCrossings) {
  ContinuousDriveParameters p = drive();
  p.torqueLimit = 20; // N m: a 0.5 rad step asks for more
  ContinuousArrayDrive block(p);
  const RigidArray array{0.5, 0};
  RigidArrayLoop loop(array, block);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(4);
  const double rest[3] = {0, 0, 0};
  block.initialize(0, rest, y.data() + 2);
  // Linear mode from rest: the first crossing of +limit.
  const Eigen::Matrix4d linear = closedLoop(p);
  const auto z1 = [&](double t) { return exact(linear, Eigen::Vector4d::Zero(), 0.5, 0, t); };
  const double t1 = exactCrossing(z1, p.torqueLimit, 0.01, 4);
  // Saturated mode: theta'' = limit / J from z1(t1); leaves when K_G G m falls to the limit.
  Eigen::Vector4d force = Eigen::Vector4d::Zero();
  force(1) = p.torqueLimit / kInertia;
  const Eigen::Matrix4d sat = closedLoop(p, true);
  const Eigen::Vector4d start = z1(t1);
  // theta_c is constant, so the mode's solution depends on t - t1 only.
  const auto z2 = [&](double t) { return exact(sat, start, 0.5, 0, t - t1, force); };
  const double t2 = exactCrossing(z2, p.torqueLimit, t1 + 1e-6, 40);

  double worst = 0;
  int saturatedSteps = 0;
  const auto events = flexdyn::test::integrateHybrid(
      loop, 0, y, 40, 0.001, [&](double t, const Eigen::VectorXd& yy) {
        if (block.saturation() != ContinuousArrayDrive::Saturation::High) return;
        const Eigen::VectorXd out = loop.outputs(t, yy);
        EXPECT_EQ(out[ContinuousArrayDrive::ArrayTorque], p.torqueLimit);
        EXPECT_EQ(out[ContinuousArrayDrive::MotorTorque], p.torqueLimit / p.K_G);
        worst = std::max(worst, (yy.head<4>() - z2(t)).cwiseAbs().maxCoeff());
        ++saturatedSteps;
      });
  for (const auto& e : events)
    std::printf("event at %.9f s: %+d %+d\n", e.t, e.crossed[0], e.crossed[1]);
  // +limit reached and left, then -limit reached and left as the array brakes.
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].crossed[0], 1);
  EXPECT_EQ(events[1].crossed[0], -1);
  EXPECT_EQ(events[2].crossed[1], -1);
  EXPECT_EQ(events[3].crossed[1], 1);
  EXPECT_EQ(block.saturation(), ContinuousArrayDrive::Saturation::Linear);
  std::printf("saturation at %.12f s (exact %.12f), release at %.12f s (exact %.12f), max state "
              "error while saturated %.1e\n",
              events[0].t, t1, events[1].t, t2, worst);
  EXPECT_NEAR(events[0].t, t1, 1e-9);
  EXPECT_NEAR(events[1].t, t2, 1e-9);
  EXPECT_GT(saturatedSteps, 100);
  EXPECT_LT(worst, 1e-9);
}

TEST(ContinuousArrayDrive, RejectsBadParametersByName) {
  const auto expectBad = [](void (*spoil)(ContinuousDriveParameters&), const char* name) {
    flexdyn::test::expectRejected<ContinuousArrayDrive, ContinuousArrayDriveError>(drive(), spoil,
                                                                                   name);
  };
  expectBad([](ContinuousDriveParameters& p) { p.A = 0; }, "A");
  expectBad([](ContinuousDriveParameters& p) { p.K_B = -1; }, "K_B");
  expectBad([](ContinuousDriveParameters& p) { p.T_F = NAN; }, "T_F");
  expectBad([](ContinuousDriveParameters& p) { p.T_M = -0.1; }, "T_M");
  expectBad([](ContinuousDriveParameters& p) { p.G = INFINITY; }, "G");
  expectBad([](ContinuousDriveParameters& p) { p.K_G = 0; }, "K_G");
  expectBad([](ContinuousDriveParameters& p) { p.torqueLimit = 0; }, "torqueLimit");
  EXPECT_THROW(ContinuousArrayDrive(ContinuousDriveParameters{}), std::invalid_argument);
}

TEST(ContinuousArrayDrive, EvaluationsAllocateNothing) {
  ContinuousDriveParameters p = drive();
  p.torqueLimit = 10;
  ContinuousArrayDrive block(p);
  const double u[3] = {0.2, 0.1, 0.01};
  double x[2], xdot[2], y[3], g[2];
  block.initialize(0, u, x);
  EXPECT_EQ(flexdyn::test::evaluationAllocations(block, 0, x, u, xdot, y, g), 0);
  EXPECT_EQ(block.stateNames().size(), 2u);
  EXPECT_EQ(block.outputNames().size(), 3u);
}
