// The coupled equations of motion (solve/CoupledSystem.hpp) against independent references:
// the linear modal assembly (synth/LinearAssembly, another engineer's code: M, generalized
// forces, eq. 34-38 time-zero response and interface loads), a point-by-point kinetic-energy sum
// with independently coded kinematics, the report's Table 3, and a malloc counter for the
// "no heap allocation per evaluation" design rule.
#include "CoupledModels.hpp"

#include "solve/CoupledSystem.hpp"
#include "synth/LinearAssembly.hpp"
#include "synth/ModalInvariants.hpp"
#include "tests/solve/AllocationCounter.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace flexdyn;
using solve::AppendageInput;
using solve::CoupledSystem;
using test::ComponentPtr;

namespace {

std::vector<std::int64_t> range(std::int64_t from, std::int64_t to) {
  std::vector<std::int64_t> r;
  for (std::int64_t k = from; k < to; ++k) r.push_back(k);
  return r;
}

Eigen::Matrix3d rotation(double deg, Eigen::Vector3d axis) {
  return Eigen::AngleAxisd(deg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

/// A free-free beam station (10 ft along x, grids 1..11) and two fixed cantilever appendages at
/// grids 11 and 6 with general orientations: the 3-D case of the linear assembly.
struct ThreeD {
  ComponentPtr station =
      test::beamComponent("core", test::beamSpec(false, 0.5, 20.0, 10.0, 1.7), 12);
  ComponentPtr boom = test::beamComponent("boom", test::beamSpec(true, 1.5, 3.0, 6.0, 1.7), 5);
  synth::StationModel st() const {
    synth::StationModel s;
    s.name = "core";
    s.component = station;
    s.modes = range(6, 12);
    return s;
  }
  std::vector<synth::AppendageModel> apps() const {
    synth::AppendageModel a{
        "right", boom, range(0, 5), 11, Eigen::Vector3d::Zero(), rotation(90, {0, 0, 1})};
    synth::AppendageModel b{
        "up", boom, {0, 2, 4}, 6, Eigen::Vector3d::Zero(), rotation(70, {1, -2, 0.5})};
    return {a, b};
  }
};

} // namespace

TEST(CoupledSystem, MassMatrixAtRestEqualsTheLinearAssembly) {
  // Figure 3 / eq. 30-31: with the hinges locked and C_0 = I the coupled M is the linear M.
  const ThreeD m;
  const synth::LinearAssembly la(m.st(), m.apps());
  std::vector<AppendageInput> in;
  for (const auto& a : m.apps()) in.push_back({a, {}, std::nullopt, {}});
  CoupledSystem sys(m.st(), in, {}, {});
  ASSERT_EQ(sys.nu(), la.size());
  const Eigen::MatrixXd M = sys.massMatrix(sys.restState());
  EXPECT_LT(relative(M, la.mass()), 1e-12);
  // Turning the station (C_0) leaves the S-axes blocks alone and rotates the v_o rows.
  Eigen::VectorXd y = sys.restState();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()));
  y.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  const Eigen::MatrixXd Mq = sys.massMatrix(y);
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(sys.nu(), sys.nu());
  T.topLeftCorner<3, 3>() = q.toRotationMatrix().transpose();
  EXPECT_LT(relative(Mq, T.transpose() * la.mass() * T), 1e-12);
}

TEST(CoupledSystem, TimeZeroResponseAndLoadsEqualTheLinearAssembly) {
  // Eq. 34-38 in 3-D: at rest under a force and torque at a station grid, u' = M^-1 f and the
  // Figure 5 loads are the linear assembly's (generalized force Phi_t^T F + Phi_r^T T).
  const ThreeD m;
  const synth::LinearAssembly la(m.st(), m.apps());
  const Eigen::Vector3d F(3.0, -2.0, 5.0), T(0.5, 1.5, -1.0);
  std::vector<AppendageInput> in;
  for (const auto& a : m.apps()) in.push_back({a, {}, std::nullopt, {}});
  solve::StationForce f;
  f.grid = 3;
  f.force = F;
  f.torque = T;
  f.history = solve::ForceHistory(solve::StepForce{1.0, 0.0});
  CoupledSystem sys(m.st(), in, {f}, {});
  solve::Snapshot s;
  ASSERT_EQ(sys.snapshot(0.0, sys.restState(), s), solve::EvaluationStatus::Ok);
  const synth::InitialResponse r = la.initialResponse(la.stationLoad(3, {}, F, T));
  EXPECT_LT(relative(s.acceleration, r.acceleration), 1e-10);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_LT((s.modalAcceleration[j].force - r.interfaceLoads[j].force).norm(), 1e-10 * F.norm())
        << j;
    EXPECT_LT((s.modalAcceleration[j].moment - r.interfaceLoads[j].moment).norm(),
              1e-10 * F.norm() * 10)
        << j;
  }
  // At rest the modal displacement loads are zero (no deflection yet).
  EXPECT_EQ(s.modalDisplacement[0].force.norm(), 0.0);
}

TEST(CoupledSystem, Table3TimeZeroValues) {
  // Report Table 3 (5 modes): 5-slug centre, 10 lb step, planar translation (ty only).
  const ComponentPtr beam = test::reportCantilever(10);
  synth::StationModel st;
  st.name = "centre";
  st.rigid.mass = 5.0;
  st.rigidDofs = {false, true, false, false, false, false};
  const synth::AppendageModel app{"beam",
                                  beam,
                                  range(0, 5),
                                  std::nullopt,
                                  Eigen::Vector3d::Zero(),
                                  Eigen::Matrix3d::Identity()};
  const synth::LinearAssembly la(st, {app});
  solve::StationForce f;
  f.force = Eigen::Vector3d(0, 10.0, 0);
  f.history = solve::ForceHistory(solve::StepForce{1.0, 0.0});
  CoupledSystem sys(st, {{app, {}, std::nullopt, {}}}, {f}, {});
  solve::Snapshot s;
  ASSERT_EQ(sys.snapshot(0.0, sys.restState(), s), solve::EvaluationStatus::Ok);
  const synth::InitialResponse r = la.initialResponse(la.stationLoad(std::nullopt, {}, f.force));
  EXPECT_NEAR(s.acceleration[1], r.acceleration[0], 1e-8 * std::abs(r.acceleration[0]));
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(s.acceleration[6 + i], r.acceleration[1 + i],
                1e-8 * std::abs(r.acceleration[1 + i]));
  for (int k : {0, 2, 3, 4, 5}) EXPECT_EQ(s.acceleration[k], 0.0) << "locked rigid speed " << k;
  EXPECT_NEAR(s.modalAcceleration[0].force.y(), r.interfaceLoads[0].force.y(), 1e-8);
  EXPECT_NEAR(s.modalAcceleration[0].moment.z(), r.interfaceLoads[0].moment.z(), 1e-8);
  // The report's Table 3 (first 5 modes): X'' = 1.85, F_FA = 0.736 (load on the appendage).
  EXPECT_NEAR(s.acceleration[1] / 1.85, 1.0, 0.02);
  EXPECT_NEAR(-s.modalAcceleration[0].force.y() / 0.736, 1.0, 0.02);
  EXPECT_NEAR(s.acceleration[6] / -2.90, 1.0, 0.02);
}

namespace {

/// Hinge chain A(theta) = C_SJ R(a1, t1) R(a2, t2), coded independently of the solver.
Eigen::Matrix3d chain(const Eigen::Matrix3d& Csj, const std::vector<Eigen::Vector3d>& axes,
                      const Eigen::VectorXd& th) {
  Eigen::Matrix3d A = Csj;
  for (std::size_t k = 0; k < axes.size(); ++k)
    A = A * Eigen::AngleAxisd(th[static_cast<Eigen::Index>(k)], axes[k].normalized())
                .toRotationMatrix();
  return A;
}

} // namespace

TEST(CoupledSystem, KineticEnergyIsThePointSum) {
  // T = 1/2 u^T M u against 1/2 sum m |r'|^2 over every point, at a general attitude, hinge
  // angles, rates and modal rates (xi = 0: the undeformed geometry of the invariants).
  auto station =
      std::make_shared<synth::ComponentModes>(test::lumpedComponent("s", 7, 3, 11, false));
  auto arm =
      std::make_shared<const synth::ComponentModes>(test::lumpedComponent("a", 6, 4, 12, true));
  synth::StationModel st;
  st.name = "s";
  st.component = station;
  st.modes = {0, 1, 2};
  const std::vector<Eigen::Vector3d> axes{{0, 0, 1}, {1, 0.2, 0}};
  const Eigen::Matrix3d Csj = rotation(35, {1, 1, 0});
  const synth::AppendageModel am{"arm", arm, {0, 1, 2, 3}, 3, Eigen::Vector3d::Zero(), Csj};
  CoupledSystem sys(st, {{am, axes, std::nullopt, {}}}, {}, {});
  ASSERT_EQ(sys.nu(), 6 + 3 + 2 + 4);

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::VectorXd y = sys.restState();
  const Eigen::Quaterniond q(
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized()));
  y.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  const Eigen::Index hq = sys.hingeOffset(0) + 1;
  y[hq] = 2.1;
  y[hq + 1] = -0.7;
  for (Eigen::Index i = sys.nq(); i < y.size(); ++i) y[i] = U(rng);
  const Eigen::VectorXd u = y.tail(sys.nu());
  const Eigen::MatrixXd M = sys.massMatrix(y);
  const double T = 0.5 * u.dot(M * u);

  const Eigen::Matrix3d C0 = q.toRotationMatrix();
  const Eigen::Vector3d v = u.head<3>(), w = u.segment<3>(3);
  const Eigen::VectorXd xs = u.segment(6, 3), th = y.segment(hq, 2), thd = u.segment(hq - 1, 2),
                        xj = u.segment(sys.modeOffset(0), 4);
  double ref = 0;
  auto pointShape = [](const synth::ComponentModes& c, int p,
                       const std::vector<std::int64_t>& modes) {
    Eigen::MatrixXd P(3, static_cast<Eigen::Index>(modes.size()));
    for (std::size_t j = 0; j < modes.size(); ++j)
      P.col(static_cast<Eigen::Index>(j)) = c.shapes.block(3 * p, modes[j], 3, 1);
    return P;
  };
  for (int p = 0; p < 7; ++p) { // station points: v + C0 (w x x + Phi xi_s')
    const Eigen::Vector3d x = station->nodes.xyz.row(p).transpose();
    const Eigen::Vector3d rd = v + C0 * (w.cross(x) + pointShape(*station, p, st.modes) * xs);
    ref += 0.5 * station->mass.coeff(3 * p, 3 * p) * rd.squaredNorm();
  }
  const Eigen::Vector3d h = station->nodes.xyz.row(2).transpose();   // grid 3
  const Eigen::Vector3d ut = pointShape(*station, 2, st.modes) * xs; // Phi_t(g) xi_s'
  const double eps = 1e-6;
  const Eigen::Matrix3d A = chain(Csj, axes, th);
  const Eigen::Matrix3d Ad =
      (chain(Csj, axes, th + eps * thd) - chain(Csj, axes, th - eps * thd)) / (2 * eps);
  for (int p = 0; p < 6; ++p) { // r = R + C0 (h + Phi_t xi_s + A (rho + Psi xi)); rotations
    const Eigen::Vector3d rho = arm->nodes.xyz.row(p).transpose(); // of the station grid
    const Eigen::Vector3d p0 = h + A * rho;                        // are absent (no R DOFs)
    const Eigen::Vector3d rd =
        v + C0 * (w.cross(p0) + ut + Ad * rho + A * pointShape(*arm, p, am.modes) * xj);
    ref += 0.5 * arm->mass.coeff(3 * p, 3 * p) * rd.squaredNorm();
  }
  EXPECT_NEAR(T / ref, 1.0, 1e-9);
}

TEST(CoupledSystem, InvariantsAtOnceEqualTheSeparateOnes) {
  // invariants(y) builds M(q) once for all three (what the results file stores); the separate
  // energy, linearMomentum and angularMomentum about centreOfMass each build it.
  test::FloatingStation fs = test::floatingStation(false);
  solve::CoupledSystem& sys = *fs.system;
  Eigen::VectorXd y = fs.y0;
  y[sys.hingeOffset(0) + 1] += 0.7; // a turned hinge: M(theta) away from M(0)
  const solve::CoupledSystem::Invariants inv = sys.invariants(y);
  const double E = sys.energy(y);
  const Eigen::Vector3d P = sys.linearMomentum(y);
  const Eigen::Vector3d H = sys.angularMomentum(y, sys.centreOfMass(y));
  EXPECT_GT(E, 0.0);
  EXPECT_NEAR(inv.energy, E, 1e-14 * E);
  EXPECT_LT((inv.linearMomentum - P).norm(), 1e-14 * P.norm());
  EXPECT_LT((inv.angularMomentumCm - H).norm(), 1e-14 * H.norm());
}

TEST(CoupledSystem, EvaluationDoesNotAllocate) {
  // Design rule: M(q) is rebuilt and factorised in storage sized by the constructor.
  const long beforeProbe = test::allocationCount(); // the counter sees an Eigen temporary
  const Eigen::VectorXd probe = Eigen::VectorXd::Ones(50) * 2.0;
  ASSERT_GT(test::allocationCount() - beforeProbe, 0) << probe.sum();
  for (bool gb : {false, true}) {
    const ThreeD m;
    std::vector<AppendageInput> in;
    for (const auto& a : m.apps()) in.push_back({a, {}, std::nullopt, {}});
    in[0].hingeAxes = {{1, 0, 0}, {0, 0, 1}};
    solve::StationForce f;
    f.grid = 4;
    f.force = Eigen::Vector3d(1, 2, 3);
    f.history = solve::ForceHistory::parse("triangle:10:1.0 + step:1");
    solve::CoupledOptions o;
    o.motionDependentTerms = gb;
    CoupledSystem sys(m.st(), in, {f}, {{solve::ForceHistory::parse("half-sine:2:3"), {}}}, o);
    Eigen::VectorXd y = sys.restState();
    for (Eigen::Index i = 7; i < y.size(); ++i)
      y[i] = 0.01 * std::sin(3.0 * static_cast<double>(i));
    Eigen::VectorXd yd(y.size());
    ASSERT_EQ(sys.derivatives(0.1, y.data(), yd.data()), solve::EvaluationStatus::Ok);
    const long before = test::allocationCount();
    for (int k = 0; k < 200; ++k) sys.derivatives(0.1 + 0.001 * k, y.data(), yd.data());
    EXPECT_EQ(test::allocationCount() - before, 0) << "motion-dependent terms " << gb;
    EXPECT_TRUE(yd.allFinite());
  }
}

TEST(CoupledSystem, RefinedCapacitanceEqualsAFreshFactorAlongAPath) {
  // The capacitance is solved with the LU of an earlier configuration and refined (or renewed):
  // along a path of hinge angles with tiny, medium and large changes the accelerations must be
  // those of a system that factorises at that very state (a fresh CoupledSystem).
  const ThreeD m;
  std::vector<AppendageInput> in;
  for (const auto& a : m.apps()) in.push_back({a, {}, std::nullopt, {}});
  in[0].hingeAxes = {{1, 0, 0}, {0, 0, 1}};
  in[1].hingeAxes = {{0, 1, 0}};
  CoupledSystem sys(m.st(), in, {}, {});
  Eigen::VectorXd y = sys.restState();
  for (Eigen::Index i = 7; i < y.size(); ++i) y[i] = 0.02 * std::sin(3.0 * static_cast<double>(i));
  const Eigen::Index h0 = sys.hingeOffset(0) + 1, h1 = sys.hingeOffset(1) + 1;
  Eigen::VectorXd yd(y.size()), ref(y.size());
  double worst = 0;
  int k = 0;
  for (double step : {1e-7, 1e-5, 1e-3, 0.05, 1.3, -2.0, 1e-6, 0.3}) {
    for (int rep = 0; rep < 3; ++rep, ++k) {
      y[h0] += step;
      y[h0 + 1] -= 0.5 * step;
      y[h1] += 0.7 * step;
      ASSERT_EQ(sys.derivatives(0.0, y.data(), yd.data()), solve::EvaluationStatus::Ok);
      CoupledSystem fresh(m.st(), in, {}, {});
      ASSERT_EQ(fresh.derivatives(0.0, y.data(), ref.data()), solve::EvaluationStatus::Ok);
      worst = std::max(worst, (yd - ref).norm() / ref.norm());
    }
  }
  EXPECT_LT(worst, 1e-12) << "after " << k << " evaluations";
}

TEST(CoupledSystem, BadInputIsRejected) {
  const ThreeD m;
  std::vector<AppendageInput> in{{m.apps()[0], {{0, 0, 0}}, std::nullopt, {}}};
  EXPECT_THROW(CoupledSystem(m.st(), in, {}, {}), solve::CoupledSystemError); // zero axis
  in[0].hingeAxes = {{1, 0, 0}};
  in[0].damping = Eigen::VectorXd::Zero(2); // 5 modes
  EXPECT_THROW(CoupledSystem(m.st(), in, {}, {}), solve::CoupledSystemError);
  in[0].damping.reset();
  solve::StationForce f;
  f.grid = 999;
  EXPECT_THROW(CoupledSystem(m.st(), in, {f}, {}), solve::CoupledSystemError);
  EXPECT_THROW(CoupledSystem(m.st(), in, {}, {{solve::ForceHistory(), solve::ForceHistory()}}),
               solve::CoupledSystemError); // two torques, one axis
}
