// Numerical failures come back as statuses, bad arguments as EigenArgumentError.
#include "eigen/EigenError.hpp"
#include "eigen/RealModeSolver.hpp"

#include "BeamMatrices.hpp"

#include <gtest/gtest.h>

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
