// Singular M (lumped mass, massless rotations): shift-invert mode 3 sees ω² = ∞ for the
// massless directions. Compare with the dense solution of the statically condensed problem
// K_c = K_tt − K_tr K_rr⁻¹ K_rt, M_tt, and check that the shapes carry no null(M)
// contamination: the massless rows of K φ = ω² M φ read K_rt φ_t + K_rr φ_r = 0.
#include "eigen/RealModeSolver.hpp"

#include "BeamMatrices.hpp"
#include "ModeCheck.hpp"

#include <gtest/gtest.h>

using namespace flexdyn::eig;
using namespace flexdyn::eig::test;

namespace {

struct Condensed {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd shapes; // full length, M-normalised
};

// Planar beam: even DOFs are translations (mass), odd DOFs rotations (massless).
Condensed condense(const BeamMatrices& b) {
  const Eigen::MatrixXd K(b.K), M(b.M);
  const Eigen::Index nt = K.rows() / 2;
  Eigen::MatrixXd Ktt(nt, nt), Ktr(nt, nt), Krr(nt, nt), Mtt(nt, nt);
  for (Eigen::Index i = 0; i < nt; ++i)
    for (Eigen::Index j = 0; j < nt; ++j) {
      Ktt(i, j) = K(2 * i, 2 * j);
      Ktr(i, j) = K(2 * i, 2 * j + 1);
      Krr(i, j) = K(2 * i + 1, 2 * j + 1);
      Mtt(i, j) = M(2 * i, 2 * j);
    }
  const Eigen::LDLT<Eigen::MatrixXd> Krr_f(Krr);
  const Eigen::MatrixXd Kc = Ktt - Ktr * Krr_f.solve(Ktr.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Kc + Kc.transpose()), Mtt);
  Condensed c{es.eigenvalues(), Eigen::MatrixXd(K.rows(), nt)};
  const Eigen::MatrixXd phiR = -Krr_f.solve(Ktr.transpose() * es.eigenvectors()); // φ_r
  for (Eigen::Index i = 0; i < nt; ++i) {
    c.shapes.row(2 * i) = es.eigenvectors().row(i);
    c.shapes.row(2 * i + 1) = phiR.row(i);
  }
  return c;
}

void checkAgainstCondensed(const BeamMatrices& b, const RealModeResult& r, Eigen::Index first) {
  const Condensed c = condense(b);
  ASSERT_LE(first + r.size(), c.lambda.size());
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    const double ref = c.lambda(first + i);
    EXPECT_NEAR(r.eigenvalues(i), ref, 1e-9 * std::abs(ref) + 1e-13 * c.lambda.maxCoeff()) << i;
    // Shape agrees with the condensed one up to sign (distinct eigenvalues).
    const double cosine = std::abs(r.shapes.col(i).dot(b.M * c.shapes.col(first + i)));
    if (std::abs(ref) > 1e-6 * c.lambda(2)) {
      EXPECT_NEAR(cosine, 1.0, 1e-8) << i;
    }
    // Massless rows: K_r· φ = 0 relative to the stiffness acting on the shape.
    const Eigen::VectorXd kx = b.K * r.shapes.col(i);
    const Eigen::VectorXd bound = b.K.cwiseAbs() * r.shapes.col(i).cwiseAbs();
    for (Eigen::Index j = 1; j < kx.size(); j += 2)
      EXPECT_LT(std::abs(kx(j)), 1e-10 * bound.maxCoeff()) << i;
    EXPECT_LT(r.backwardErrors(i), 1e-13) << i;
  }
  EXPECT_LT(orthonormalityError(b.M, r.shapes), 1e-10);
}

} // namespace

TEST(SingularMass, LumpedCantileverBelowFmax) {
  const auto b = planarBeam(60, 10.0, 6.4e4, 0.5, MassModel::Lumped, Support::Cantilever);
  const Condensed c = condense(b);
  RealModeOptions opts;
  opts.batchSize = 8;
  RealModeSolver solver(b.K, b.M, opts);
  const RealModeResult r = solver.belowFrequency(0.5 * (hz(c.lambda(19)) + hz(c.lambda(20))));
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_EQ(r.size(), 20);
  EXPECT_EQ(r.sturmCount, 20);
  checkAgainstCondensed(b, r, 0);
}

TEST(SingularMass, LumpedFreeFreeWithRigidModes) {
  const auto b = planarBeam(60, 10.0, 6.4e4, 0.5, MassModel::Lumped, Support::FreeFree);
  RealModeSolver solver(b.K, b.M);
  const RealModeResult r = solver.lowest(8);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_EQ(r.size(), 8);
  EXPECT_EQ(countZeroModes(r.frequenciesHz), 2);
  checkAgainstCondensed(b, r, 0);
}

TEST(SingularMass, AllFiniteModesOfASmallModel) {
  // 10 elements, 11 masses: ask for every finite eigenvalue. ARPACK sees ν = 0 for the
  // 11 massless directions; none of them may come back as a mode.
  const auto b = planarBeam(10, 10.0, 6.4e4, 0.5, MassModel::Lumped, Support::FreeFree);
  const Condensed c = condense(b);
  RealModeOptions opts;
  opts.batchSize = 4;
  RealModeSolver solver(b.K, b.M, opts);
  const RealModeResult r = solver.belowFrequency(2.0 * hz(c.lambda(c.lambda.size() - 1)));
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  EXPECT_EQ(r.size(), c.lambda.size());
  EXPECT_EQ(r.sturmCount, c.lambda.size());
  checkAgainstCondensed(b, r, 0);
}

TEST(SingularMass, ASingleDof) {
  // k = 400, m = 1 (data/decks/sdof_spring_mass.bdf): ω² = 400, φ = ±1. ARPACK cannot run on
  // one DOF; range(OP) is the mode itself.
  const auto b = oneDof(400.0, 1.0);
  const RealModeResult r = RealModeSolver(b.K, b.M).lowest(1);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_EQ(r.size(), 1);
  EXPECT_EQ(r.sturmCount, 1);
  EXPECT_NEAR(r.eigenvalues(0), 400.0, 1e-12 * 400.0);
  EXPECT_NEAR(std::abs(r.shapes(0, 0)), 1.0, 1e-14);
}
