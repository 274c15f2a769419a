// Switching events through the CVODE driver (solve::simulate over a FirstOrderSystem): a
// bang-bang double integrator x'' = -s with the mode s flipped where x crosses zero, the
// simplest relay loop (a jet pair on a rigid axis with no deadband). From x = 1 at rest the
// motion is a chain of parabolas: x crosses zero at t_k = (2k + 1) sqrt(2), with |x'| = sqrt(2)
// there, and x(t) is known in closed form between crossings. The events must come back at those
// instants and the state must stay on the parabolas; deciding the mode inside the derivatives
// instead (sign(x) there, no event) smears each switch over a step and leaves errors orders of
// magnitude larger.
#include "solve/Simulation.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace flexdyn;

namespace {

class Relay final : public solve::FirstOrderSystem {
public:
  explicit Relay(bool located) : located_(located) {}
  Eigen::Index stateSize() const override { return 2; }
  solve::EvaluationStatus derivatives(double, const double* y, double* yd) override {
    yd[0] = y[1];
    yd[1] = -(located_ ? s_ : (y[0] >= 0 ? 1.0 : -1.0));
    return solve::EvaluationStatus::Ok;
  }
  solve::EvaluationStatus snapshot(double t, const Eigen::VectorXd& y,
                                   solve::Snapshot& out) override {
    Eigen::Vector2d yd;
    derivatives(t, y.data(), yd.data());
    out.acceleration = yd.tail<1>();
    return solve::EvaluationStatus::Ok;
  }
  int eventCount() const override { return located_ ? 1 : 0; }
  solve::EvaluationStatus events(double, const double* y, double* g) override {
    g[0] = y[0];
    return solve::EvaluationStatus::Ok;
  }
  void onEvent(double, Eigen::VectorXd&, const std::vector<int>& crossed) override {
    if (crossed[0] != 0) s_ = -s_;
  }

private:
  bool located_;
  double s_ = 1.0;
};

/// x(t) from x = 1, x' = 0 at t = 0 (closed form, period 4 sqrt(2)).
double exact(double t) {
  const double r = std::sqrt(2.0), T = 4 * r;
  double u = std::fmod(t, T);
  // Quarter by quarter: 1 - u^2/2, then the mirror images.
  if (u <= r) return 1 - u * u / 2;
  if (u <= 3 * r) return -1 + (u - 2 * r) * (u - 2 * r) / 2;
  return 1 - (u - T) * (u - T) / 2;
}

solve::SimulationResult run(Relay& relay, solve::IntegratorKind kind) {
  solve::SimulationOptions o;
  o.duration = 20;
  o.outputInterval = 0.05;
  o.integrator = kind;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return solve::simulate(relay, Eigen::Vector2d(1, 0), o);
}

double worstError(const solve::SimulationResult& r) {
  double worst = 0;
  for (std::size_t k = 0; k < r.time.size(); ++k)
    worst = std::max(worst, std::abs(r.states[k][0] - exact(r.time[k])));
  return worst;
}

} // namespace

TEST(EventLocation, RelaySwitchesAtTheClosedFormInstants) {
  for (const auto kind : {solve::IntegratorKind::Adams, solve::IntegratorKind::BDF}) {
    Relay relay(true);
    const solve::SimulationResult r = run(relay, kind);
    ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
    // Crossings at (2k + 1) sqrt(2) < 20: k = 0..6, alternately falling and rising.
    ASSERT_EQ(r.events.size(), 7u) << solve::toString(kind);
    for (std::size_t k = 0; k < r.events.size(); ++k) {
      EXPECT_NEAR(r.events[k].time, (2.0 * k + 1) * std::sqrt(2.0), 1e-9) << k;
      EXPECT_EQ(r.events[k].function, 0);
      EXPECT_EQ(r.events[k].direction, k % 2 == 0 ? -1 : 1) << k;
    }
    EXPECT_LT(worstError(r), 1e-8) << solve::toString(kind);
  }
}

TEST(EventLocation, AnUnlocatedSwitchIsSmeared) {
  // The same relay deciding its mode inside the derivatives: CVODE steps across each switch.
  Relay located(true), unlocated(false);
  const solve::SimulationResult a = run(located, solve::IntegratorKind::Adams);
  const solve::SimulationResult b = run(unlocated, solve::IntegratorKind::Adams);
  ASSERT_EQ(b.status, solve::SimulationStatus::Success) << b.message;
  EXPECT_TRUE(b.events.empty());
  std::printf("relay, Adams rtol 1e-10: max |x - exact| %.2e with events located, %.2e without; "
              "%ld and %ld steps\n",
              worstError(a), worstError(b), a.steps, b.steps);
  EXPECT_GT(worstError(b), 100 * worstError(a));
}

TEST(EventLocation, FixedStepIntegratorsAreRefusedForAFirstOrderSystem) {
  Relay relay(true);
  solve::SimulationOptions o;
  o.duration = 1;
  o.integrator = solve::IntegratorKind::Newmark;
  o.step = 0.01;
  EXPECT_THROW(solve::simulate(relay, Eigen::Vector2d(1, 0), o), std::invalid_argument);
}
