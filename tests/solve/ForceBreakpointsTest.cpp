// Discontinuities of the applied histories under CVODE (issue 12): a hinge-torque step, the
// corners of a triangular and a half-sine pulse and a CSV table's knots are CVODE stops with a
// restart, so that no multistep history straddles them. The model: a rigid hub with a hinged
// flexible boom (3 modes, 0.5-3.1 Hz) at rest. Reference: classical Runge-Kutta with a step end
// at every breakpoint and the torque of its side. The smooth case: the torque on from t = 0 (from
// rest, a step at T0 is that response delayed by T0).
#include "CoupledModels.hpp"
#include "RungeKutta4.hpp"

#include "solve/ForceHistory.hpp"
#include "solve/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <memory>
#include <unistd.h>

using namespace flexdyn;
namespace fs = std::filesystem;

namespace {

/// Rigid hub, a 5 kg, 8 m boom hinged about z at (2, 1, 0) and driven by `torque`.
std::unique_ptr<solve::CoupledSystem> hingedBoom(const solve::ForceHistory& torque) {
  static const test::ComponentPtr boom = [] {
    fem::UniformBeamSpec s = test::beamSpec(true, 0.5, 5.0, 8.0, 1.5);
    s.units = "length=m mass=kg time=s force=N";
    return test::beamComponent("boom", s, 3);
  }();
  synth::StationModel st;
  st.name = "hub";
  st.rigid.mass = 50;
  st.rigid.inertia = Eigen::Vector3d(100, 80, 120).asDiagonal();
  const synth::AppendageModel am{
      "boom", boom, {0, 1, 2}, std::nullopt, Eigen::Vector3d(2, 1, 0), Eigen::Matrix3d::Identity()};
  return std::make_unique<solve::CoupledSystem>(
      st, std::vector<solve::AppendageInput>{{am, {{0, 0, 1}}, std::nullopt, {}}},
      std::vector<solve::StationForce>{}, std::vector<std::vector<solve::ForceHistory>>{{torque}});
}

/// The system on one side of a breakpoint: time t0 + t, held in [lo, hi].
struct Side {
  solve::CoupledSystem& sys;
  double t0, lo, hi;
  solve::EvaluationStatus derivatives(double t, const double* y, double* ydot) {
    return sys.derivatives(std::clamp(t0 + t, lo, hi), y, ydot);
  }
};

/// Runge-Kutta 4 (steps of at most dt) through `times`, each breakpoint a step end approached
/// with the history just before it and left with the one from it on. The states at `times`.
std::vector<Eigen::VectorXd> reference(solve::CoupledSystem& sys, Eigen::VectorXd y,
                                       const std::vector<double>& times,
                                       const std::vector<double>& breakpoints, double dt) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  struct Event {
    double t;
    bool breakpoint;
  };
  std::vector<Event> events;
  for (double t : times) events.push_back({t, false});
  for (double b : breakpoints) events.push_back({b, true});
  // A breakpoint on a print time first: the step to it sees the history before it.
  std::sort(events.begin(), events.end(), [](Event a, Event b) {
    return a.t < b.t || (a.t == b.t && a.breakpoint && !b.breakpoint);
  });
  std::vector<Eigen::VectorXd> out{y};
  double t = 0, lo = -inf;
  for (const Event& e : events) {
    if (e.t > t) {
      const int n = static_cast<int>(std::ceil((e.t - t) / dt));
      Side side{sys, t, lo, e.breakpoint ? std::nextafter(e.t, -inf) : inf};
      test::rungeKutta4(side, y, (e.t - t) / n, n, [](double, const Eigen::VectorXd&) {});
      t = e.t;
    }
    if (e.breakpoint)
      lo = e.t;
    else if (e.t > 0)
      out.push_back(y);
  }
  return out;
}

/// Largest error of the interface loads (both methods) over the outputs, relative to the
/// reference's peak force and moment.
double loadError(solve::CoupledSystem& sys, const solve::SimulationResult& r,
                 const std::vector<Eigen::VectorXd>& ref) {
  double dF = 0, dM = 0, peakF = 0, peakM = 0;
  solve::Snapshot s;
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    EXPECT_EQ(sys.snapshot(r.time[k], ref[k], s), solve::EvaluationStatus::Ok);
    const solve::Snapshot& c = r.snapshots[k];
    for (const auto& [a, b] : {std::pair{&c.modalAcceleration[0], &s.modalAcceleration[0]},
                               std::pair{&c.modalDisplacement[0], &s.modalDisplacement[0]}}) {
      dF = std::max(dF, (a->force - b->force).norm());
      dM = std::max(dM, (a->moment - b->moment).norm());
      peakF = std::max(peakF, b->force.norm());
      peakM = std::max(peakM, b->moment.norm());
    }
  }
  return std::max(dF / peakF, dM / peakM);
}

struct Outcome {
  long steps = 0, failedSteps = 0, restarts = 0;
  double error = 0;
};

/// CVODE at rtol 1e-10 from rest over `duration` (print interval 0.01), against the reference
/// with the breakpoints given independently of the history.
Outcome cvode(const solve::ForceHistory& torque, const std::vector<double>& breakpoints,
              double duration, solve::IntegratorKind kind = solve::IntegratorKind::Adams) {
  const std::unique_ptr<solve::CoupledSystem> sys = hingedBoom(torque);
  const Eigen::VectorXd y0 = sys->restState();
  solve::SimulationOptions o;
  o.duration = duration;
  o.outputInterval = 0.01;
  o.integrator = kind;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const solve::SimulationResult r = solve::simulate(*sys, y0, o);
  EXPECT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  std::vector<double> times;
  for (int k = 0; k * 0.01 <= duration * (1 + 1e-12); ++k) times.push_back(k * 0.01);
  if (duration - times.back() > 1e-9 * duration) times.push_back(duration);
  EXPECT_EQ(r.time, times); // dense output at the print times, as without breakpoints
  const auto ref = reference(*sys, y0, times, breakpoints, 5e-5);
  return {r.steps, r.failedSteps, r.restarts, loadError(*sys, r, ref)};
}

} // namespace

TEST(ForceBreakpoints, HistoriesListTheirValueAndSlopeDiscontinuities) {
  using solve::ForceHistory;
  const ForceHistory h =
      ForceHistory::parse("step:4@1.2 + step:0@3 + triangle:2:1@0.5 + half-sine:1:2@4 + "
                          "triangle:0:1@7");
  EXPECT_EQ(h.jumps(), (std::vector<double>{1.2}));
  EXPECT_EQ(h.breakpoints(), (std::vector<double>{0.5, 1.0, 1.2, 1.5, 4.0, 6.0}));
  // A table's knots where the slope changes (its end values held outside): not 1 (flat on both
  // sides) nor 3 (collinear).
  const ForceHistory table(solve::TabulatedForce{{0, 1, 2, 3, 4}, {0, 0, 2, 4, 6}, 1.0, "t"});
  EXPECT_EQ(table.breakpoints(), (std::vector<double>{2.0, 5.0}));
  EXPECT_TRUE(ForceHistory().breakpoints().empty());
  EXPECT_EQ(ForceHistory::parse("step:3 + step:-3").breakpoints(), (std::vector<double>{0.0}));

  const std::unique_ptr<solve::CoupledSystem> sys = hingedBoom(h + table);
  EXPECT_EQ(sys->forceBreakpoints(), (std::vector<double>{0.5, 1.0, 1.2, 1.5, 2.0, 4.0, 5.0, 6.0}));
  EXPECT_EQ(sys->forceJumps(), (std::vector<double>{1.2}));
}

TEST(ForceBreakpoints, AHingeTorqueStepCostsWhatTheSmoothTorqueCosts) {
  // The new user's case: a 4 N m hinge-torque step at T0 under Adams (and BDF) at rtol 1e-10,
  // against the smooth torque (on from 0) over the remaining 4 - T0. Without the restart CVODE
  // stepped across the jump and had its error test fail there some 30 times.
  const double t0 = 1.2345, duration = 4.0;
  for (const auto kind : {solve::IntegratorKind::Adams, solve::IntegratorKind::BDF}) {
    const Outcome smooth = cvode(solve::ForceHistory::parse("step:4"), {}, duration - t0, kind);
    const Outcome step = cvode(solve::ForceHistory::parse("step:4@1.2345"), {t0}, duration, kind);
    const double ratio = static_cast<double>(step.steps) / static_cast<double>(smooth.steps);
    std::printf("%s: smooth %ld steps (%ld failed), load error %.2e; step %ld steps (%.2fx, %ld "
                "failed, %ld restart), load error %.2e\n",
                solve::toString(kind), smooth.steps, smooth.failedSteps, smooth.error, step.steps,
                ratio, step.failedSteps, step.restarts, step.error);
    EXPECT_EQ(smooth.restarts, 0);
    EXPECT_EQ(step.restarts, 1);
    EXPECT_LT(step.error, 3 * smooth.error);
    if (kind == solve::IntegratorKind::Adams) {
      EXPECT_LT(step.error, 3e-8);
    }
    EXPECT_LT(ratio, 1.2);
    EXPECT_LE(step.failedSteps, 2 * smooth.failedSteps + 10);
  }
}

TEST(ForceBreakpoints, PulsesAndTablesFromRestAreNotSteppedOver) {
  // A pulse or a table starting after t = 0 on a structure at rest: without the stops CVODE's
  // steps grew over the quiet start and stepped over the whole pulse (6 steps in 4 s, the loads
  // 100% wrong). Breakpoints between print times (the pulses) and on them (the table's knots
  // 0.4, 0.7, 1.15, 1.5, 2.0, which 0.01 k misses by round-off). Steps against the smooth torque
  // over the same 4 s.
  const Outcome smooth = cvode(solve::ForceHistory::parse("step:4"), {}, 4.0);
  const fs::path csv =
      fs::temp_directory_path() / ("flexdyn-breakpoints-" + std::to_string(::getpid()) + ".csv");
  std::ofstream(csv) << "time,torque\n0,0\n0.3,2.5\n0.75,4\n1.1,-1\n1.6,0\n";
  struct Case {
    std::string name;
    solve::ForceHistory torque;
    std::vector<double> breakpoints;
  };
  const std::vector<Case> cases{
      {"triangle 4 N m, 0.8 s at 0.6137 s",
       solve::ForceHistory::parse("triangle:4:0.8@0.6137"),
       {0.6137, 1.0137, 1.4137}},
      {"half-sine 4 N m, 0.8 s at 0.6137 s",
       solve::ForceHistory::parse("half-sine:4:0.8@0.6137"),
       {0.6137, 1.4137}},
      {"csv table at 0.4 s",
       solve::ForceHistory::parse("csv:" + csv.string() + "@0.4"),
       {0.4, 0.7, 1.15, 1.5, 2.0}},
  };
  fs::remove(csv);
  std::printf("smooth: %ld steps, load error %.2e\n", smooth.steps, smooth.error);
  for (const Case& c : cases) {
    const Outcome r = cvode(c.torque, c.breakpoints, 4.0);
    const double ratio = static_cast<double>(r.steps) / static_cast<double>(smooth.steps);
    std::printf("%s: %ld steps (%.2fx smooth), %ld restarts, load error %.2e\n", c.name.c_str(),
                r.steps, ratio, r.restarts, r.error);
    EXPECT_EQ(r.restarts, static_cast<long>(c.breakpoints.size())) << c.name;
    // The pulses' loads are smaller than the step's: the same error is more of their peak.
    EXPECT_LT(r.error, 2e-7) << c.name;
    EXPECT_LT(ratio, 1.6) << c.name;
  }
}

TEST(ForceBreakpoints, BreakpointsAtTheEndsOnPrintTimesAndWithinRoundOff) {
  // Before 0, at 0, at the end and after it: no stop. At 0.7 (print time 0.7000000000000001):
  // a stop at the print time. 1.5 and 1.5 + 1e-13: one stop.
  const solve::ForceHistory torque = solve::ForceHistory::parse(
      "step:-1@-1 + step:1 + step:2@0.7 + step:1@1.5 + step:1@1.5000000000001 + step:-5@4 + "
      "step:3@10");
  const Outcome r = cvode(torque, {0.7, 1.5, 1.5000000000001, 4.0}, 4.0);
  std::printf("%ld steps, %ld restarts, load error %.2e\n", r.steps, r.restarts, r.error);
  EXPECT_EQ(r.restarts, 2);
  EXPECT_LT(r.error, 3e-8);
}
