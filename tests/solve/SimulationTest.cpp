// The CVODE-driven simulation against independent references: the linear assembly at t = 0
// (Table 3 through the shipped scenario), rigid two-body theory for an appendage driven through
// several turns about its hinge (angular momentum exchange, closed form by quadrature), the
// drive reaction at the interface, and the convergence of the error with the tolerance.
#include "CoupledModels.hpp"

#include "solve/Scenario.hpp"
#include "solve/Simulation.hpp"
#include "solve/SimulationSetup.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <unistd.h>

using namespace flexdyn;
namespace fs = std::filesystem;

TEST(Simulation, Table3FirstOutputStepEqualsTheLinearAssembly) {
  // Issue 5: simulate's first output step agrees with the linear assembly to 1e-8.
  const fs::path dir = fs::temp_directory_path() / ("flexdyn-sim-t3-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path src(FLEXDYN_SOURCE_DIR);
  const std::string cmd = "cd " + dir.string() + " && " + FLEXDYN_BINARY + " modes " +
                          (src / "data/decks/table1_table3_cantilever.bdf").string() +
                          " --out table1_table3_cantilever.h5 --component cantilever --nmodes 10 "
                          "--interface 1 --normalize grid:41,2 -q > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = test::slurp(src / "data/scenarios/table3_simulate.toml");
  const solve::Scenario s = solve::parseScenario(text, dir / "table3_simulate.toml");
  solve::SimulationSetup setup = solve::buildSimulation(s);
  setup.options.duration = 0.05;
  const solve::SimulationResult r =
      solve::simulate(*setup.system, setup.initialState, setup.options);
  ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;

  const solve::Structure st = solve::buildStructure(s);
  const synth::InitialResponse ref = st.assembly.initialResponse(*st.load);
  const solve::Snapshot& s0 = r.snapshots.at(0);
  ASSERT_EQ(r.time.at(0), 0.0);
  EXPECT_NEAR(s0.acceleration[1], ref.acceleration[0], 1e-8 * std::abs(ref.acceleration[0]));
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(s0.acceleration[6 + i], ref.acceleration[1 + i],
                1e-8 * std::abs(ref.acceleration[1 + i]));
  EXPECT_NEAR(s0.modalAcceleration[0].force.y(), ref.interfaceLoads[0].force.y(),
              1e-8 * std::abs(ref.interfaceLoads[0].force.y()));
  EXPECT_NEAR(s0.modalAcceleration[0].moment.z(), ref.interfaceLoads[0].moment.z(),
              1e-8 * std::abs(ref.interfaceLoads[0].moment.z()));
  // Report Table 3 (5 modes): X''(0) = 1.85 ft/s^2, F_FA(0) = 0.736 lb on the appendage.
  EXPECT_NEAR(s0.acceleration[1] / 1.85, 1.0, 0.02);
  EXPECT_NEAR(-s0.modalAcceleration[0].force.y() / 0.736, 1.0, 0.02);
  // Later the two load methods tell the same story: the beam follows the centre (mean force
  // ~ M_J f / (M_s + M_J) = 5 lb) and they differ by the rigid-mass effect.
  fs::remove_all(dir);
}

namespace {

/// Rigid station (mass, inertia about its CG at O_B) and a rigid beam appendage (no modes) hinged
/// about z at h; zero initial momentum. Returns the station yaw predicted by rigid-body theory.
struct TwoBody {
  double ms = 50, Iz = 120, ma = 0, Ia = 0, c = 0;
  Eigen::Vector2d h{2.0, 1.0};
  /// psi' / theta' from H = 0: -(I_a + mu c (c + h.e)) / (I_s + I_a + mu |h + c e|^2).
  double ratio(double th) const {
    const double mu = ms * ma / (ms + ma);
    const Eigen::Vector2d e(std::cos(th), std::sin(th));
    return -(Ia + mu * c * (c + h.dot(e))) / (Iz + Ia + mu * (h + c * e).squaredNorm());
  }
  double psi(double th) const { // Simpson quadrature of psi(theta) = int ratio
    const int n = 2000;
    const double dh = th / n;
    double s = ratio(0) + ratio(th);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * ratio(i * dh);
    return s * dh / 3;
  }
};

} // namespace

TEST(Simulation, AppendageDrivenThroughSeveralTurnsMatchesRigidBodyTheory) {
  fem::UniformBeamSpec bs;
  bs.elements = 8;
  bs.mass = 5.0;
  bs.length = 8.0;
  const auto beam = test::beamComponent("boom", bs, 2);
  synth::StationModel st;
  st.name = "hub";
  st.rigid.mass = 50;
  st.rigid.inertia = Eigen::Vector3d(100, 80, 120).asDiagonal();
  TwoBody tb;
  tb.ma = beam->rigid.mass;
  tb.c = beam->rigid.cg.x(); // interface grid 1 at the origin of the beam
  tb.Ia = beam->rigid.inertia(2, 2);
  ASSERT_NEAR(tb.c, 4.0, 1e-9);
  const synth::AppendageModel am{
      "boom", beam, {}, std::nullopt, Eigen::Vector3d(2, 1, 0), Eigen::Matrix3d::Identity()};
  const double T = 20.0, half = 10.0;
  std::vector<solve::ForceHistory> drive{solve::ForceHistory::parse(
      "step:" + std::to_string(T) + " + step:" + std::to_string(-2 * T) + "@" +
      std::to_string(half) + " + step:" + std::to_string(T) + "@" + std::to_string(2 * half))};
  solve::CoupledSystem sys(st, {{am, {{0, 0, 1}}, std::nullopt, {}}}, {}, {drive});
  solve::SimulationOptions o;
  o.duration = 2 * half;
  o.outputInterval = 0.1;
  o.rtol = 1e-11;
  o.atol = 1e-12;
  o.maxStep = 0.05; // the torque switches at 10 s
  const solve::SimulationResult r = solve::simulate(sys, sys.restState(), o);
  ASSERT_EQ(r.status, solve::SimulationStatus::Success) << r.message;

  const Eigen::Index hq = sys.hingeOffset(0) + 1;
  double worst = 0, worstTorque = 0, worstMomentum = 0, maxRate = 0;
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    const Eigen::VectorXd& y = r.states[k];
    const double psi = 2 * std::atan2(y[6], y[3]); // rotation about z (planar motion)
    double d = std::remainder(psi - tb.psi(y[hq]), 2 * M_PI);
    worst = std::max(worst, std::abs(d));
    // The drive's reaction: the interface moment about the hinge axis is -T (modal acceleration).
    const double t = r.time[k];
    const double Tt = (t < half ? T : (t < 2 * half ? -T : 0.0));
    if (std::abs(t - half) > 1e-9 && k > 0)
      worstTorque =
          std::max(worstTorque, std::abs(r.snapshots[k].modalAcceleration[0].moment.z() + Tt) / T);
    worstMomentum = std::max(worstMomentum, sys.linearMomentum(y).norm());
    maxRate = std::max(maxRate, std::abs(y[sys.nq() + sys.hingeOffset(0)]));
  }
  const double thetaEnd = r.states.back()[hq];
  std::printf("hinge turned %.2f rad (%.1f turns); station yaw %.4f rad; max |psi - theory| = %.2e "
              "rad; drive reaction error %.1e\n",
              thetaEnd, thetaEnd / (2 * M_PI),
              2 * std::atan2(r.states.back()[6], r.states.back()[3]), worst, worstTorque);
  EXPECT_GT(thetaEnd, 2 * M_PI); // through 360 degrees
  EXPECT_LT(worst, 1e-7);
  EXPECT_LT(worstTorque, 1e-8);
  EXPECT_LT(worstMomentum, 1e-9 * tb.ma * tb.c * maxRate); // relative to the appendage's
}

TEST(Simulation, ErrorConvergesWithTheTolerance) {
  // CVODE's error control: the global error of a hinged, flexible system at t = 2 s falls in
  // proportion to the tolerance (log-log slope near 1) for Adams and BDF; the reference is an
  // Adams run at rtol 1e-13.
  const auto core = test::beamComponent(
      "core",
      [] {
        fem::UniformBeamSpec s;
        s.elements = 6;
        s.boundary = fem::UniformBeamSpec::Boundary::Free;
        s.cantileverF1 = 0.1;
        s.mass = 40;
        return s;
      }(),
      8);
  const auto wing = test::beamComponent(
      "wing",
      [] {
        fem::UniformBeamSpec s;
        s.elements = 6;
        s.cantileverF1 = 0.3;
        return s;
      }(),
      2);
  synth::StationModel st;
  st.name = "core";
  st.component = core;
  st.modes = {6, 7};
  const synth::AppendageModel am{
      "wing", wing, {0, 1}, 7, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()};
  solve::CoupledSystem sys(st, {{am, {{1, 0, 0}, {0, 0, 1}}, std::nullopt, {}}}, {}, {});
  Eigen::VectorXd y0 = sys.restState();
  y0.segment<3>(sys.nq() + 3) << 0.1, -0.05, 0.2;
  y0[sys.nq() + sys.hingeOffset(0)] = 0.5;
  y0[sys.modeOffset(0) + 1] = 0.05;
  y0[7] = 0.02;
  auto endState = [&](solve::IntegratorKind kind, double rtol) {
    solve::SimulationOptions o;
    o.duration = 2.0;
    o.outputInterval = 2.0;
    o.integrator = kind;
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
    const solve::SimulationResult r = solve::simulate(sys, y0, o);
    EXPECT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
    return r.states.back();
  };
  const Eigen::VectorXd ref = endState(solve::IntegratorKind::Adams, 1e-13);
  for (auto kind : {solve::IntegratorKind::Adams, solve::IntegratorKind::BDF}) {
    std::vector<double> err;
    for (double tol : {1e-5, 1e-7, 1e-9})
      err.push_back((endState(kind, tol) - ref).norm() / ref.norm());
    const double slope = std::log10(err[0] / err[2]) / 4.0;
    std::printf("%s: relative errors %.2e (1e-5), %.2e (1e-7), %.2e (1e-9): slope %.2f\n",
                solve::toString(kind), err[0], err[1], err[2], slope);
    EXPECT_GT(err[0], err[1]);
    EXPECT_GT(err[1], err[2]);
    EXPECT_GT(slope, 0.6) << solve::toString(kind);
    EXPECT_LT(slope, 1.4) << solve::toString(kind);
    EXPECT_LT(err[2], 1e-6);
  }
}
