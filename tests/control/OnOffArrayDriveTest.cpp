// The on-off array drive with Coulomb friction (report Figure 8) on a rigid array, inertia J
// about the hinge, the station fixed, an optional disturbance torque d(t) on the array:
//   slipping  J theta'' = T_A + d,     stuck  theta' = 0 (the hinge locked), T_h = -d.
// Figure 47's case (12 deg error): motor on, acceleration (K_M - K_F)/J to the null, motor off,
// deceleration K_F/J to rest, stuck; the instants, the overshoot and the stop position against
// the closed form (constant accelerations: RK4 is exact, so only the event location errs). A
// motor torque below K_F moves nothing; a growing disturbance breaks the hinge loose at K_F;
// through a lag the motor breaks it loose at -T_L ln(1 - K_F/K_M). Friction work (and motor
// work) against the kinetic energy.
#include "control/OnOffArrayDrive.hpp"

#include "tests/control/BlockAllocations.hpp"
#include "tests/control/ExpectRejected.hpp"
#include "tests/control/HybridIntegrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using flexdyn::control::OnOffArrayDrive;
using flexdyn::control::OnOffArrayDriveError;
using flexdyn::control::OnOffDriveParameters;

namespace {

constexpr double kInertia = 3000; // J, kg m^2
constexpr double kDeg = std::numbers::pi / 180;
constexpr double kError0 = 12 * kDeg; // Figure 47's initial array error

OnOffDriveParameters drive() {
  OnOffDriveParameters p;
  p.K_M = 50;            // N m
  p.K_F = 40;            // N m
  p.thetaEps = 5 * kDeg; // above the overshoot e0 (K_M - K_F) / K_F = 3 deg: one stop
  return p;
}

// y = (theta, theta_dot, [lag], W_f, W_m): the works of friction and motor, int T theta_dot.
struct RigidArrayLoop {
  OnOffArrayDrive& block;
  double command = kError0;   ///< theta_c for t > 0
  double atZero = kError0;    ///< theta_c at t = 0 (a step: different)
  double disturbanceRate = 0; ///< d(t) = rate t

  int n() const { return block.stateCount(); }
  int size() const { return 4 + n(); }
  int switchCount() const { return block.switchCount(); }
  void inputs(double t, const double* y, double* u) const {
    u[OnOffArrayDrive::ThetaCommand] = t > 0 ? command : atZero;
    u[OnOffArrayDrive::Theta] = y[0];
    u[OnOffArrayDrive::ThetaRate] = y[1];
    u[OnOffArrayDrive::HoldingTorque] = -disturbanceRate * t; // rigid, at rest: hold d
  }
  void outputs(double t, const double* y, double* out) const {
    double u[4];
    inputs(t, y, u);
    block.outputs(t, y + 2, u, out);
  }
  void derivatives(double t, const double* y, double* ydot) const {
    double u[4], out[4];
    inputs(t, y, u);
    block.outputs(t, y + 2, u, out);
    const bool locked = out[OnOffArrayDrive::Locked] == 1;
    ydot[0] = y[1];
    ydot[1] = locked ? 0 : (out[OnOffArrayDrive::ArrayTorque] + disturbanceRate * t) / kInertia;
    block.derivatives(t, y + 2, u, ydot + 2);
    ydot[2 + n()] = out[OnOffArrayDrive::FrictionTorque] * y[1];
    ydot[3 + n()] = out[OnOffArrayDrive::MotorTorque] * y[1];
  }
  void switching(double t, const double* y, double* g) const {
    double u[4];
    inputs(t, y, u);
    block.switching(t, y + 2, u, g);
  }
  void onEvent(double t, double* y, const std::vector<int>& crossed) {
    double u[4];
    inputs(t, y, u);
    block.onEvent(t, y + 2, u, crossed);
    if (block.slipDirection() == 0) y[1] = 0; // solve's constraint: the hinge locks
  }
  Eigen::VectorXd start(double theta0) {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(size());
    y(0) = theta0;
    double u[4];
    inputs(0, y.data(), u);
    block.initialize(0, u, y.data() + 2);
    return y;
  }
};

} // namespace

TEST(OnOffArrayDrive, Figure47CaseStopsWhereTheClosedFormSays) {
  const OnOffDriveParameters p = drive();
  OnOffArrayDrive block(p);
  RigidArrayLoop loop{block};
  Eigen::VectorXd y = loop.start(0);
  EXPECT_EQ(block.motorDirection(), 1);
  EXPECT_EQ(block.slipDirection(), 1); // K_M > K_F: breaks loose at once

  // Closed form: a1 = (K_M - K_F)/J over e0, then a2 = K_F/J to rest.
  const double a1 = (p.K_M - p.K_F) / kInertia, a2 = p.K_F / kInertia;
  const double t1 = std::sqrt(2 * kError0 / a1), w1 = a1 * t1;
  const double t2 = t1 + w1 / a2;
  const double overshoot = w1 * w1 / (2 * a2); // = e0 (K_M - K_F) / K_F
  double atOff[2] = {0, 0};                    // W_f and kinetic energy at motor-off
  double peakRate = 0;
  bool stayedStuck = true;
  const auto events = flexdyn::test::integrateHybrid(
      loop, 0, y, 60, 0.01, [&](double t, const Eigen::VectorXd& yy) {
        peakRate = std::max(peakRate, yy(1));
        if (block.motorDirection() == 0 && atOff[1] == 0) {
          atOff[0] = yy(2);
          atOff[1] = 0.5 * kInertia * yy(1) * yy(1);
        }
        if (t > t2 + 1e-6) stayedStuck = stayedStuck && yy(1) == 0 && block.slipDirection() == 0;
      });
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].crossed[0], -1); // the null: motor off
  EXPECT_EQ(events[1].crossed[1], -1); // the rate through 0: stuck
  std::printf("motor off %.12f s (closed form %.12f), stop %.12f s (%.12f), stop angle %.12f deg "
              "(%.12f); differences %.1e s, %.1e s, %.1e rad\n",
              events[0].t, t1, events[1].t, t2, y(0) / kDeg, (kError0 + overshoot) / kDeg,
              events[0].t - t1, events[1].t - t2, y(0) - kError0 - overshoot);
  EXPECT_NEAR(events[0].t, t1, 1e-9);
  EXPECT_NEAR(events[1].t, t2, 1e-9);
  EXPECT_NEAR(y(0), kError0 + overshoot, 1e-9);
  EXPECT_NEAR(overshoot, kError0 * (p.K_M - p.K_F) / p.K_F, 1e-15);
  EXPECT_NEAR(peakRate, w1, 1e-12);
  EXPECT_TRUE(stayedStuck);
  EXPECT_EQ(y(1), 0);

  double out[4];
  loop.outputs(60, y.data(), out);
  EXPECT_EQ(out[OnOffArrayDrive::Locked], 1);
  EXPECT_EQ(out[OnOffArrayDrive::MotorTorque], 0);
  EXPECT_EQ(out[OnOffArrayDrive::ArrayTorque], 0);

  // Energy: after motor-off friction takes exactly the kinetic energy; over the whole move the
  // motor's work K_M e0 is all lost to friction, K_F (e0 + overshoot).
  const double frictionAfterOff = y(2) - atOff[0];
  std::printf("friction work after motor-off %.12e J, kinetic energy lost %.12e J; motor work "
              "%.12e J, total friction work %.12e J\n",
              frictionAfterOff, -atOff[1], y(3), y(2));
  EXPECT_NEAR(frictionAfterOff, -atOff[1], 1e-9 * atOff[1]);
  EXPECT_NEAR(atOff[1], 0.5 * kInertia * w1 * w1, 1e-9 * atOff[1]);
  EXPECT_NEAR(y(3), p.K_M * kError0, 1e-9 * y(3));
  EXPECT_NEAR(y(2) + y(3), 0, 1e-9 * y(3));
}

TEST(OnOffArrayDrive, MotorBelowFrictionMovesNothing) {
  OnOffDriveParameters p = drive();
  p.K_M = 30; // < K_F
  OnOffArrayDrive block(p);
  RigidArrayLoop loop{block};
  Eigen::VectorXd y = loop.start(0);
  EXPECT_EQ(block.motorDirection(), 1);
  EXPECT_EQ(block.slipDirection(), 0);
  const auto events =
      flexdyn::test::integrateHybrid(loop, 0, y, 100, 0.01, [](double, const Eigen::VectorXd&) {});
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(y(0), 0);
  EXPECT_EQ(y(1), 0);
  double out[4];
  loop.outputs(100, y.data(), out);
  EXPECT_EQ(out[OnOffArrayDrive::Locked], 1);
  EXPECT_EQ(out[OnOffArrayDrive::MotorTorque], 30);
  EXPECT_EQ(out[OnOffArrayDrive::FrictionTorque], -30); // the hinge holds the motor
  EXPECT_EQ(out[OnOffArrayDrive::ArrayTorque], 0);
}

TEST(OnOffArrayDrive, GrowingDisturbanceBreaksTheHingeLooseAtTheFriction) {
  // Motor off (no error); d = c t on the array: stuck until c t = K_F, then
  // J theta'' = c t - K_F, theta = c (t - t_b)^3 / (6 J).
  const OnOffDriveParameters p = drive();
  OnOffArrayDrive block(p);
  RigidArrayLoop loop{block, 0, 0, 2.0};
  Eigen::VectorXd y = loop.start(0);
  EXPECT_EQ(block.motorDirection(), 0);
  EXPECT_EQ(block.slipDirection(), 0);
  const auto events =
      flexdyn::test::integrateHybrid(loop, 0, y, 28, 0.01, [](double, const Eigen::VectorXd&) {});
  ASSERT_EQ(events.size(), 1u);
  const double tb = p.K_F / 2.0;
  std::printf("breakaway %.12f s (closed form %.12f), angle at 28 s %.12e rad (%.12e)\n",
              events[0].t, tb, y(0), 2.0 * std::pow(28 - tb, 3) / (6 * kInertia));
  EXPECT_EQ(events[0].crossed[1], -1);
  EXPECT_NEAR(events[0].t, tb, 1e-9);
  EXPECT_EQ(block.slipDirection(), 1);
  EXPECT_NEAR(y(0), 2.0 * std::pow(28 - tb, 3) / (6 * kInertia), 1e-12);
  EXPECT_NEAR(y(1), 2.0 * std::pow(28 - tb, 2) / (2 * kInertia), 1e-12);
  EXPECT_LT(y(0), p.thetaEps); // the motor stayed off
}

TEST(OnOffArrayDrive, LaggedMotorBreaksLooseWhenItsTorqueReachesTheFriction) {
  // The command steps to 12 deg at t = 0+: motor on, T_m = K_M (1 - exp(-t/T_L)) against a
  // stuck hinge until it reaches K_F.
  OnOffDriveParameters p = drive();
  p.T_L = 2;
  OnOffArrayDrive block(p);
  RigidArrayLoop loop{block, kError0, 0};
  Eigen::VectorXd y = loop.start(0);
  EXPECT_EQ(block.motorDirection(), 0);
  EXPECT_EQ(y(2), 0);
  const auto events =
      flexdyn::test::integrateHybrid(loop, 0, y, 5, 0.001, [](double, const Eigen::VectorXd&) {});
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].crossed[0], 1);
  EXPECT_LT(events[0].t, 1e-14);
  const double tb = -p.T_L * std::log(1 - p.K_F / p.K_M);
  std::printf("lagged motor: breakaway %.12f s (closed form %.12f)\n", events[1].t, tb);
  EXPECT_EQ(events[1].crossed[1], -1);
  EXPECT_NEAR(events[1].t, tb, 1e-9);
  EXPECT_EQ(block.slipDirection(), 1);
  EXPECT_GT(y(1), 0);
}

TEST(OnOffArrayDrive, RejectsBadParametersByName) {
  const auto expectBad = [](void (*spoil)(OnOffDriveParameters&), const char* name) {
    flexdyn::test::expectRejected<OnOffArrayDrive, OnOffArrayDriveError>(drive(), spoil, name);
  };
  expectBad([](OnOffDriveParameters& p) { p.K_M = 0; }, "K_M");
  expectBad([](OnOffDriveParameters& p) { p.K_F = -1; }, "K_F");
  expectBad([](OnOffDriveParameters& p) { p.thetaEps = 0; }, "theta_eps");
  expectBad([](OnOffDriveParameters& p) { p.T_L = NAN; }, "T_L");
  EXPECT_THROW(OnOffArrayDrive(OnOffDriveParameters{}), std::invalid_argument);
}

TEST(OnOffArrayDrive, EvaluationsAllocateNothing) {
  OnOffDriveParameters p = drive();
  p.T_L = 1;
  OnOffArrayDrive block(p);
  const double u[4] = {0.3, 0, 0, 0};
  double x[1], xdot[1], y[4], g[2];
  block.initialize(0, u, x);
  EXPECT_EQ(flexdyn::test::evaluationAllocations(block, 0, x, u, xdot, y, g), 0);
  EXPECT_EQ(block.stateNames().size(), 1u);
  EXPECT_EQ(block.outputNames().size(), 4u);
}
