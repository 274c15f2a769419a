// ReactionJetControl (eq. 26-27) on a rigid single-axis station I theta'' = T s, against the
// phase-plane closed forms (docs/theory.md, "Control systems: reaction jets and the simplified
// CMG"). In the attitude error eps = -theta (command 0) and p = e / K1 = K2 eps + eps', a
// firing s gives eps'' = -s a, a = T / I; on at p = +-P_on = +-theta_DB / K1, off at
// p = +-P_off = +-(theta_DB - h) / K1.
//   First firing from eps0 at rest:  t1 = (sqrt(1 + 2 K2 (K2 eps0 - P_off) / a) - 1) / K2.
//   Hysteresis cycle (h > 0):  coast rate v = h / (2 K1), firing h / (K1 a),
//     coast 2 (2 theta_DB - h) / (K2 h), period 2 (firing + coast),
//     amplitude (2 theta_DB - h) / (2 K1 K2) + h^2 / (8 K1^2 a).
//   Minimum-impulse cycle (K1 a tau_min > h):  v = a tau_min / 2, firing tau_min,
//     coast 2 (P_on - v) / (K2 v), amplitude (P_on - v) / K2 + a tau_min^2 / 8.
// Figure 46's case: 1 deg initial error, 0.5 deg deadband, two 200 lbf jets on a 15 ft arm
// each way (6000 ft lbf); the report gives no inertia, so I = 1e7 slug ft^2 (ours), K1 = 1.5 s,
// K2 = 0.5 1/s, h = 0.1 deg.
#include "control/ReactionJetControl.hpp"
#include "tests/control/BlockAllocations.hpp" // evaluation must not allocate
#include "tests/control/HybridIntegrator.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <numbers>

namespace flexdyn::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kInertia = 1e7; // slug ft^2
constexpr double kThrust = 200;  // lbf
constexpr double kArm = 15;      // ft: 2 x 200 lbf x 15 ft = 6000 ft lbf
constexpr double kTorque = 6000; // ft lbf
constexpr double kA = kTorque / kInertia;
constexpr double kK1 = 1.5, kK2 = 0.5;
constexpr double kDeadband = 0.5 * kDeg;
constexpr double kTimeTol = 1e-9; // s

// A measured number for the test's XML record (--gtest_output=xml).
std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

// Rigid single axis about x: z = (theta, omega); inputs (error = -theta, omega).
struct RigidAxis {
  const ReactionJetParameters* p;
  int size() const { return 2; }
  void sensors(double, const double* z, double* u) const {
    u[0] = -z[0];
    u[1] = z[1];
  }
  void derivatives(double, const double* z, const double* y, double* zdot) const {
    double torque = 0;
    for (std::size_t j = 0; j < p->jets.size(); ++j)
      torque += p->jets[j].sign * p->jets[j].thrust * kArm * y[j];
    zdot[0] = z[1];
    zdot[1] = torque / kInertia;
  }
};

ReactionJetParameters figure46(double hysteresis, double minimumOnTime) {
  ReactionJetParameters p;
  p.channels = {{0, kK1, kK2, kDeadband, hysteresis, minimumOnTime}};
  p.jets = {{0, 1, kThrust}, {0, 1, kThrust}, {0, -1, kThrust}, {0, -1, kThrust}};
  return p;
}

// A change of the firing state: when, to what, and the plant's state there.
struct Switch {
  double t;
  int firing;
  double theta, omega;
};

struct JetRun {
  std::vector<Switch> switches;
  std::vector<test::HybridEvent> events;
  Eigen::VectorXd final;
};

JetRun simulate(const ReactionJetParameters& p, double theta0, double omega0, double duration) {
  ReactionJetControl jets(p);
  RigidAxis plant{&jets.parameters()};
  test::ClosedLoop<RigidAxis> loop(plant, jets);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(loop.size());
  y[0] = theta0;
  y[1] = omega0;
  loop.initialize(0, y);
  JetRun run;
  run.switches.push_back({0, jets.firing(0), theta0, omega0});
  run.events = test::integrateHybrid(loop, 0, y, duration, 0.5, [&](double t, const auto& s) {
    if (jets.firing(0) != run.switches.back().firing)
      run.switches.push_back({t, jets.firing(0), s[0], s[1]});
  });
  run.final = y;
  return run;
}

TEST(ReactionJetControl, RejectsBadParametersByName) {
  const auto bad = [](auto edit, const char* name) {
    ReactionJetParameters p = figure46(0, 0);
    edit(p);
    try {
      ReactionJetControl jets(p);
      ADD_FAILURE() << name << " accepted";
    } catch (const ReactionJetError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  bad([](auto& p) { p.channels.clear(); }, "channels");
  bad([](auto& p) { p.channels[0].axis = 3; }, "channels[0].axis");
  bad([](auto& p) { p.channels.push_back(p.channels[0]); }, "channels[1].axis");
  bad([](auto& p) { p.channels[0].k1 = 0; }, "channels[0].k1");
  bad([](auto& p) { p.channels[0].k2 = -1; }, "channels[0].k2");
  bad([](auto& p) { p.channels[0].deadband = NAN; }, "channels[0].deadband");
  bad([](auto& p) { p.channels[0].hysteresis = 2 * kDeadband; }, "channels[0].hysteresis");
  bad([](auto& p) { p.channels[0].minimumOnTime = -1; }, "channels[0].minimumOnTime");
  bad([](auto& p) { p.jets.clear(); }, "jets");
  bad([](auto& p) { p.jets[1].axis = 2; }, "jets[1].axis");
  bad([](auto& p) { p.jets[2].sign = 0; }, "jets[2].sign");
  bad([](auto& p) { p.jets[3].thrust = 0; }, "jets[3].thrust");
  bad([](auto& p) { p.jets.resize(2); }, "of each sign");
  EXPECT_THROW(ReactionJetControl(figure46(0, 0.0 / 0.0)), std::invalid_argument);
}

TEST(ReactionJetControl, SignalsNamesAndSigns) {
  ReactionJetParameters p;
  p.channels = {{2, 2, 0.1, 0.01}, {0, 1, 1, 0.02}};
  p.jets = {{0, 1, 5}, {0, -1, 5}, {2, -1, 7}, {2, 1, 7}};
  ReactionJetControl jets(p);
  EXPECT_EQ(jets.inputCount(), 4);
  EXPECT_EQ(jets.outputCount(), 6);
  EXPECT_EQ(jets.stateCount(), 4);
  EXPECT_EQ(jets.switchCount(), 6);
  EXPECT_EQ(jets.outputNames(), (std::vector<std::string>{"jet0_on", "jet1_on", "jet2_on",
                                                          "jet3_on", "firing_z", "firing_x"}));
  EXPECT_EQ(jets.stateNames()[3], "jet3_impulse");
  // z: e = 2 (0.1 * 0.2 - (-0.01)) = 0.06 > 0.01 fires +1; x: e = 1 (-0.05 - 0) fires -1.
  const double u[4] = {0.2, -0.01, -0.05, 0};
  double x[4] = {1, 1, 1, 1}, y[6], xdot[4];
  EXPECT_DOUBLE_EQ(jets.equivalentError(0, u), 0.06);
  jets.initialize(0, u, x);
  double g[6];
  EXPECT_EQ(test::evaluationAllocations(jets, 0, x, u, xdot, y, g), 0);
  EXPECT_EQ((std::vector<double>(y, y + 6)), (std::vector<double>{0, 1, 0, 1, 1, -1}));
  EXPECT_EQ((std::vector<double>(xdot, xdot + 4)), (std::vector<double>{0, 5, 0, 7}));
  EXPECT_EQ((std::vector<double>(x, x + 4)), (std::vector<double>(4, 0)));
}

TEST(ReactionJetControl, Figure46FirstFiringAndHysteresisLimitCycle) {
  const double h = 0.1 * kDeg, eps0 = 1 * kDeg;
  const JetRun run = simulate(figure46(h, 0), -eps0, 0, 2000);
  const double pOff = (kDeadband - h) / kK1;
  const double t1 = (std::sqrt(1 + 2 * kK2 * (kK2 * eps0 - pOff) / kA) - 1) / kK2;
  ASSERT_GE(run.switches.size(), 40u);
  EXPECT_EQ(run.switches[0].firing, 1); // 0.75 deg > 0.5 deg: firing from t = 0
  EXPECT_EQ(run.switches[1].firing, 0);
  ::testing::Test::RecordProperty("first_firing", sci(run.switches[1].t) + " vs " + sci(t1));
  EXPECT_NEAR(run.switches[1].t, t1, kTimeTol);

  // The cycle attracts with the factor (K2 v / a - 1) / (K2 v / a + 1) = -0.35 per firing;
  // measure the last full cycle.
  const double firing = h / (kK1 * kA);
  const double coast = 2 * (2 * kDeadband - h) / (kK2 * h);
  const double amplitude = (2 * kDeadband - h) / (2 * kK1 * kK2) + h * h / (8 * kK1 * kK1 * kA);
  const auto& s = run.switches;
  std::size_t k = s.size() - 1;
  while (s[k].firing != 1) --k;
  k -= 4; // a +1 firing's start, with the cycle after it complete
  ASSERT_EQ(s[k].firing, 1);
  EXPECT_NEAR(s[k + 1].t - s[k].t, firing, kTimeTol);
  EXPECT_NEAR(s[k + 2].t - s[k + 1].t, coast, kTimeTol);
  ::testing::Test::RecordProperty("period",
                                  sci(s[k + 4].t - s[k].t) + " vs " + sci(2 * (firing + coast)));
  ::testing::Test::RecordProperty("amplitude_deg",
                                  sci((-s[k].theta + s[k].omega * s[k].omega / (2 * kA)) / kDeg) +
                                      " vs " + sci(amplitude / kDeg));
  EXPECT_NEAR(s[k + 4].t - s[k].t, 2 * (firing + coast), kTimeTol);
  // The peak of the firing's parabola: eps + eps'^2 / (2 a), eps = -theta, eps' = -omega.
  EXPECT_NEAR(-s[k].theta + s[k].omega * s[k].omega / (2 * kA), amplitude, 1e-12);
  EXPECT_NEAR(s[k + 2].theta + s[k + 2].omega * s[k + 2].omega / (2 * kA), amplitude, 1e-12);

  // Total impulse = thrust x on-time, per jet.
  double on[3] = {0, 0, 0}; // -1, off, +1
  for (std::size_t i = 0; i < s.size(); ++i)
    on[s[i].firing + 1] += (i + 1 < s.size() ? s[i + 1].t : 2000) - s[i].t;
  const double onPlus = on[2], onMinus = on[0];
  for (int j = 0; j < 4; ++j)
    EXPECT_NEAR(run.final[2 + j], kThrust * (j < 2 ? onPlus : onMinus), 1e-9 * kThrust * 2000);
}

TEST(ReactionJetControl, EventsInOrderAtTheClosedFormInstantsOnTheCycle) {
  // Start on the hysteresis cycle: coasting after a -1 firing, eps = -A0, eps' = v.
  const double h = 0.1 * kDeg;
  const double v = h / (2 * kK1), a0 = (2 * kDeadband - h) / (2 * kK1 * kK2);
  const double firing = h / (kK1 * kA), coast = 2 * (2 * kDeadband - h) / (kK2 * h);
  const JetRun run = simulate(figure46(h, 0), a0, -v, 3 * 2 * (firing + coast) + 1);
  ASSERT_EQ(run.switches.size(), 13u);
  EXPECT_EQ(run.events.size(), 12u); // every located event changes the firing
  const int order[4] = {1, 0, -1, 0};
  for (std::size_t i = 1; i < run.switches.size(); ++i) {
    const std::size_t n = i - 1; // 0: +1 on, 1: off, 2: -1 on, 3: off, ...
    const double expected = (n / 2 + 1) * coast + ((n + 1) / 2) * firing;
    EXPECT_EQ(run.switches[i].firing, order[n % 4]) << i;
    EXPECT_NEAR(run.switches[i].t, expected, kTimeTol) << i;
    EXPECT_GT(run.switches[i].t, run.switches[i - 1].t);
  }
}

TEST(ReactionJetControl, MinimumOnTimeInactiveWhenFiringsAreLonger) {
  const double h = 0.1 * kDeg;
  ASSERT_GT(h / (kK1 * kA), 1.0);
  const JetRun free = simulate(figure46(h, 0), -1 * kDeg, 0, 1000);
  const JetRun held = simulate(figure46(h, 1.0), -1 * kDeg, 0, 1000);
  ASSERT_EQ(free.switches.size(), held.switches.size());
  for (std::size_t i = 0; i < free.switches.size(); ++i) {
    EXPECT_EQ(free.switches[i].firing, held.switches[i].firing);
    EXPECT_NEAR(free.switches[i].t, held.switches[i].t, kTimeTol);
  }
}

TEST(ReactionJetControl, MinimumImpulseLimitCycle) {
  const double tauMin = 1.0, pOn = kDeadband / kK1;
  const double v = kA * tauMin / 2;
  const double coast = 2 * (pOn - v) / (kK2 * v);
  const double amplitude = (pOn - v) / kK2 + kA * tauMin * tauMin / 8;
  // Start coasting after a -1 minimum impulse: eps = (v - P_on) / K2, eps' = v.
  const double eps0 = (v - pOn) / kK2;
  const JetRun run = simulate(figure46(0, tauMin), -eps0, -v, 2 * 2 * (tauMin + coast) + 1);
  const auto& s = run.switches;
  ASSERT_EQ(s.size(), 9u);
  for (std::size_t i = 1; i < s.size(); i += 2) {
    const double start = ((i + 1) / 2) * coast + ((i - 1) / 2) * tauMin;
    EXPECT_EQ(s[i].firing, i % 4 == 1 ? 1 : -1);
    EXPECT_NEAR(s[i].t, start, kTimeTol) << i;
    EXPECT_EQ(s[i + 1].firing, 0);
    EXPECT_NEAR(s[i + 1].t - s[i].t, tauMin, kTimeTol) << i; // off at the minimum on-time
    const double peak = s[i].firing * -s[i].theta + s[i].omega * s[i].omega / (2 * kA);
    EXPECT_NEAR(peak, amplitude, 1e-12);
  }
  ::testing::Test::RecordProperty("min_impulse_period", sci(s[5].t - s[1].t) + " vs " +
                                                            sci(2 * (tauMin + coast)) +
                                                            ", amplitude " + sci(amplitude / kDeg));
  EXPECT_NEAR(s[5].t - s[1].t, 2 * (tauMin + coast), kTimeTol);
  // The off-line crossing inside each minimum on-time was located and ignored.
  EXPECT_GT(run.events.size(), s.size() - 1);
}

TEST(ReactionJetControl, Figure46WithMinimumOnTimeSettlesIntoMinimumImpulses) {
  // h = 0: the first firing ends at the deadband line (t1 > tau_min) with the rate
  // v1 = a t1; the second one too, after 2 (v1 / a - 1 / K2) > tau_min. From then on eps'
  // meets the line with |K2 eps'| < a (where h = 0 and tau_min = 0 would chatter) and every
  // firing is a minimum impulse: the rate changes by s a tau_min.
  const double tauMin = 1.0, eps0 = 1 * kDeg;
  const JetRun run = simulate(figure46(0, tauMin), -eps0, 0, 1500);
  const double t1 = (std::sqrt(1 + 2 * kK2 * (kK2 * eps0 - kDeadband / kK1) / kA) - 1) / kK2;
  const auto& s = run.switches;
  ASSERT_GE(s.size(), 12u);
  EXPECT_NEAR(s[1].t, t1, kTimeTol);
  EXPECT_NEAR(s[3].t - s[2].t, 2 * (t1 - 1 / kK2), kTimeTol);
  for (std::size_t i = 4; i + 1 < s.size(); i += 2) {
    ASSERT_NE(s[i].firing, 0);
    EXPECT_NEAR(s[i + 1].t - s[i].t, tauMin, kTimeTol) << i;
    EXPECT_NEAR(s[i + 1].omega - s[i].omega, s[i].firing * kA * tauMin, 1e-15) << i;
  }
}

} // namespace
} // namespace flexdyn::control
