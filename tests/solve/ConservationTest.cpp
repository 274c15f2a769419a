// FORMULATION.md "Invariants the tests rely on": a free-floating flexible station with two
// hinged flexible appendages (one 1-axis, one 2-axis gimbal), no damping, no force, started with
// body rates, hinge rates and modal initial conditions. Over 100 s the linear momentum, the
// angular momentum about the (uniformly moving) system centre of mass and the energy are
// constant: the references are the values at t = 0, the tolerances those of issue 5.
#include "CoupledModels.hpp"

#include "solve/CoupledSystem.hpp"
#include "solve/Simulation.hpp"

#include <gtest/gtest.h>

using namespace flexdyn;

namespace {

struct Drift {
  double momentum = 0, angular = 0, energy = 0;
};

Drift run(bool motionDependent, solve::IntegratorKind kind, double rtol, double atol,
          double duration, long* steps = nullptr) {
  test::FloatingStation fs = test::floatingStation(motionDependent);
  solve::CoupledSystem& sys = *fs.system;
  const Eigen::VectorXd& y = fs.y0;

  solve::SimulationOptions so;
  so.duration = duration;
  so.outputInterval = 1.0;
  so.integrator = kind;
  so.rtol = rtol;
  so.atol = atol;
  const solve::SimulationResult r = solve::simulate(sys, y, so);
  EXPECT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  if (steps) *steps = r.steps;

  const Eigen::Vector3d P0 = sys.linearMomentum(r.states[0]);
  const Eigen::Vector3d c0 = sys.centreOfMass(r.states[0]);
  const Eigen::Vector3d H0 = sys.angularMomentum(r.states[0], c0);
  const double E0 = sys.energy(r.states[0]);
  EXPECT_GT(P0.norm(), 0.1);
  EXPECT_GT(H0.norm(), 1.0);
  Drift d;
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    const Eigen::VectorXd& yk = r.states[k];
    const Eigen::Vector3d c = c0 + r.time[k] * P0 / sys.totalMass(); // the CM moves uniformly
    d.momentum = std::max(d.momentum, (sys.linearMomentum(yk) - P0).norm() / P0.norm());
    d.angular = std::max(d.angular, (sys.angularMomentum(yk, c) - H0).norm() / H0.norm());
    d.energy = std::max(d.energy, std::abs(sys.energy(yk) - E0) / E0);
  }
  // The hinges really turned (large angles) and the modes moved.
  const Eigen::VectorXd& yl = r.states.back();
  EXPECT_GT(std::abs(yl[sys.hingeOffset(0) + 1] - 0.3), 1.0);
  return d;
}

} // namespace

TEST(Conservation, MomentumAndEnergyOver100Seconds) {
  long steps = 0;
  const Drift d = run(false, solve::IntegratorKind::Adams, 1e-12, 1e-14, 100.0, &steps);
  RecordProperty("linear_momentum_drift", std::to_string(d.momentum));
  RecordProperty("angular_momentum_drift", std::to_string(d.angular));
  RecordProperty("energy_drift", std::to_string(d.energy));
  std::printf("Adams rtol 1e-12, 100 s, %ld steps: |dP|/|P| = %.2e, |dH|/|H| = %.2e, "
              "|dE|/E = %.2e\n",
              steps, d.momentum, d.angular, d.energy);
  EXPECT_LT(d.momentum, 1e-9);
  EXPECT_LT(d.angular, 1e-9);
  EXPECT_LT(d.energy, 1e-7);
}

TEST(Conservation, BdfAndMotionDependentTermsKeepTheMomenta) {
  // [B] is gyroscopic and the rigid rows are untouched by [G], [B]: momenta stay constant.
  const Drift d = run(true, solve::IntegratorKind::BDF, 1e-11, 1e-13, 20.0);
  std::printf("BDF + [G],[B], rtol 1e-11, 20 s: |dP|/|P| = %.2e, |dH|/|H| = %.2e, |dE|/E = %.2e\n",
              d.momentum, d.angular, d.energy);
  EXPECT_LT(d.momentum, 1e-8);
  EXPECT_LT(d.angular, 1e-8);
}
