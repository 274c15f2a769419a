// Exact repeated pairs: a square-section 3-D beam along a skew axis has every bending
// frequency twice, with eigenvectors mixing all global DOFs. The solver must return both
// copies, equal to 1e-8, M-orthonormal, each a true eigenvector; Sturm counts include both.
#include "eigen/RealModeSolver.hpp"

#include "BeamMatrices.hpp"
#include "ModeCheck.hpp"

#include <gtest/gtest.h>

using namespace flexdyn::eig;
using namespace flexdyn::eig::test;

namespace {

BeamMatrices skewBeam(Support support, MassModel model = MassModel::Consistent) {
  // EA, GJ chosen so that axial and torsion modes interleave with the bending pairs.
  return spaceBeam(40, 10.0, 2.0e6, 1.0e4, 5.0e3, 2.0, 0.05, model, support,
                   Eigen::Vector3d(1.0, 2.0, 3.0));
}

// Indices of the eigenvalue pairs (i, i+1) with relative gap below 1e-8.
std::vector<Eigen::Index> pairStarts(const RealModeResult& r) {
  std::vector<Eigen::Index> p;
  for (Eigen::Index i = 0; i + 1 < r.size(); ++i)
    if (std::abs(r.eigenvalues(i + 1) - r.eigenvalues(i)) < 1e-8 * std::abs(r.eigenvalues(i))) {
      p.push_back(i);
      ++i;
    }
  return p;
}

} // namespace

TEST(RepeatedModes, CantileverPairsResolved) {
  const auto b = skewBeam(Support::Cantilever);
  const Eigen::VectorXd dense = denseEigenvalues(b.K, b.M);
  RealModeSolver solver(b.K, b.M);
  const RealModeResult r = solver.lowest(9); // pairs 1-2, 3-4, ...: the 9th completes a pair
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_GE(r.size(), 9);
  EXPECT_EQ(r.sturmCount, r.size());
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    EXPECT_NEAR(r.eigenvalues(i), dense(i), 1e-9 * dense(i) + 1e-13 * dense.maxCoeff()) << i;
    EXPECT_LT(r.backwardErrors(i), 1e-14) << i;
  }
  const auto pairs = pairStarts(r);
  EXPECT_GE(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], 0); // first bending pair
  for (Eigen::Index i : pairs) {
    EXPECT_NEAR(r.eigenvalues(i + 1) / r.eigenvalues(i), 1.0, 1e-8);
    EXPECT_LT(orthonormalityError(b.M, r.shapes.middleCols(i, 2)), 1e-12) << i;
  }
  EXPECT_LT(orthonormalityError(b.M, r.shapes), 1e-10);
}

TEST(RepeatedModes, TruncatedPairIsCompleted) {
  const auto b = skewBeam(Support::Cantilever);
  RealModeSolver solver(b.K, b.M);
  const RealModeResult r = solver.lowest(1); // λ₁ = λ₂: both copies come back
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  EXPECT_EQ(r.size(), 2);
  EXPECT_EQ(r.sturmCount, 2);
  EXPECT_LT(orthonormalityError(b.M, r.shapes), 1e-12);
}

TEST(RepeatedModes, FreeFreeSixRigidModesAndPairsBelowFmax) {
  const auto b = skewBeam(Support::FreeFree);
  const Eigen::VectorXd dense = denseEigenvalues(b.K, b.M);
  // f_max in the first clear gap above the 7th elastic eigenvalue (never inside a pair).
  Eigen::Index k = 12;
  while (dense(k + 1) < dense(k) * (1 + 1e-3)) ++k;
  const Eigen::Index expected = k + 1;
  const double fmax = 0.5 * (hz(dense(k)) + hz(dense(k + 1)));
  RealModeOptions opts;
  opts.batchSize = 5; // pairs straddle the batch boundaries
  RealModeSolver solver(b.K, b.M, opts);
  const RealModeResult r = solver.belowFrequency(fmax);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_EQ(r.size(), expected);
  EXPECT_EQ(r.sturmCount, expected);
  EXPECT_EQ(countZeroModes(r.frequenciesHz), 6);
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(r.frequenciesHz(i)), 1e-4 * r.frequenciesHz(6));
  for (Eigen::Index i = 6; i < r.size(); ++i) {
    EXPECT_NEAR(r.eigenvalues(i), dense(i), 1e-9 * dense(i) + 1e-13 * dense.maxCoeff()) << i;
    EXPECT_LT(relativeResidual(b.K, b.M, r, i), std::max(1e-8, 2 * residualFloor(b.K, b.M, r, i)));
  }
  EXPECT_LT(orthonormalityError(b.M, r.shapes), 1e-10);
  for (Eigen::Index i : pairStarts(r))
    if (i >= 6) {
      EXPECT_LT(orthonormalityError(b.M, r.shapes.middleCols(i, 2)), 1e-12);
    }
}
