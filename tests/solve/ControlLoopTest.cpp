// The control systems closed around the coupled structure (solve/ControlLoop.hpp):
//  - a held hinge (the stuck drive's constraint) against the same appendage fixed, and its
//    torque against the explicit hinge torque that gives the same motion;
//  - reaction jets on a rigid station (the report's Figure 46 set-up): the first firing against
//    its closed form, the limit cycle against the rigid single-axis closed form, and the firing
//    instants by Adams and by Newmark;
//  - the on-off drive with Coulomb friction on a flexible cantilever (Figure 47's set-up): the
//    array driven to the null and stuck, angular momentum kept, and the energy dissipated equal
//    to the friction work integrated from the outputs;
//  - a continuous drive under Newmark and generalized-alpha: second order with the controller's
//    states; discrete (sampled) outputs held between samples.
#include "solve/ControlLoop.hpp"
#include "solve/Simulation.hpp"

#include "CoupledModels.hpp"
#include "tests/solve/AllocationCounter.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <gtest/gtest.h>
#include <sstream>

using namespace flexdyn;

namespace {

constexpr double deg = M_PI / 180.0;

/// A rigid station, 1e4 slug, principal inertias diag(1e6, 2e6, 5e5) slug ft^2 at O_S.
synth::StationModel rigidStation() {
  synth::StationModel st;
  st.name = "station";
  st.rigid.mass = 1e4;
  st.rigid.inertia = Eigen::Vector3d(1e6, 2e6, 5e5).asDiagonal();
  return st;
}

/// The station's z-axis jets (Figure 46): two pairs of 200 lbf jets on the x axis at +-15 ft,
/// each pair a 6000 ft lbf couple about z, one pair per sign.
std::vector<solve::JetMount> zJets(control::ReactionJetParameters& p) {
  std::vector<solve::JetMount> m;
  for (int sign : {+1, -1})
    for (double x : {15.0, -15.0}) {
      p.jets.push_back({2, sign, 200.0});
      m.push_back({std::nullopt, {x, 0, 0}, {0, sign * (x > 0 ? 1.0 : -1.0), 0}});
    }
  return m;
}

struct JetCase {
  double k1 = 2, k2 = 0.5, deadband = 0.5 * deg, hysteresis = 0.1 * deg;
  double a = 6000.0 / 5e5; // T / I_z
};

solve::SimulationResult runJets(solve::IntegratorKind kind, double duration, double step = 0) {
  solve::CoupledSystem sys(rigidStation(), {}, {}, {});
  const JetCase c;
  control::ReactionJetParameters p;
  p.channels.push_back({2, c.k1, c.k2, c.deadband, c.hysteresis, 0});
  std::vector<solve::JetMount> mounts = zJets(p);
  solve::ControlLoop loop(sys, {});
  loop.addReactionJets("rcs", p, {}, mounts);
  Eigen::VectorXd ys = sys.restState();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.0 * deg, Eigen::Vector3d::UnitZ()));
  ys.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  solve::SimulationOptions o;
  o.duration = duration;
  o.outputInterval = 1.0;
  o.integrator = kind;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.step = step;
  return solve::simulate(loop, loop.initialState(0, ys), o);
}

} // namespace

TEST(ControlLoop, HeldHingeMovesAsTheFixedAppendage) {
  // The held hinge's constraint against an independent model: the same wing fixed (no hinge
  // axis) on the same flexible station, from the same state: every other acceleration agrees.
  // Then the held torque, applied as an explicit hinge torque with the hinge released, gives
  // the same accelerations and zero hinge acceleration.
  const synth::StationModel st = test::floatingCore();
  const auto wing = test::floatingWing();
  const Eigen::Matrix3d toY =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const synth::AppendageModel am{"wing", wing, {0, 1, 2}, 11, Eigen::Vector3d::Zero(), toY};
  solve::CoupledSystem hinged(st, {{am, {{0, 0, 1}}, std::nullopt, {}}}, {}, {});
  solve::CoupledSystem fixed(st, {{am, {}, std::nullopt, {}}}, {}, {});
  Eigen::VectorXd yf = fixed.restState();
  for (Eigen::Index i = 7; i < fixed.nq(); ++i) yf[i] = 0.01 * std::sin(1.0 + i);
  for (Eigen::Index i = 0; i < fixed.nu(); ++i) yf[fixed.nq() + i] = 0.02 * std::cos(2.0 + i);
  // The hinged state: the same, with hinge angle and rate zero (speed index 6 + 4).
  const Eigen::Index h = hinged.hingeOffset(0);
  ASSERT_EQ(h, 10);
  Eigen::VectorXd yh(hinged.stateSize());
  yh << yf.head(h + 1), 0.0, yf.segment(h + 1, fixed.nq() - h - 1), yf.segment(fixed.nq(), h), 0.0,
      yf.tail(fixed.nu() - h);
  hinged.holdHinge(0, 0, true);
  Eigen::VectorXd dh(hinged.stateSize()), df(fixed.stateSize());
  ASSERT_EQ(hinged.derivatives(0, yh.data(), dh.data()), solve::EvaluationStatus::Ok);
  ASSERT_EQ(fixed.derivatives(0, yf.data(), df.data()), solve::EvaluationStatus::Ok);
  const Eigen::VectorXd ah = dh.tail(hinged.nu()), af = df.tail(fixed.nu());
  EXPECT_LT(std::abs(ah[h]), 1e-14 * af.norm());
  Eigen::VectorXd ahOther(fixed.nu());
  ahOther << ah.head(h), ah.tail(fixed.nu() - h);
  EXPECT_LT((ahOther - af).norm(), 1e-10 * af.norm()) << ahOther.transpose() << "\n"
                                                      << af.transpose();
  const double lambda = hinged.holdingTorque(0, 0);
  EXPECT_GT(std::abs(lambda), 0.0);
  hinged.holdHinge(0, 0, false);
  EXPECT_EQ(hinged.holdingTorque(0, 0), 0.0);
  hinged.controlForce()[h] = lambda;
  Eigen::VectorXd dr(hinged.stateSize());
  ASSERT_EQ(hinged.derivatives(0, yh.data(), dr.data()), solve::EvaluationStatus::Ok);
  EXPECT_LT((dr - dh).norm(), 1e-10 * dh.norm());
}

TEST(ControlLoop, ReactionJetsFirstFiringAndLimitCycleMatchTheRigidClosedForm) {
  // Figure 46's set-up: 1 deg error, deadband 0.5 deg (hysteresis 0.1 deg, without which eq. 26
  // chatters on the switching line), 6000 ft lbf about z on I_z = 5e5 slug ft^2.
  const JetCase c;
  const solve::SimulationResult r = runJets(solve::IntegratorKind::Adams, 400);
  ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  ASSERT_GE(r.events.size(), 8u);
  // First firing (from t = 0, torque -T): attitude theta0 - a t^2/2, so the channel's error
  // e = K1 (K2 (a t^2/2 - theta0) + a t) rises to the off line -(theta_DB - h) at the root of
  // (K2 a / 2) t^2 + a t + (theta_DB - h)/K1 - K2 theta0 = 0.
  const double A = 0.5 * c.k2 * c.a, B = c.a,
               C = (c.deadband - c.hysteresis) / c.k1 - c.k2 * 1.0 * deg;
  const double tOff = (-B + std::sqrt(B * B - 4 * A * C)) / (2 * A);
  EXPECT_NEAR(r.events[0].time, tOff, 1e-8);
  // The limit cycle, firing by firing and coast by coast, against the rigid closed forms
  // with the coasting rate omega read from an output inside the coast (constant there):
  //  - a coast lasts |de| / (K1 K2 |omega|), de from the off line +-(theta_DB - h) just left to
  //    the on line +-theta_DB of the next firing's side (e' = -K1 K2 omega);
  //  - a firing of sign s from rate omega_in lasts the root tau of
  //    K2 a tau^2 / 2 + (K2 s omega_in + a) tau - h / K1 = 0 (e falls back by h).
  // A firing starts on a rising g_up (function 0, s = +1) or a falling g_low (1, s = -1).
  const Eigen::Index wz = 7 + 5;
  const auto rateIn = [&](double from, double to) {
    for (std::size_t i = 0; i < r.time.size(); ++i)
      if (r.time[i] > from && r.time[i] < to) return r.states[i][wz];
    return std::nan("");
  };
  int firings = 0, coasts = 0;
  for (std::size_t i = 1; i + 2 < r.events.size(); i += 2) {
    const solve::SimulationEvent &off = r.events[i - 1], &on = r.events[i], &end = r.events[i + 1];
    const int s = on.function == 0 ? +1 : -1;
    ASSERT_EQ(end.function, on.function); // the same side's off line
    const double w = rateIn(off.time, on.time);
    if (std::isnan(w)) continue; // no output inside this coast
    const double eOff = (off.function == 0 ? 1 : -1) * (c.deadband - c.hysteresis);
    EXPECT_NEAR(on.time - off.time, std::abs(s * c.deadband - eOff) / (c.k1 * c.k2 * std::abs(w)),
                1e-6 * (on.time - off.time))
        << "coast before t = " << on.time;
    const double b = c.k2 * s * w + c.a;
    const double tau =
        (-b + std::sqrt(b * b + 2 * c.k2 * c.a * c.hysteresis / c.k1)) / (c.k2 * c.a);
    EXPECT_NEAR(end.time - on.time, tau, 1e-7) << "firing at t = " << on.time;
    ++coasts;
    ++firings;
  }
  EXPECT_GE(firings, 3);
  // The attitude stays in the deadband's cycle: |e| <= theta_DB, so |phi| <= theta_DB / (K1 K2)
  // + |omega| / K2 after the first firing.
  for (std::size_t i = 0; i < r.time.size(); ++i)
    if (r.time[i] > 10) {
      const Eigen::Quaterniond q(r.states[i][3], r.states[i][4], r.states[i][5], r.states[i][6]);
      const double phi = 2 * std::atan2(q.z(), q.w());
      EXPECT_LE(std::abs(phi),
                c.deadband / (c.k1 * c.k2) + std::abs(r.states[i][wz]) / c.k2 + 1e-9);
    }
  EXPECT_EQ(coasts, firings);
}

TEST(ControlLoop, JetFiringInstantsAgreeAcrossTheIntegrators) {
  // Between events the torque is constant and the rigid motion a parabola, which the
  // trapezoidal rule integrates exactly: the step (0.05 s) splits at each event and the
  // instants agree with CVODE's root-finding (Adams, BDF) to the location tolerances;
  // generalized-alpha (rho 0.5) integrates a parabola exactly too.
  const solve::SimulationResult a = runJets(solve::IntegratorKind::Adams, 150);
  ASSERT_EQ(a.status, solve::SimulationStatus::Success) << a.message;
  ASSERT_GE(a.events.size(), 4u);
  for (const auto kind : {solve::IntegratorKind::BDF, solve::IntegratorKind::Newmark,
                          solve::IntegratorKind::GeneralizedAlpha}) {
    const solve::SimulationResult n = runJets(kind, 150, solve::fixedStep(kind) ? 0.05 : 0);
    ASSERT_EQ(n.status, solve::SimulationStatus::Success) << n.message;
    ASSERT_EQ(a.events.size(), n.events.size()) << solve::toString(kind);
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_NEAR(a.events[i].time, n.events[i].time, 1e-6)
          << solve::toString(kind) << " event " << i;
      EXPECT_EQ(a.events[i].function, n.events[i].function);
      EXPECT_EQ(a.events[i].direction, n.events[i].direction);
    }
  }
}

TEST(ControlLoop, SensorAndActuatorAtAGridSeeTheStationModes) {
  // A CMG sensing and torquing at grid 4 of a flexible station, from rest with station modal
  // displacements only: the sensed error is -Phi_r(4) xi_s (the rigid attitude is the
  // reference's), and the torque T enters as [0; T; Phi_r(4)^T T] (report: "torques ... as
  // input generalized torques to modal degrees of freedom"), Phi_r read from the component's
  // shapes here.
  const synth::StationModel st = test::floatingCore();
  const synth::ComponentModes* core = st.component.get();
  solve::CoupledSystem sys(st, {}, {}, {});
  control::SimplifiedCmgParameters cp;
  for (int a = 0; a < 3; ++a) cp.channels.push_back({a, 100.0, 0.5, 0.5, 1, HUGE_VAL});
  solve::ControlLoop loop(sys, {});
  loop.addCmg("cmg", cp, {4}, 4);
  Eigen::VectorXd ys = sys.restState();
  const Eigen::Vector4d xi(0.01, -0.02, 0.015, 0.005);
  ys.segment<4>(7) = xi;
  const Eigen::VectorXd y = loop.initialState(0, ys);
  Eigen::MatrixXd Phi(3, 4); // rotations of grid 4 in modes 6..9
  for (std::size_t d = 0; d < core->dofs.size(); ++d)
    if (core->dofs[d].grid == 4 && core->dofs[d].component >= 4)
      for (int m = 0; m < 4; ++m)
        Phi(core->dofs[d].component - 4, m) = core->shapes(static_cast<Eigen::Index>(d), 6 + m);
  const Eigen::Vector3d sensed = -Phi * xi;
  ASSERT_GT(sensed.norm(), 1e-4);
  solve::Snapshot snap;
  ASSERT_EQ(loop.snapshot(0, y, snap), solve::EvaluationStatus::Ok);
  const Eigen::VectorXd& s = snap.controlSignals[0]; // attitude_error_x, _y, _z first
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(s[a], sensed[a], 1e-12) << a;
  // The lead-lag starts at rest (w = 0): T = K I r theta, r = tau_lead / tau_lag = 0.5.
  const Eigen::Vector3d T = snap.controlTorque;
  EXPECT_LT((T - 0.5 * 100.0 * 0.5 * sensed).norm(), 1e-12);
  const Eigen::VectorXd& Q = sys.controlForce();
  EXPECT_LT(Q.head<3>().norm(), 1e-15);
  EXPECT_LT((Q.segment<3>(3) - T).norm(), 1e-12 * (1 + T.norm()));
  EXPECT_LT((Q.segment(6, 4) - Phi.transpose() * T).norm(), 1e-12 * (1 + T.norm()));
}

namespace {

/// Figure 47's set-up on a smaller scale: the rigid station with the report's flexible
/// cantilever (5 slug, 10 ft, f1 = 2 Hz, 3 modes) on a hinge about z at (0, 10, 0) ft.
std::unique_ptr<solve::CoupledSystem> stationWithArray(int modes = 3) {
  const synth::AppendageModel am{"array",    test::reportCantilever(modes), {0, 1, 2}, std::nullopt,
                                 {0, 10, 0}, Eigen::Matrix3d::Identity()};
  std::vector<std::int64_t> keep;
  for (int k = 0; k < modes; ++k) keep.push_back(k);
  synth::AppendageModel a = am;
  a.modes = keep;
  return std::make_unique<solve::CoupledSystem>(
      rigidStation(), std::vector<solve::AppendageInput>{{a, {{0, 0, 1}}, std::nullopt, {}}},
      std::vector<solve::StationForce>{}, std::vector<std::vector<solve::ForceHistory>>{});
}

/// The hinge's path length sum |dtheta| over the outputs (signal 1): the slipping distance.
double pathLength(const solve::SimulationResult& r) {
  double L = 0;
  for (std::size_t i = 1; i < r.time.size(); ++i)
    L += std::abs(r.snapshots[i].controlSignals[0][1] - r.snapshots[i - 1].controlSignals[0][1]);
  return L;
}

/// The on-off drive of these tests: K_M = 20, theta_eps as given; K_F = 19 overshoots the null
/// by (K_M - K_F) / K_F of the error, inside theta_eps = 1 deg from 12 deg.
control::OnOffDriveParameters onOff(double K_F, double thetaEps) {
  control::OnOffDriveParameters p;
  p.K_M = 20;
  p.K_F = K_F;
  p.thetaEps = thetaEps;
  return p;
}

} // namespace

TEST(ControlLoop, OnOffDriveNullsTheErrorThenSticksWithMomentumAndEnergyAccounted) {
  auto sys = stationWithArray();
  const control::OnOffDriveParameters p = onOff(19, 1 * deg);
  solve::ControlLoop loop(*sys, {});
  solve::DriveCommand cmd;
  cmd.angle = solve::ForceHistory::parse("step:0");
  loop.addOnOffDrive("drive", p, 0, 0, cmd);
  Eigen::VectorXd ys = sys->restState();
  const Eigen::Index h = sys->hingeOffset(0), nq = sys->nq();
  ys[h + 1] = -12 * deg;
  solve::SimulationOptions o;
  o.duration = 12;
  o.outputInterval = 1e-3;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  const Eigen::VectorXd y0 = loop.initialState(0, ys);
  const solve::SimulationResult r = solve::simulate(loop, y0, o);
  ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  // Signals: command, angle, rate, holding_torque, motor_work, friction_work, array_torque,
  // motor_torque, friction_torque, locked.
  const Eigen::VectorXd& last = r.snapshots.back().controlSignals[0];
  EXPECT_EQ(last[9], 1.0) << "the array sticks";
  EXPECT_LT(std::abs(r.states.back()[nq + h]), 1e-12); // held: zero to round-off
  EXPECT_EQ(last[7], 0.0) << "the motor is off";
  // Past the null by the rigid closed form's (K_M - K_F) / K_F 12 deg (the modes aside).
  EXPECT_NEAR(last[1], (p.K_M - p.K_F) / p.K_F * 12 * deg, 0.05 * deg);
  // The motor goes off at the null (function 0 falling) once; the last event is a stick
  // (function 1 falling); stick-slip at the start is the flexible array's.
  int off = 0;
  for (const solve::SimulationEvent& e : r.events) off += e.function == 0 && e.direction == -1;
  EXPECT_EQ(off, 1);
  EXPECT_EQ(r.events.back().function, 1);
  EXPECT_EQ(r.events.back().direction, -1);
  // While stuck the friction transmits what holds the hinge, within K_F.
  EXPECT_LE(std::abs(last[8]), p.K_F);
  // The drive is internal: angular momentum about the centre of mass is kept.
  const Eigen::Vector3d H0 = sys->invariants(y0.head(sys->stateSize())).angularMomentumCm;
  double scale = 0;
  for (const Eigen::VectorXd& y : r.states) {
    const Eigen::Vector3d H = sys->invariants(y.head(sys->stateSize())).angularMomentumCm;
    scale = std::max(scale, std::abs(y[nq + h]) * 166.0);
    EXPECT_LT((H - H0).norm(), 1e-8 * 166.0) << H.transpose();
  }
  EXPECT_GT(scale, 1.0); // the array did turn
  // Energy: E(t) - E(0) = motor work + friction work (the drive's work states, integral of
  // T theta' dt); the friction work is also -K_F |dtheta| summed over the slipping stretches.
  const double E0 = sys->energy(y0.head(sys->stateSize()));
  for (std::size_t i = 0; i < r.time.size(); i += 100) {
    const Eigen::VectorXd& s = r.snapshots[i].controlSignals[0];
    EXPECT_NEAR(sys->energy(r.states[i].head(sys->stateSize())) - E0, s[4] + s[5], 1e-7 * last[4])
        << "t = " << r.time[i];
  }
  EXPECT_LT(last[5], -0.9 * last[4]);
  EXPECT_NEAR(last[4], p.K_M * 12 * deg, 1e-6 * last[4]); // motor on from -12 deg to the null
  EXPECT_NEAR(last[5], -p.K_F * pathLength(r), 1e-4 * std::abs(last[5]));
}

TEST(ControlLoop, FrictionlessIdleDriveKeepsTheEnergy) {
  // Motor off (the error stays inside theta_eps) and no friction: the hinge swings freely and
  // the energy is constant.
  auto sys = stationWithArray();
  solve::ControlLoop loop(*sys, {});
  loop.addOnOffDrive("drive", onOff(0, 30 * deg), 0, 0, {});
  Eigen::VectorXd ys = sys->restState();
  ys[sys->nq() + sys->hingeOffset(0)] = 0.05;
  ys[sys->modeOffset(0) + 1] = 1e-3;
  solve::SimulationOptions o;
  o.duration = 5;
  o.outputInterval = 0.05;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  const Eigen::VectorXd y0 = loop.initialState(0, ys);
  const solve::SimulationResult r = solve::simulate(loop, y0, o);
  ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  const double E0 = sys->energy(y0.head(sys->stateSize()));
  for (const Eigen::VectorXd& y : r.states)
    EXPECT_NEAR(sys->energy(y.head(sys->stateSize())), E0, 1e-9 * E0);
}

namespace {

/// A 5 deg command to the continuous drive of the flexible array (its first mode: hinged, the
/// system's mode is 11.7 Hz; with three the highest is 93 Hz, which the steps below do not
/// resolve over the run), over `duration`.
solve::SimulationResult runContinuous(solve::IntegratorKind kind, double step, double sample,
                                      double rho = 1, double duration = 1) {
  auto sys = stationWithArray(1);
  control::ContinuousDriveParameters p;
  p.A = 100;
  p.K_B = 20;
  p.T_F = 0.05;
  p.T_M = 0.02;
  p.G = 0.5;
  p.K_G = 1;
  solve::ControlLoop loop(*sys, {});
  solve::DriveCommand cmd;
  cmd.angle = solve::ForceHistory::parse("step:0.0872664626");
  loop.addContinuousDrive("drive", p, 0, 0, cmd, sample);
  solve::SimulationOptions o;
  o.duration = duration;
  o.outputInterval = sample > 0 ? 0.01 : duration;
  o.integrator = kind;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.step = step;
  o.rhoInfinity = rho;
  solve::SimulationResult r = solve::simulate(loop, loop.initialState(0, sys->restState()), o);
  r.snapshots.back().controlSignals.push_back(r.states.back()); // keep the state for the caller
  return r;
}

} // namespace

TEST(ControlLoop, ContinuousDriveKeepsTheFixedStepIntegratorsSecondOrder) {
  // Against Adams at rtol 1e-12: halving the step divides the state error at t = 0.5 s by
  // about 4, controller states included, for the trapezoidal rule and generalized-alpha.
  const Eigen::VectorXd ref =
      runContinuous(solve::IntegratorKind::Adams, 0, 0, 1, 0.5).states.back();
  for (double rho : {1.0, 0.6}) {
    const auto kind =
        rho == 1 ? solve::IntegratorKind::Newmark : solve::IntegratorKind::GeneralizedAlpha;
    std::vector<double> err;
    for (double h : {0.002, 0.001, 0.0005}) {
      const solve::SimulationResult r = runContinuous(kind, h, 0, rho, 0.5);
      ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
      err.push_back((r.states.back() - ref).norm());
    }
    for (std::size_t i = 1; i < err.size(); ++i) {
      EXPECT_GT(err[i - 1] / err[i], 3.5) << "rho " << rho << " h index " << i;
      EXPECT_LT(err[i - 1] / err[i], 4.6) << "rho " << rho << " h index " << i;
    }
  }
}

TEST(ControlLoop, DiscreteDriveHoldsItsOutputBetweenSamples) {
  // Sampled every 0.05 s: the array torque is constant over each sample interval (outputs
  // every 0.01 s), changes at the samples, and Adams and Newmark agree.
  const solve::SimulationResult a = runContinuous(solve::IntegratorKind::Adams, 0, 0.05);
  const solve::SimulationResult n = runContinuous(solve::IntegratorKind::Newmark, 0.00025, 0.05);
  ASSERT_EQ(a.status, solve::SimulationStatus::Success) << a.message;
  ASSERT_EQ(n.status, solve::SimulationStatus::Success) << n.message;
  // Signals: command, angle, rate, filtered_error, motor_drive, motor_work, array_torque, ...
  const Eigen::Index T = 6;
  int changes = 0;
  for (std::size_t i = 1; i < a.time.size(); ++i) { // an output at a sample time: before it
    const double ta = a.time[i - 1];
    const bool sameInterval = std::ceil(ta / 0.05 - 1e-9) == std::ceil(a.time[i] / 0.05 - 1e-9);
    const double d = a.snapshots[i].controlSignals[0][T] - a.snapshots[i - 1].controlSignals[0][T];
    if (sameInterval)
      EXPECT_EQ(d, 0.0) << "t = " << a.time[i];
    else
      changes += d != 0.0;
  }
  EXPECT_GE(changes, 15);
  EXPECT_LT((a.states.back() - n.states.back()).norm(), 1e-4 * a.states.back().norm());
}

TEST(ControlLoop, OnOffDriveUnderNewmarkSticksWhereAdamsDoes) {
  // The same Figure 47-like case by Newmark (steps of 0.5 ms split at every event): the motor
  // goes off at the null at the same instant and the array sticks at the same angle.
  const auto run = [](solve::IntegratorKind kind, double step) {
    auto sys = stationWithArray();
    solve::ControlLoop loop(*sys, {});
    loop.addOnOffDrive("drive", onOff(19, 1 * deg), 0, 0, {});
    Eigen::VectorXd ys = sys->restState();
    ys[sys->hingeOffset(0) + 1] = -12 * deg;
    solve::SimulationOptions o;
    o.duration = 10;
    o.outputInterval = 0.5;
    o.integrator = kind;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    o.step = step;
    return solve::simulate(loop, loop.initialState(0, ys), o);
  };
  const solve::SimulationResult a = run(solve::IntegratorKind::Adams, 0);
  const solve::SimulationResult n = run(solve::IntegratorKind::Newmark, 5e-4);
  ASSERT_EQ(a.status, solve::SimulationStatus::Success) << a.message;
  ASSERT_EQ(n.status, solve::SimulationStatus::Success) << n.message;
  const auto motorOff = [](const solve::SimulationResult& r) {
    for (const solve::SimulationEvent& e : r.events)
      if (e.function == 0 && e.direction == -1) return e.time;
    return -1.0;
  };
  EXPECT_NEAR(motorOff(n), motorOff(a), 1e-3);
  const Eigen::VectorXd &sa = a.snapshots.back().controlSignals[0],
                        &sn = n.snapshots.back().controlSignals[0];
  EXPECT_EQ(sn[9], 1.0);
  EXPECT_NEAR(sn[1], sa[1], 1e-3 * std::abs(sa[1]));
}

TEST(ControlLoop, EvaluationsDoNotAllocate) {
  // derivatives() and events() of a loop with jets, a CMG with its momentum loop and both drives
  // (one of them stuck) on the flexible array, after a first evaluation.
  auto sys = stationWithArray();
  solve::ControlLoop loop(*sys, {});
  control::ReactionJetParameters jp;
  jp.channels.push_back({2, 2, 0.5, 0.5 * deg, 0.1 * deg, 0});
  const std::vector<solve::JetMount> mounts = zJets(jp); // adds the jets to jp: before the call
  loop.addReactionJets("rcs", jp, {}, mounts);
  control::SimplifiedCmgParameters cp;
  cp.channels.push_back({0, 1e6, 0.1, 1, 2, 1000});
  cp.cmgLoop = true;
  loop.addCmg("cmg", cp, {}, std::nullopt);
  loop.addOnOffDrive("drive", onOff(19, 1 * deg), 0, 0, {});
  Eigen::VectorXd ys = sys->restState();
  ys[sys->hingeOffset(0) + 1] = -0.5 * deg; // inside theta_eps: stuck
  const Eigen::VectorXd y = loop.initialState(0, ys);
  Eigen::VectorXd yd(y.size());
  std::vector<double> g(static_cast<std::size_t>(loop.eventCount()));
  ASSERT_EQ(loop.derivatives(0, y.data(), yd.data()), solve::EvaluationStatus::Ok);
  const long before = test::allocationCount();
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(loop.derivatives(0.1 * i, y.data(), yd.data()), solve::EvaluationStatus::Ok);
    ASSERT_EQ(loop.events(0.1 * i, y.data(), g.data()), solve::EvaluationStatus::Ok);
  }
  EXPECT_EQ(test::allocationCount() - before, 0);
  EXPECT_TRUE(sys->hingeHeld(0, 0));
}
