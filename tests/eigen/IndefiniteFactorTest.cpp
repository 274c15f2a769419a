// The indefinite (MUMPS multifrontal LDLᵀ) path of ShiftInvertOperator: inertia against a dense
// eigen-decomposition at many shifts, 2×2 pivots, both orderings, exact singular shifts,
// non-finite input, switching factor kinds, block solves.
#include "eigen/EigenError.hpp"
#include "eigen/ShiftInvertOperator.hpp"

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

// Normwise backward error ‖AY − X‖ / (‖A‖‖Y‖ + ‖X‖) of Y = A⁻¹X, A = K − σM.
double solveError(const ShiftInvertOperator& op, const SparseMatrix& K, const SparseMatrix& M,
                  Eigen::Index columns = 1) {
  const Eigen::Index n = K.rows();
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  Eigen::MatrixXd X(n, columns), Y(n, columns);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = g(rng);
  if (columns == 1)
    op.performOp(X.data(), Y.data());
  else
    op.performOp(X.data(), Y.data(), columns);
  const Eigen::MatrixXd A = Eigen::MatrixXd(K) - op.shift() * Eigen::MatrixXd(M);
  return (A * Y - X).norm() / (A.norm() * Y.norm() + X.norm());
}

SparseMatrix diagonal(const Eigen::VectorXd& d) {
  SparseMatrix D(d.size(), d.size());
  for (Eigen::Index i = 0; i < d.size(); ++i) D.insert(i, i) = d(i);
  D.makeCompressed();
  return D;
}

} // namespace

TEST(IndefiniteFactor, InertiaMatchesDenseSpectrumAtManyShifts) {
  // 3-D free-free beam: 6 zero eigenvalues, bending pairs, axial and torsion modes (n = 306).
  const auto b = spaceBeam(50, 10.0, 1e4, 1e2, 50.0, 1.0, 0.01, MassModel::Consistent,
                           Support::FreeFree, Eigen::Vector3d(1, 2, 3));
  const Eigen::VectorXd lambda = denseEigenvalues(b.K, b.M);
  const Eigen::Index n = lambda.size();
  for (bool reuse : {true, false}) {
    ShiftInvertOptions opt;
    opt.reuseOrdering = reuse;
    ShiftInvertOperator op(b.K, b.M, opt);
    for (Eigen::Index k : {Eigen::Index(7), Eigen::Index(8), Eigen::Index(15), Eigen::Index(40),
                           Eigen::Index(101), n / 2, n - 30}) {
      // Midway between two distinct eigenvalues: k of them below σ.
      Eigen::Index j = k;
      while (j < n && lambda(j) - lambda(j - 1) < 1e-8 * std::abs(lambda(j))) ++j;
      ASSERT_LT(j, n);
      const double sigma = 0.5 * (lambda(j - 1) + lambda(j));
      ASSERT_EQ(op.setShift(sigma, FactorKind::LDLt), FactorStatus::Success) << k;
      EXPECT_EQ(op.factorKind(), FactorKind::LDLt);
      EXPECT_EQ(op.negativeCount(), j) << "reuse " << reuse << " sigma " << sigma;
      EXPECT_EQ(op.inertia().negative + op.inertia().positive, n);
      EXPECT_LT(solveError(op, b.K, b.M), 1e-13) << k;
      EXPECT_GT(op.factorNonzeros(), 0.0);
    }
    // Below the spectrum the indefinite factor agrees with the Cholesky verdict.
    ASSERT_EQ(op.setShift(-1.0, FactorKind::LDLt), FactorStatus::Success);
    EXPECT_EQ(op.negativeCount(), 0);
  }
}

TEST(IndefiniteFactor, TwoByTwoPivotsKeepTheInertia) {
  // K − σM with a zero diagonal: no 1×1 pivot is acceptable at the start, MUMPS must pivot in
  // 2×2 blocks (or delay). Random sparse symmetric K, diagonal M > 0, σ_i = K_ii / M_ii.
  const int n = 200;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1);
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd m(n);
  for (int i = 0; i < n; ++i) {
    m(i) = 1.0 + 0.5 * (u(rng) + 1.0);
    t.emplace_back(i, i, 3.0 * m(i)); // K_ii = σ M_ii with σ = 3
    for (int e = 0; e < 3; ++e) {
      const int j = col(rng);
      if (j == i) continue;
      const double v = u(rng);
      t.emplace_back(i, j, v);
      t.emplace_back(j, i, v);
    }
  }
  SparseMatrix K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  const SparseMatrix M = diagonal(m);
  const Eigen::VectorXd lambda = denseEigenvalues(K, M);
  ShiftInvertOperator op(K, M);
  for (double sigma : {3.0, 2.5, 3.7, 1.0}) {
    const auto below = (lambda.array() < sigma).count();
    ASSERT_GT((lambda.array() - sigma).abs().minCoeff(), 1e-6); // σ not on an eigenvalue
    ASSERT_EQ(op.setShift(sigma, FactorKind::LDLt), FactorStatus::Success) << sigma;
    EXPECT_EQ(op.perturbations(), 0);
    EXPECT_EQ(op.negativeCount(), below) << sigma;
    EXPECT_LT(solveError(op, K, M), 1e-13) << sigma;
  }
}

TEST(IndefiniteFactor, ExactlySingularShiftIsPerturbed) {
  // Blocks [[2,1],[1,2]] ⊕ [[5,1],[1,5]] ⊕ diag(7, 9): eigenvalues 1, 3, 4, 6, 7, 9 (M = I).
  // K − 3I = [[−1,1],[1,−1]] ⊕ ... is exactly singular: a null pivot whatever the pivot order.
  SparseMatrix K(6, 6);
  const std::vector<Eigen::Triplet<double>> t = {{0, 0, 2}, {0, 1, 1}, {1, 0, 1}, {1, 1, 2},
                                                 {2, 2, 5}, {2, 3, 1}, {3, 2, 1}, {3, 3, 5},
                                                 {4, 4, 7}, {5, 5, 9}};
  K.setFromTriplets(t.begin(), t.end());
  const SparseMatrix M = diagonal(Eigen::VectorXd::Ones(6));

  ShiftInvertOperator op(K, M);
  ASSERT_EQ(op.setShift(3.0, FactorKind::LDLt), FactorStatus::Success);
  EXPECT_GE(op.perturbations(), 1);
  EXPECT_GT(op.shift(), 3.0);
  EXPECT_NEAR(op.shift(), 3.0, 1e-4);
  EXPECT_DOUBLE_EQ(op.requestedShift(), 3.0);
  EXPECT_EQ(op.negativeCount(), 2); // 1 and 3 below the perturbed shift
  EXPECT_LT(solveError(op, K, M), 1e-12);

  ShiftInvertOptions strict;
  strict.maxShiftPerturbations = 0;
  ShiftInvertOperator op0(K, M, strict);
  EXPECT_EQ(op0.setShift(6.0, FactorKind::LDLt), FactorStatus::SingularShift);
  EXPECT_EQ(op0.status(), FactorStatus::SingularShift);
  EXPECT_THROW(op0.performOp(nullptr, nullptr), EigenArgumentError);
  // The same operator recovers at a regular shift.
  ASSERT_EQ(op0.setShift(5.0, FactorKind::LDLt), FactorStatus::Success);
  EXPECT_EQ(op0.negativeCount(), 3);
}

TEST(IndefiniteFactor, NonFiniteEntriesAreAStatus) {
  auto b = planarBeam(20, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  const double sigma = 0.5 * (denseEigenvalues(b.K, b.M)(2) + denseEigenvalues(b.K, b.M)(3));
  auto nanK = b;
  nanK.K.coeffRef(5, 5) = std::numeric_limits<double>::quiet_NaN();
  ShiftInvertOperator opK(nanK.K, nanK.M);
  EXPECT_EQ(opK.setShift(sigma, FactorKind::LDLt), FactorStatus::NonFinite);
  EXPECT_EQ(opK.setShift(sigma), FactorStatus::NonFinite);
  EXPECT_THROW(opK.performOp(nullptr, nullptr), EigenArgumentError);
  auto infM = b;
  infM.M.coeffRef(2, 2) = std::numeric_limits<double>::infinity();
  ShiftInvertOperator opM(infM.K, infM.M);
  EXPECT_EQ(opM.setShift(sigma, FactorKind::LDLt), FactorStatus::NonFinite);
  // σ = 0 does not hide an infinite mass: ∞·0 is NaN.
  EXPECT_EQ(opM.setShift(0.0, FactorKind::LDLt), FactorStatus::NonFinite);
}

TEST(IndefiniteFactor, SwitchingKindsKeepsEachFactorValid) {
  const auto b = planarBeam(40, 1.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  const Eigen::VectorXd lambda = denseEigenvalues(b.K, b.M);
  ShiftInvertOperator op(b.K, b.M);
  const double inside = 0.5 * (lambda(4) + lambda(5));
  for (int round = 0; round < 3; ++round) {
    ASSERT_EQ(op.setShift(-1.0), FactorStatus::Success);
    EXPECT_EQ(op.factorKind(), FactorKind::Cholesky);
    EXPECT_LT(solveError(op, b.K, b.M), 1e-14);
    ASSERT_EQ(op.setShift(inside), FactorStatus::Success); // Auto: LLᵀ fails, then LDLᵀ
    EXPECT_EQ(op.factorKind(), FactorKind::LDLt);
    EXPECT_EQ(op.negativeCount(), 5);
    EXPECT_LT(solveError(op, b.K, b.M), 1e-14);
  }
}

TEST(IndefiniteFactor, BlockSolveEqualsColumnSolves) {
  const auto b = spaceBeam(30, 10.0, 1e4, 1e2, 50.0, 1.0, 0.01, MassModel::Consistent,
                           Support::Cantilever, Eigen::Vector3d(0, 0, 1));
  const Eigen::VectorXd lambda = denseEigenvalues(b.K, b.M);
  ShiftInvertOperator op(b.K, b.M);
  const Eigen::Index n = op.rows(), k = 7;
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(n, k), Y(n, k), y(n, k);
  for (double sigma : {-1.0, 0.5 * (lambda(9) + lambda(10))}) {
    ASSERT_EQ(op.setShift(sigma), FactorStatus::Success);
    op.performOp(X.data(), Y.data(), k);
    for (Eigen::Index c = 0; c < k; ++c) op.performOp(X.col(c).data(), y.col(c).data());
    EXPECT_LT((Y - y).norm(), 1e-12 * y.norm()) << toString(op.factorKind());
    EXPECT_LT(solveError(op, b.K, b.M, k), 1e-14);
    op.performOp(X.data(), Y.data(), 0); // nothing to do
    EXPECT_THROW(op.performOp(X.data(), Y.data(), -1), EigenArgumentError);
  }
}
