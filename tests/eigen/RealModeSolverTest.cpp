// RealModeSolver on uniform Euler–Bernoulli beams: closed-form frequencies, residuals,
// M-orthonormality, Sturm counts, f_max and band requests against a dense reference solve.
#include "eigen/RealModeSolver.hpp"
#include "eigen/EigenError.hpp"

#include "BeamMatrices.hpp"
#include "ModeCheck.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

using namespace flexdyn::eig;
using namespace flexdyn::eig::test;

namespace {

// The report's Table 2 cantilever: M = 5 slug, L = 10 ft, EI chosen for f1 = 2 Hz.
constexpr double kL = 10.0, kMass = 0.5;
const double kEI = std::pow(2.0 * std::numbers::pi * 2.0 / (1.8751040687 * 1.8751040687), 2) *
                   kMass * std::pow(kL, 4);

void expectGoodModes(const BeamMatrices& b, const RealModeResult& r, Eigen::Index firstElastic) {
  // ‖Kφ − ω²Mφ‖/‖Kφ‖ < 1e-8, or within the double-precision floor where that is above 1e-8.
  for (Eigen::Index c = firstElastic; c < r.size(); ++c)
    EXPECT_LT(relativeResidual(b.K, b.M, r, c), std::max(1e-8, 2 * residualFloor(b.K, b.M, r, c)))
        << "mode " << c;
  for (Eigen::Index c = 0; c < r.size(); ++c) EXPECT_LT(r.backwardErrors(c), 1e-14) << c;
  EXPECT_LT(orthonormalityError(b.M, r.shapes), 1e-10);
  for (Eigen::Index c = 1; c < r.size(); ++c) EXPECT_LE(r.eigenvalues(c - 1), r.eigenvalues(c));
}

// The dense reference (Cholesky of M, then a standard symmetric solve) has an absolute error
// of order u·ω²_max, so its lowest eigenvalues carry a relative error up to ~1e-9.
double denseTol(const Eigen::VectorXd& dense, int i) {
  return 1e-10 * std::abs(dense(i)) + 1e-13 * dense.maxCoeff();
}

} // namespace

// Closed forms within 0.1% (consistent mass); lumped mass at 100 elements is itself 0.115% low
// on the 5th free-free mode (a discretisation error, checked against dense solves elsewhere).
double closedFormTolerance(MassModel model) {
  return model == MassModel::Consistent ? 1e-3 : 2e-3;
}

TEST(RealModeSolver, CantileverMatchesClosedForm) {
  for (MassModel model : {MassModel::Consistent, MassModel::Lumped}) {
    const auto b = planarBeam(100, kL, kEI, kMass, model, Support::Cantilever);
    std::vector<std::string> lines;
    RealModeOptions opts;
    opts.progress = [&](const std::string& s) { lines.push_back(s); };
    RealModeSolver solver(b.K, b.M, opts);
    const RealModeResult r = solver.lowest(5);
    ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
    ASSERT_EQ(r.size(), 5);
    for (int i = 0; i < 5; ++i) {
      const double exact = beamOmega(kCantileverBetaL[i], kL, kEI, kMass);
      EXPECT_NEAR(std::sqrt(r.eigenvalues(i)) / exact, 1.0, closedFormTolerance(model)) << i;
      EXPECT_NEAR(r.frequenciesHz(i) * 2 * std::numbers::pi / exact, 1.0,
                  closedFormTolerance(model));
    }
    EXPECT_NEAR(r.frequenciesHz(0), 2.0, 2e-3);
    expectGoodModes(b, r, 0);
    EXPECT_EQ(r.sturmCount, 5); // eigenvalues below ω²₅ (1 + margin)
    EXPECT_GT(r.sturmUpper, r.eigenvalues(4));
    EXPECT_LT(r.sturmUpper, r.eigenvalues(4) * (1 + 1e-5));
    EXPECT_FALSE(lines.empty());
    EXPECT_GE(r.factorizations, 2);
    EXPECT_GE(r.operatorApplications, 5);
  }
}

TEST(RealModeSolver, FreeFreeBeamRigidAndElasticModes) {
  for (MassModel model : {MassModel::Consistent, MassModel::Lumped}) {
    const auto b = planarBeam(100, kL, kEI, kMass, model, Support::FreeFree);
    RealModeSolver solver(b.K, b.M);
    const RealModeResult r = solver.lowest(7);
    ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
    ASSERT_EQ(r.size(), 7);
    EXPECT_EQ(r.sturmCount, 7);
    EXPECT_EQ(countZeroModes(r.frequenciesHz), 2); // planar: heave and pitch
    const double f1 = beamOmega(kFreeFreeBetaL[0], kL, kEI, kMass) / (2 * std::numbers::pi);
    EXPECT_EQ(countZeroModes(r.frequenciesHz, f1, 1e-4), 2);
    for (int i = 0; i < 2; ++i) EXPECT_LT(std::abs(r.frequenciesHz(i)), 1e-4 * f1) << i;
    for (int i = 0; i < 5; ++i) {
      const double exact = beamOmega(kFreeFreeBetaL[i], kL, kEI, kMass);
      EXPECT_NEAR(std::sqrt(r.eigenvalues(i + 2)) / exact, 1.0, closedFormTolerance(model)) << i;
    }
    expectGoodModes(b, r, 2);
    // Rigid shapes: K φ ≈ 0 relative to the stiffness scale.
    for (int i = 0; i < 2; ++i)
      EXPECT_LT((b.K * r.shapes.col(i)).norm() / r.shapes.col(i).norm(),
                1e-10 * Eigen::MatrixXd(b.K).cwiseAbs().colwise().sum().maxCoeff());
  }
}

TEST(RealModeSolver, BelowFrequencyReturnsEveryModeBelowFmax) {
  const auto b = planarBeam(30, kL, kEI, kMass, MassModel::Consistent, Support::Cantilever);
  const Eigen::VectorXd dense = denseEigenvalues(b.K, b.M);
  for (int batch : {4, 7, 24}) {
    RealModeOptions opts;
    opts.batchSize = batch; // small batches force several shifts and Sturm brackets
    RealModeSolver solver(b.K, b.M, opts);
    const double fmax = 0.5 * (hz(dense(24)) + hz(dense(25))); // 25 modes below
    const RealModeResult r = solver.belowFrequency(fmax);
    ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
    ASSERT_EQ(r.size(), 25) << "batch " << batch;
    EXPECT_EQ(r.sturmCount, 25);
    EXPECT_NEAR(r.sturmUpper, std::pow(2 * std::numbers::pi * fmax, 2), 1e-5 * r.sturmUpper);
    for (int i = 0; i < 25; ++i) EXPECT_NEAR(r.eigenvalues(i), dense(i), denseTol(dense, i)) << i;
    expectGoodModes(b, r, 0);
    if (batch == 4) {
      EXPECT_GE(r.factorizations, 5);
    }
  }
}

TEST(RealModeSolver, EveryFiniteModeOfASmallModel) {
  // A request for all of them: Lanczos holds at most rank(M) - 1 pairs per run, so the last one
  // comes from a second shift; the Sturm count checks that none is missing. Consistent mass:
  // rank n; lumped (massless rotations): rank n/2, and the dense reference is the condensed one.
  const auto c = planarBeam(12, kL, kEI, kMass, MassModel::Consistent, Support::Cantilever);
  RealModeSolver consistent(c.K, c.M);
  ASSERT_EQ(consistent.finiteModes(), c.K.rows());
  const RealModeResult rc = consistent.lowest(static_cast<int>(c.K.rows()));
  ASSERT_EQ(rc.status, SolveStatus::Success) << rc.message;
  ASSERT_EQ(rc.size(), c.K.rows());
  EXPECT_EQ(rc.sturmCount, c.K.rows());
  const Eigen::VectorXd dense = denseEigenvalues(c.K, c.M);
  for (Eigen::Index i = 0; i < rc.size(); ++i)
    EXPECT_NEAR(rc.eigenvalues(i), dense(i), denseTol(dense, static_cast<int>(i))) << i;
  expectGoodModes(c, rc, 0);
  EXPECT_THROW(consistent.lowest(static_cast<int>(c.K.rows()) + 1), EigenArgumentError);

  // 12 lumped elements, and one: rank(M) = 1, where ARPACK cannot run (nev < ncv <= rank).
  for (const int e : {12, 1}) {
    const auto l = planarBeam(e, kL, kEI, kMass, MassModel::Lumped, Support::Cantilever);
    RealModeSolver lumped(l.K, l.M);
    ASSERT_EQ(lumped.finiteModes(), e);
    const RealModeResult rl = lumped.lowest(e);
    ASSERT_EQ(rl.status, SolveStatus::Success) << rl.message;
    ASSERT_EQ(rl.size(), e);
    EXPECT_EQ(rl.sturmCount, e);
    // K_c = K_ww - K_wt K_tt^-1 K_tw on the translations (even DOFs), M_ww = diag.
    const Eigen::MatrixXd K(l.K), M(l.M);
    std::vector<Eigen::Index> w, t;
    for (Eigen::Index i = 0; i < K.rows(); ++i) (i % 2 == 0 ? w : t).push_back(i);
    const Eigen::MatrixXd Kc = K(w, w) - K(w, t) * K(t, t).ldlt().solve(K(t, w));
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Kc + Kc.transpose()),
                                                                       M(w, w));
    for (Eigen::Index i = 0; i < e; ++i)
      EXPECT_NEAR(rl.eigenvalues(i), es.eigenvalues()(i), denseTol(es.eigenvalues(), int(i)))
          << e << " elements, mode " << i;
    EXPECT_LT(orthonormalityError(l.M, rl.shapes), 1e-10);
    EXPECT_THROW(lumped.lowest(e + 1), EigenArgumentError);
  }
  // One element in closed form: the tip spring 3 EI / L^3 of a cantilever whose tip rotates
  // freely, on the lumped tip mass m L / 2.
  const auto one = planarBeam(1, kL, kEI, kMass, MassModel::Lumped, Support::Cantilever);
  const double lambda = RealModeSolver(one.K, one.M).lowest(1).eigenvalues(0);
  EXPECT_NEAR(lambda, (3 * kEI / (kL * kL * kL)) / (kMass * kL / 2), 1e-10 * lambda);
}

TEST(RealModeSolver, MassOfLowerRankThanItsDofs) {
  // One grid, springs on all six DOFs, a point mass 1 at r = (1, 0, 0) without inertia:
  // M = T^T T with T = [I, -r~] has rank 3, though five diagonal entries are non-zero. The
  // Lanczos basis must stay within rank(M); the three finite modes against the dense solution
  // of M x = mu K x (omega^2 = 1/mu).
  Eigen::Matrix<double, 3, 6> T = Eigen::Matrix<double, 3, 6>::Zero();
  T.leftCols<3>().setIdentity();
  T(1, 5) = 1.0; // -r~ for r = x: v_y = theta_z, v_z = -theta_y
  T(2, 4) = -1.0;
  const Eigen::MatrixXd Md = T.transpose() * T;
  Eigen::VectorXd k(6);
  k << 400, 500, 600, 700, 800, 900;
  const SparseMatrix K = Eigen::MatrixXd(k.asDiagonal()).sparseView(), M = Md.sparseView();
  RealModeSolver solver(K, M);
  EXPECT_EQ(solver.finiteModes(), 3);
  const RealModeResult r = solver.lowest(3);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_EQ(r.size(), 3);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Md, Eigen::MatrixXd(K));
  std::vector<double> ref;
  for (Eigen::Index i = 0; i < 6; ++i)
    if (es.eigenvalues()(i) > 1e-12) ref.push_back(1.0 / es.eigenvalues()(i));
  std::sort(ref.begin(), ref.end());
  ASSERT_EQ(ref.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.eigenvalues(i), ref[i], 1e-10 * ref[i]) << i;
  EXPECT_THROW(solver.lowest(4), EigenArgumentError);
}

TEST(RealModeSolver, BandRequest) {
  const auto b = planarBeam(30, kL, kEI, kMass, MassModel::Consistent, Support::FreeFree);
  const Eigen::VectorXd dense = denseEigenvalues(b.K, b.M);
  const double f1 = 0.5 * (hz(dense(7)) + hz(dense(8)));   // first in band: mode 8
  const double f2 = 0.5 * (hz(dense(19)) + hz(dense(20))); // last in band: mode 19
  RealModeOptions opts;
  opts.batchSize = 6;
  RealModeSolver solver(b.K, b.M, opts);
  const RealModeResult r = solver.band(f1, f2);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  ASSERT_EQ(r.size(), 12);
  EXPECT_EQ(r.sturmCount, 12);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(r.eigenvalues(i) / dense(8 + i), 1.0, 1e-9) << i;
  expectGoodModes(b, r, 0);

  // A band starting at 0 includes the rigid modes.
  const RealModeResult r0 = solver.band(0.0, f1);
  ASSERT_EQ(r0.status, SolveStatus::Success) << r0.message;
  EXPECT_EQ(r0.size(), 8);
  EXPECT_EQ(countZeroModes(r0.frequenciesHz), 2);
}

TEST(RealModeSolver, UserShiftAboveSpectrumIsLowered) {
  const auto b = planarBeam(20, kL, kEI, kMass, MassModel::Consistent, Support::Cantilever);
  const Eigen::VectorXd dense = denseEigenvalues(b.K, b.M);
  RealModeOptions opts;
  opts.shift = 0.5 * (dense(2) + dense(3)); // three eigenvalues below the "initial" shift
  RealModeSolver solver(b.K, b.M, opts);
  const RealModeResult r = solver.lowest(4);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.eigenvalues(i), dense(i), denseTol(dense, i));
}

TEST(RealModeSolver, ManyModesBelowFmaxOnALargerModel) {
  const auto b = planarBeam(400, kL, kEI, kMass, MassModel::Consistent, Support::FreeFree);
  RealModeSolver solver(b.K, b.M);
  const double fmax = beamOmega(61.0 * std::numbers::pi, kL, kEI, kMass) / (2 * std::numbers::pi);
  const RealModeResult r = solver.belowFrequency(fmax); // 2 rigid + 60 elastic
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  EXPECT_EQ(r.size(), 62);
  EXPECT_EQ(r.sturmCount, 62);
  EXPECT_EQ(countZeroModes(r.frequenciesHz), 2);
  expectGoodModes(b, r, 2);
}
