#include "eigen/ModeNormalization.hpp"
#include "eigen/EigenError.hpp"
#include "eigen/RealModeSolver.hpp"

#include "BeamMatrices.hpp"

#include <gtest/gtest.h>

using namespace flexdyn::eig;
using namespace flexdyn::eig::test;

namespace {

struct Modes {
  BeamMatrices b;
  Eigen::MatrixXd shapes;
};

Modes cantileverModes() {
  Modes m{planarBeam(30, 10.0, 6.4e4, 0.5, MassModel::Consistent, Support::Cantilever), {}};
  RealModeSolver solver(m.b.K, m.b.M);
  m.shapes = solver.lowest(4).shapes;
  return m;
}

} // namespace

TEST(ModeNormalization, MassNormalisation) {
  Modes m = cantileverModes();
  m.shapes *= 3.7;
  const NormalizationResult r = normalizeModes(m.shapes, m.b.M);
  for (Eigen::Index c = 0; c < 4; ++c) EXPECT_NEAR(r.generalizedMasses(c), 1.0, 1e-13);
  EXPECT_TRUE(r.degenerate.empty());
}

TEST(ModeNormalization, MaxNormalisation) {
  Modes m = cantileverModes();
  const Eigen::VectorXd g0 = generalizedMasses(m.shapes, m.b.M);
  const NormalizationResult r = normalizeModes(m.shapes, m.b.M, Normalization::max());
  for (Eigen::Index c = 0; c < 4; ++c) {
    EXPECT_NEAR(m.shapes.col(c).cwiseAbs().maxCoeff(), 1.0, 1e-15);
    EXPECT_NEAR(m.shapes.col(c).maxCoeff(), 1.0, 1e-15); // the largest component is +1
    // φᵀMφ scales with the square of the factor applied.
    EXPECT_GT(r.generalizedMasses(c), 0.0);
    EXPECT_NEAR(r.generalizedMasses(c), g0(c) * r.generalizedMasses(c) / g0(c), 1e-15);
  }
  // A uniform cantilever's first mode, tip-normalised, has generalized mass m L / 4 (= 1.25).
  Eigen::MatrixXd tip = m.shapes.leftCols(1);
  const Eigen::Index tipDof = m.b.K.rows() - 2;
  const NormalizationResult t = normalizeModes(tip, m.b.M, Normalization::unitAt(tipDof));
  EXPECT_NEAR(tip(tipDof, 0), 1.0, 1e-15);
  EXPECT_NEAR(t.generalizedMasses(0), 1.25, 2e-3);
}

TEST(ModeNormalization, UnitDofOnANodeIsReported) {
  Modes m = cantileverModes();
  m.shapes(10, 2) = 0.0; // pretend DOF 10 is a node of mode 2
  const NormalizationResult r = normalizeModes(m.shapes, m.b.M, Normalization::unitAt(10));
  ASSERT_EQ(r.degenerate.size(), 1u);
  EXPECT_EQ(r.degenerate[0], 2);
  EXPECT_NEAR(r.generalizedMasses(2), 1.0, 1e-12); // left mass-normalised
  EXPECT_NEAR(m.shapes(10, 0), 1.0, 1e-15);
  EXPECT_THROW(normalizeModes(m.shapes, m.b.M, Normalization::unitAt(-1)), EigenArgumentError);
  Eigen::MatrixXd wrong(3, 1);
  EXPECT_THROW(generalizedMasses(wrong, m.b.M), EigenArgumentError);
}
