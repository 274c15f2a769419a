// Numerical failures come back as statuses, bad arguments as EigenArgumentError.
#include "eigen/EigenError.hpp"
#include "eigen/RealModeSolver.hpp"
#include "eigen/detail/ArnoldiRun.hpp"

#include "BeamMatrices.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <limits>

using namespace flexdyn::eig;
using namespace flexdyn::eig::test;

TEST(SolverStatus, NanStiffnessIsFactorizationFailed) {
  auto b = planarBeam(20, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  b.K.coeffRef(5, 5) = std::numeric_limits<double>::quiet_NaN();
  RealModeSolver solver(b.K, b.M);
  RealModeResult r;
  ASSERT_NO_THROW(r = solver.lowest(3));
  EXPECT_EQ(r.status, SolveStatus::FactorizationFailed);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("non-finite"), std::string::npos) << r.message;
  EXPECT_EQ(r.size(), 0);
  ASSERT_NO_THROW(r = solver.belowFrequency(10.0));
  EXPECT_EQ(r.status, SolveStatus::FactorizationFailed);
}

TEST(SolverStatus, IterationLimitIsNotConverged) {
  // 300 eigenvalues within 3e-7 of each other: two restarts cannot separate the wanted ten.
  SparseMatrix K(300, 300), M(300, 300);
  for (int i = 0; i < 300; ++i) {
    K.insert(i, i) = 1.0 + 1e-9 * i;
    M.insert(i, i) = 1.0;
  }
  RealModeOptions opts;
  opts.maxIterations = 2;
  opts.maxShifts = 5;
  RealModeSolver solver(K, M, opts);
  RealModeResult r;
  ASSERT_NO_THROW(r = solver.lowest(10));
  EXPECT_EQ(r.status, SolveStatus::NotConverged) << r.message;
  EXPECT_FALSE(r.message.empty());
  EXPECT_GE(r.lanczosRuns, 1);
}

TEST(SolverStatus, FarNegativeEigenvaluesAreIndefiniteStiffness) {
  // A cantilever on a spring of -1e6 at its tip: an eigenvalue near -1e6 / m, far below what
  // the downward shifts reach from the automatic sigma_0. A status that says so, not "missing".
  auto b = planarBeam(20, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  const Eigen::Index tip = b.K.rows() - 2;
  b.K.coeffRef(tip, tip) -= 1e6;
  RealModeSolver solver(b.K, b.M);
  const RealModeResult r = solver.lowest(3);
  EXPECT_EQ(r.status, SolveStatus::IndefiniteStiffness) << r.message;
  EXPECT_NE(r.message.find("not positive semi-definite"), std::string::npos) << r.message;
  EXPECT_EQ(r.size(), 0);
  // The same matrices keep the Sturm count of a dense solve: one eigenvalue below zero.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(Eigen::MatrixXd(b.K),
                                                                        Eigen::MatrixXd(b.M));
  EXPECT_EQ((dense.eigenvalues().array() < 0).count(), 1);
  EXPECT_LT(dense.eigenvalues()(0), r.sturmLower);
}

TEST(SolverStatus, ZeroStiffnessModeHasZeroBackwardError) {
  // K = 0: the mode is exact (K phi - 0 M phi = 0); the backward error is 0, not 0/0.
  const auto b = oneDof(0.0, 2.0);
  const RealModeResult r = RealModeSolver(b.K, b.M).lowest(1);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_EQ(r.size(), 1);
  EXPECT_EQ(r.eigenvalues(0), 0.0);
  EXPECT_EQ(r.backwardErrors(0), 0.0);
}

TEST(SolverStatus, BadArgumentsThrow) {
  const auto b = planarBeam(10, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  const auto c = planarBeam(11, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  EXPECT_THROW(RealModeSolver(b.K, c.M), EigenArgumentError);
  SparseMatrix upper = b.K.triangularView<Eigen::Upper>();
  EXPECT_THROW(RealModeSolver(upper, b.M), EigenArgumentError); // one triangle only
  RealModeSolver solver(b.K, b.M);
  EXPECT_THROW(solver.lowest(0), EigenArgumentError);
  EXPECT_THROW(solver.lowest(static_cast<int>(b.K.rows()) + 1), EigenArgumentError); // > rank M
  EXPECT_THROW(solver.belowFrequency(-1.0), EigenArgumentError);
  EXPECT_THROW(solver.band(5.0, 2.0), EigenArgumentError);
}

TEST(SolverStatus, ZeroModeCounting) {
  Eigen::VectorXd f(6);
  f << 1e-7, -2e-6, 3e-8, 1.2, 3.4, 7.0;
  EXPECT_EQ(countZeroModes(f), 3);
  EXPECT_EQ(countZeroModes(f, 1.2, 1e-4), 3);
  Eigen::VectorXd elastic(3);
  elastic << 1.0, 2.0, 3.0;
  EXPECT_EQ(countZeroModes(elastic), 0);
}

// RealModeOptions::interrupt: the sweep stops at its next restart or slice and returns the
// modes of the slices its Sturm counts verified, no others.
TEST(SolverStatus, AnInterruptedSweepKeepsTheVerifiedSlicesOnly) {
  const auto b = planarBeam(200, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  RealModeOptions opts;
  opts.maxNevPerRun = 30; // 120 modes: several slices
  const RealModeResult whole = RealModeSolver(b.K, b.M, opts).lowest(120);
  ASSERT_TRUE(whole.ok()) << whole.message;

  volatile std::sig_atomic_t flag = 0;
  opts.interrupt = &flag;
  opts.progress = [&](const std::string& line) { // a signal once the first slice is verified
    if (line.find("all found") != std::string::npos) flag = 2;
  };
  const RealModeResult r = RealModeSolver(b.K, b.M, opts).lowest(120);
  EXPECT_EQ(r.status, SolveStatus::Interrupted) << r.message;
  EXPECT_NE(r.message.find("interrupted"), std::string::npos) << r.message;
  ASSERT_GT(r.size(), 0);
  ASSERT_LT(r.size(), 120);
  EXPECT_EQ(r.sturmCount, r.size());
  // The verified slice is [sturmLower, sturmUpper): a dense solve counts as many eigenvalues
  // below its top (an independent reference for the count).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(
      Eigen::MatrixXd(b.K), Eigen::MatrixXd(b.M), Eigen::EigenvaluesOnly);
  EXPECT_EQ((dense.eigenvalues().array() < r.sturmUpper).count(), r.size());
  // They are the lowest modes, as the uninterrupted solve finds them.
  for (Eigen::Index j = 0; j < r.size(); ++j) {
    EXPECT_NEAR(r.eigenvalues(j), whole.eigenvalues(j), 1e-10 * whole.eigenvalues(j)) << j;
    EXPECT_GT(std::abs(r.shapes.col(j).dot(b.M * whole.shapes.col(j))), 1 - 1e-8) << j;
    EXPECT_LT(r.backwardErrors(j), 1e-12) << j;
  }
}

TEST(SolverStatus, AnInterruptBeforeAnySliceKeepsNothing) {
  const auto b = planarBeam(40, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  volatile std::sig_atomic_t flag = 15;
  RealModeOptions opts;
  opts.interrupt = &flag;
  const RealModeResult r = RealModeSolver(b.K, b.M, opts).lowest(10);
  EXPECT_EQ(r.status, SolveStatus::Interrupted) << r.message;
  EXPECT_EQ(r.size(), 0);
  EXPECT_EQ(r.sturmCount, 0);
}

// ARPACK's failures come back with the routine, its info and what it means: a zero start
// vector is dnaupd's info = -9 (ARPACK's documentation of dnaupd).
TEST(SolverStatus, ArpackFailureIsNamedWithItsInfo) {
  namespace arnoldi = flexdyn::eig::detail;
  const Eigen::Index n = 20;
  const arnoldi::RealOperator op = [&](const double* x, double* y) {
    for (Eigen::Index i = 0; i < n; ++i) y[i] = (1.0 + static_cast<double>(i)) * x[i];
  };
  const arnoldi::ArnoldiRun run =
      arnoldi::runArnoldi(n, op, 4, 10, 1e-12, 100, Eigen::VectorXd::Zero(n));
  EXPECT_EQ(run.info, -9);
  const std::string m = arnoldi::arpackFailure(run, 4, 10);
  EXPECT_NE(m.find("dnaupd info = -9"), std::string::npos) << m;
  EXPECT_NE(m.find("start vector is zero"), std::string::npos) << m;
  EXPECT_NE(m.find("nev = 4, ncv = 10"), std::string::npos) << m;
  // A good start vector: no failure to name.
  const arnoldi::ArnoldiRun good =
      arnoldi::runArnoldi(n, op, 4, 10, 1e-12, 100, Eigen::VectorXd::Ones(n));
  EXPECT_EQ(good.info, 0);
  EXPECT_EQ(arnoldi::arpackFailure(good, 4, 10), "");
  EXPECT_EQ(good.converged, 4);
}
