// ShiftInvertOperator: (K − σM)⁻¹ against a dense solve, Sturm counts against a dense
// eigen-decomposition, factor kinds, perturbation off an eigenvalue, failure statuses.
#include "eigen/ShiftInvertOperator.hpp"
#include "eigen/EigenError.hpp"

#include "BeamMatrices.hpp"
#include "ModeCheck.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace flexdyn::eig;
using namespace flexdyn::eig::test;

namespace {

double solveError(const ShiftInvertOperator& op, const SparseMatrix& K, const SparseMatrix& M) {
  const Eigen::Index n = K.rows();
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::VectorXd x(n), y(n);
  for (Eigen::Index i = 0; i < n; ++i) x(i) = g(rng);
  op.performOp(x.data(), y.data());
  const Eigen::MatrixXd A = Eigen::MatrixXd(K) - op.shift() * Eigen::MatrixXd(M);
  // Normwise backward error of the solve: ‖Ay − x‖ / (‖A‖‖y‖ + ‖x‖).
  return (A * y - x).norm() / (A.norm() * y.norm() + x.norm());
}

} // namespace

TEST(ShiftInvertOperator, SpdShiftUsesSupernodalCholesky) {
  const auto b = planarBeam(40, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  ShiftInvertOperator op(b.K, b.M);
  EXPECT_EQ(op.rows(), b.K.rows());
  ASSERT_EQ(op.setShift(-10.0), FactorStatus::Success);
  EXPECT_EQ(op.factorKind(), FactorKind::Cholesky);
  EXPECT_EQ(op.negativeCount(), 0);
  EXPECT_DOUBLE_EQ(op.shift(), -10.0);
  EXPECT_GT(op.factorNonzeros(), 0.0);
  EXPECT_LT(solveError(op, b.K, b.M), 1e-15);
}

TEST(ShiftInvertOperator, IndefiniteShiftGivesSturmCount) {
  const auto b = planarBeam(40, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  const Eigen::VectorXd lambda = denseEigenvalues(b.K, b.M);
  ShiftInvertOperator op(b.K, b.M);
  for (int k : {1, 3, 7, 20, 60}) {
    const double sigma = 0.5 * (lambda(k - 1) + lambda(k)); // k eigenvalues below σ
    ASSERT_EQ(op.setShift(sigma), FactorStatus::Success) << k;
    EXPECT_EQ(op.factorKind(), FactorKind::LDLt);
    EXPECT_EQ(op.negativeCount(), k);
    EXPECT_EQ(op.inertia().negative + op.inertia().positive, op.rows());
    EXPECT_LT(solveError(op, b.K, b.M), 1e-14) << k;
  }
  // Explicit LDLᵀ below the spectrum agrees with the Cholesky verdict.
  ASSERT_EQ(op.setShift(-1.0, FactorKind::LDLt), FactorStatus::Success);
  EXPECT_EQ(op.factorKind(), FactorKind::LDLt);
  EXPECT_EQ(op.negativeCount(), 0);
  EXPECT_EQ(op.factorizations(), 2 * 5 + 1); // Auto inside the spectrum tries LLᵀ first
}

TEST(ShiftInvertOperator, SingularMassCountsFiniteEigenvaluesOnly) {
  const auto b = planarBeam(30, 2.0, 3.0, 1.5, MassModel::Lumped, Support::Cantilever);
  ShiftInvertOperator op(b.K, b.M);
  // Reference: statically condensed problem on the translations (even DOFs).
  const Eigen::MatrixXd K = Eigen::MatrixXd(b.K), M = Eigen::MatrixXd(b.M);
  const Eigen::Index nt = K.rows() / 2;
  Eigen::MatrixXd Ktt(nt, nt), Ktr(nt, nt), Krr(nt, nt), Mtt(nt, nt);
  for (Eigen::Index i = 0; i < nt; ++i)
    for (Eigen::Index j = 0; j < nt; ++j) {
      Ktt(i, j) = K(2 * i, 2 * j);
      Ktr(i, j) = K(2 * i, 2 * j + 1);
      Krr(i, j) = K(2 * i + 1, 2 * j + 1);
      Mtt(i, j) = M(2 * i, 2 * j);
    }
  const Eigen::MatrixXd Kc = Ktt - Ktr * Krr.ldlt().solve(Ktr.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kc, Mtt);
  const Eigen::VectorXd lambda = es.eigenvalues();
  for (int k : {2, 10, 29}) {
    ASSERT_EQ(op.setShift(0.5 * (lambda(k - 1) + lambda(k))), FactorStatus::Success);
    EXPECT_EQ(op.negativeCount(), k);
  }
  ASSERT_EQ(op.setShift(2.0 * lambda(nt - 1)), FactorStatus::Success);
  EXPECT_EQ(op.negativeCount(), nt); // all finite eigenvalues, none of the infinite ones
}

TEST(ShiftInvertOperator, ShiftOnEigenvalueIsPerturbed) {
  SparseMatrix K(4, 4), M(4, 4);
  for (int i = 0; i < 4; ++i) {
    K.insert(i, i) = i + 1.0;
    M.insert(i, i) = 1.0;
  }
  ShiftInvertOperator op(K, M);
  ASSERT_EQ(op.setShift(2.0), FactorStatus::Success); // exact zero pivot at σ = λ₂ = 2
  EXPECT_GE(op.perturbations(), 1);
  EXPECT_NE(op.shift(), 2.0);
  EXPECT_NEAR(op.shift(), 2.0, 1e-4);
  EXPECT_DOUBLE_EQ(op.requestedShift(), 2.0);
  EXPECT_EQ(op.negativeCount(), op.shift() > 2.0 ? 2 : 1); // Sturm count of the shift used

  ShiftInvertOptions strict;
  strict.maxShiftPerturbations = 0;
  ShiftInvertOperator op0(K, M, strict);
  EXPECT_EQ(op0.setShift(3.0), FactorStatus::SingularShift);
  EXPECT_EQ(op0.status(), FactorStatus::SingularShift);
  EXPECT_THROW(op0.performOp(nullptr, nullptr), EigenArgumentError);
}

TEST(ShiftInvertOperator, FailuresAreStatusesNotCrashes) {
  auto b = planarBeam(10, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  ShiftInvertOperator op(b.K, b.M);
  EXPECT_EQ(op.setShift(1e6, FactorKind::Cholesky), FactorStatus::NotPositiveDefinite);
  b.K.coeffRef(3, 3) = std::numeric_limits<double>::quiet_NaN();
  ShiftInvertOperator bad(b.K, b.M);
  EXPECT_EQ(bad.setShift(-1.0), FactorStatus::NonFinite);
  EXPECT_STREQ(toString(FactorStatus::NonFinite), "non-finite entries");
}

TEST(ShiftInvertOperator, BadArgumentsThrow) {
  SparseMatrix K(3, 3), M(4, 4);
  EXPECT_THROW(ShiftInvertOperator(K, M), EigenArgumentError);
  SparseMatrix R(3, 4);
  EXPECT_THROW(ShiftInvertOperator(R, R), EigenArgumentError);
}

TEST(ShiftInvertOperator, PerformOpAllocatesNothing) {
  const auto b = spaceBeam(50, 10.0, 1e4, 1e2, 50.0, 1.0, 0.01, MassModel::Consistent,
                           Support::FreeFree, Eigen::Vector3d(1, 2, 3));
  ShiftInvertOperator op(b.K, b.M);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(op.rows()), y(op.rows());
  for (FactorKind kind : {FactorKind::Cholesky, FactorKind::LDLt}) {
    ASSERT_EQ(op.setShift(-1.0, kind), FactorStatus::Success);
    op.performOp(x.data(), y.data()); // first solve may size the workspace
    const long before = op.cholmodAllocations();
    for (int r = 0; r < 20; ++r) op.performOp(x.data(), y.data());
    EXPECT_EQ(op.cholmodAllocations(), before) << toString(kind);
  }
}
