// The block shift-invert Krylov–Schur solver and its spectrum slicing (issue 15): agreement
// with a dense generalized solve and with single-vector ARPACK on the same factor, a 12-fold
// repeated frequency in a band, and slices whose boundaries meet on such clusters.
#include "eigen/RealModeSolver.hpp"
#include "eigen/ShiftInvertOperator.hpp"
#include "eigen/detail/LanczosRun.hpp"

#include "BeamMatrices.hpp"
#include "ModeCheck.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace flexdyn::eig;
using namespace flexdyn::eig::test;

namespace {

/// Principal angles' sines between span(A) and span(B), both M-orthonormal: the largest
/// singular value of (I − B BᵀM) A.
double subspaceSine(const SparseMatrix& M, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::MatrixXd R = A - B * (B.transpose() * (M * A));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(R).singularValues()(0);
}

/// `copies` unconnected copies of one cantilever: every eigenvalue `copies`-fold.
BeamMatrices copiesOf(const BeamMatrices& one, int copies) {
  const Eigen::Index n = one.K.rows();
  std::vector<Eigen::Triplet<double>> k, m;
  for (int c = 0; c < copies; ++c)
    for (int o = 0; o < n; ++o) {
      for (SparseMatrix::InnerIterator it(one.K, o); it; ++it)
        k.emplace_back(c * n + it.row(), c * n + it.col(), it.value());
      for (SparseMatrix::InnerIterator it(one.M, o); it; ++it)
        m.emplace_back(c * n + it.row(), c * n + it.col(), it.value());
    }
  BeamMatrices b = one;
  b.K.resize(copies * n, copies * n);
  b.M.resize(copies * n, copies * n);
  b.K.setFromTriplets(k.begin(), k.end());
  b.M.setFromTriplets(m.begin(), m.end());
  return b;
}

/// Dense eigenvectors of the cluster of dense eigenvalues starting at `first` (M-orthonormal).
Eigen::MatrixXd denseCluster(const BeamMatrices& b, Eigen::Index first, Eigen::Index size) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(b.K),
                                                                     Eigen::MatrixXd(b.M));
  return es.eigenvectors().middleCols(first, size);
}

} // namespace

TEST(BlockKrylovSchur, AgreesWithDenseSolveAndWithArpack) {
  // A 3-D free-free beam with bending pairs, axial and torsion modes: 246 DOF, 40 modes.
  const auto b = spaceBeam(40, 10.0, 2.0e6, 1.0e4, 5.0e3, 2.0, 0.05, MassModel::Consistent,
                           Support::Cantilever, Eigen::Vector3d(1.0, 2.0, 3.0));
  // The dense reference's error is absolute, of order u·ω²_max (RealModeSolverTest's denseTol).
  const Eigen::VectorXd dense = denseEigenvalues(b.K, b.M);
  for (int block : {1, 4, 8, 16}) {
    RealModeOptions opts;
    opts.blockSize = block;
    RealModeSolver solver(b.K, b.M, opts);
    const RealModeResult r = solver.lowest(40);
    ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
    ASSERT_GE(r.size(), 40);
    for (Eigen::Index i = 0; i < 40; ++i)
      EXPECT_NEAR(r.eigenvalues(i), dense(i), 1e-10 * dense(i) + 1e-13 * dense.maxCoeff())
          << "block " << block << " " << i;
    EXPECT_LT(orthonormalityError(b.M, r.shapes), 1e-10);

    // ARPACK (dsaupd, mode 3) on the same shift, the previous solver's engine: frequencies to
    // 1e-10, MAC > 0.9999 for single modes, subspace sines < 1e-6 for the pairs.
    ShiftInvertOperator op(b.K, b.M);
    ASSERT_EQ(op.setShift(-1.0), FactorStatus::Success);
    const flexdyn::eig::detail::LanczosRun a = flexdyn::eig::detail::runShiftInvertLanczos(
        op, b.M, 40, 100, 1e-14, 300, Eigen::VectorXd::Ones(b.K.rows()));
    ASSERT_EQ(a.converged, 40);
    std::vector<Eigen::Index> order(40);
    for (Eigen::Index i = 0; i < 40; ++i) order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(),
              [&](Eigen::Index x, Eigen::Index y) { return a.eigenvalues(x) < a.eigenvalues(y); });
    for (Eigen::Index i = 0; i < 40;) {
      Eigen::Index j = i + 1;
      while (j < 40 && r.eigenvalues(j) - r.eigenvalues(j - 1) < 1e-6 * r.eigenvalues(j)) ++j;
      Eigen::MatrixXd A(b.K.rows(), j - i);
      for (Eigen::Index c = i; c < j; ++c) {
        const Eigen::Index ia = order[static_cast<std::size_t>(c)];
        EXPECT_NEAR(r.eigenvalues(c), a.eigenvalues(ia), 1e-10 * a.eigenvalues(ia)) << c;
        A.col(c - i) = a.vectors.col(ia);
      }
      if (j - i == 1) {
        const double mac = std::pow(A.col(0).dot(b.M * r.shapes.col(i)), 2);
        EXPECT_GT(mac, 0.9999) << "mode " << i;
      } else {
        EXPECT_LT(subspaceSine(b.M, A, r.shapes.middleCols(i, j - i)), 1e-6) << "cluster " << i;
      }
      i = j;
    }
  }
}

TEST(BlockKrylovSchur, TwelveFoldFrequencyInABandLosesNone) {
  // Twelve unconnected cantilevers (720 DOF): each eigenvalue is 12-fold, more than a block of
  // 8 holds from one start block. The band holds the second of them only.
  const auto one = planarBeam(30, 10.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  const auto b = copiesOf(one, 12);
  const Eigen::VectorXd single = denseEigenvalues(one.K, one.M);
  const double f1 = 0.5 * (hz(single(0)) + hz(single(1)));
  const double f2 = 0.5 * (hz(single(1)) + hz(single(2)));
  RealModeSolver solver(b.K, b.M);
  const RealModeResult r = solver.band(f1, f2);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_EQ(r.size(), 12);
  EXPECT_EQ(r.sturmCount, 12);
  const double tol = 1e-10 * single(1) + 1e-13 * single.maxCoeff(); // dense: error u·ω²_max
  for (Eigen::Index i = 0; i < 12; ++i) EXPECT_NEAR(r.eigenvalues(i), single(1), tol);
  EXPECT_LT(orthonormalityError(b.M, r.shapes), 1e-10);
  EXPECT_LT(subspaceSine(b.M, r.shapes, denseCluster(b, 12, 12)), 1e-6);
}

TEST(BlockKrylovSchur, SlicesMeetingOnClustersNeitherDuplicateNorDrop) {
  // f_max above three 12-fold eigenvalues (36 modes) with five modes per slice: the slice
  // boundaries fall among the clusters, and each count decides what is missing.
  const auto one = planarBeam(30, 10.0, 1.0, 1.0, MassModel::Consistent, Support::Cantilever);
  const auto b = copiesOf(one, 12);
  const Eigen::VectorXd single = denseEigenvalues(one.K, one.M);
  for (int batch : {5, 12, 150}) {
    RealModeOptions opts;
    opts.batchSize = batch;
    RealModeSolver solver(b.K, b.M, opts);
    const RealModeResult r = solver.belowFrequency(0.5 * (hz(single(2)) + hz(single(3))));
    ASSERT_EQ(r.status, SolveStatus::Success) << "batch " << batch << ": " << r.message;
    ASSERT_EQ(r.size(), 36) << "batch " << batch;
    EXPECT_EQ(r.sturmCount, 36);
    for (Eigen::Index i = 0; i < 36; ++i)
      EXPECT_NEAR(r.eigenvalues(i), single(i / 12),
                  1e-10 * single(i / 12) + 1e-13 * single.maxCoeff())
          << i;
    EXPECT_LT(orthonormalityError(b.M, r.shapes), 1e-10);
    for (Eigen::Index c = 0; c < 3; ++c)
      EXPECT_LT(subspaceSine(b.M, r.shapes.middleCols(12 * c, 12), denseCluster(b, 12 * c, 12)),
                1e-6)
          << "cluster " << c << ", batch " << batch;
    if (batch == 5) {
      EXPECT_GE(r.factorizations, 3);
    }
  }
}
