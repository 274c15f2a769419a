// Gyroscopic (complex) modes: closed form of eq. 40, sparse against dense on spinning beams,
// the Sturm count of H(ω) = K − ω²M + iωG on repeated and close frequencies, the state-form
// normalisation (eq. 17–20), the real Z coordinates (eq. 21–24), indefinite K, bad arguments.
#include "eigen/GyroscopicModeSolver.hpp"
#include "eigen/EigenError.hpp"

#include "BeamMatrices.hpp"
#include "SpinningBeam.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace flexdyn::eig;
using namespace flexdyn::eig::test;
using C = std::complex<double>;
using Index = Eigen::Index;

namespace {

// Eq. 40 parameters (report): M1 = 2, r1 = 1.5, AE = 3000, EI = 40.
constexpr double kM1 = 2.0, kR1 = 1.5, kAE = 3000.0, kEI = 40.0;

/// |s| of the closed form (M1 s² + k1)(M1 s² + k2) + 4M1²ω²s² = 0, a quadratic in λ = s².
std::vector<C> closedForm(double w) {
  const double k1 = kAE / kR1 - kM1 * w * w, k2 = 12 * kEI / std::pow(kR1, 3) - kM1 * w * w;
  const double a = kM1 * kM1, b = kM1 * (k1 + k2) + 4 * kM1 * kM1 * w * w, c = k1 * k2;
  const C d = std::sqrt(C(b * b - 4 * a * c));
  std::vector<C> s{std::sqrt((-b + d) / (2 * a)), std::sqrt((-b - d) / (2 * a))};
  for (C& x : s) // the root with Im s > 0 (Re s > 0 when real): one per pair
    if (x.imag() < 0.0 || (x.imag() == 0.0 && x.real() < 0.0)) x = -x;
  return s;
}

BeamMatrices skewBeam(MassModel model, int elements = 10) {
  return spaceBeam(elements, 10.0, 2.0e6, 1.0e4, 5.0e3, 2.0, 0.05, model, Support::Cantilever,
                   Eigen::Vector3d(1.0, 2.0, 3.0));
}

const Eigen::Vector3d kBeamAxis = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();

/// Φ*ᵀDΦ and Φ*ᵀEΦ of eq. 17, D = [0 −M; M G], E = [M 0; 0 K], φ_k = [s_k x_k; x_k].
void stateForms(const GyroMatrices& g, const GyroscopicModeResult& r, Eigen::MatrixXcd& PD,
                Eigen::MatrixXcd& PE) {
  const Index n = g.K.rows(), k = r.size();
  Eigen::MatrixXcd P(2 * n, k), DP(2 * n, k), EP(2 * n, k);
  for (Index j = 0; j < k; ++j) {
    const Eigen::VectorXcd x = r.shapes.col(j);
    P.col(j) << r.eigenvalues(j) * x, x;
    DP.col(j) << -(g.M * x), g.M * (r.eigenvalues(j) * x) + g.G * x;
    EP.col(j) << g.M * (r.eigenvalues(j) * x), g.K * x;
  }
  PD = P.adjoint() * DP;
  PE = P.adjoint() * EP;
}

Eigen::VectorXcd leftResidual(const GyroMatrices& g, const GyroscopicModeResult& r, Index j) {
  const C s = r.eigenvalues(j);
  const Eigen::VectorXcd y = r.leftShapes.col(j);
  // (yᵀQ(s))ᵀ = Q(s)ᵀ y = (s²M − sG + K) y
  return (s * s) * (g.M * y) - s * (g.G * y) + g.K * y;
}

} // namespace

TEST(GyroscopicModes, TwoMassClosedFormEq40) {
  for (double w : {0.0, 1.0, 3.0, 6.0}) {
    const GyroMatrices g = twoMassModel(kM1, kR1, kAE, kEI, w);
    auto ref = closedForm(w);
    std::sort(ref.begin(), ref.end(), [](C a, C b) { return a.imag() < b.imag(); });
    const GyroscopicModeResult d =
        denseGyroscopicModes(Eigen::MatrixXd(g.K), Eigen::MatrixXd(g.G), Eigen::MatrixXd(g.M));
    GyroscopicModeSolver solver(g.K, g.G, g.M);
    const GyroscopicModeResult s = solver.solve(ModeRequest::lowest(2));
    ASSERT_EQ(s.status, SolveStatus::Success) << s.message;
    ASSERT_EQ(d.size(), 2);
    ASSERT_EQ(s.size(), 2) << s.message;
    for (Index j = 0; j < 2; ++j) {
      EXPECT_LT(std::abs(d.eigenvalues(j) - ref[j]) / std::abs(ref[j]), 1e-10) << w;
      EXPECT_LT(std::abs(s.eigenvalues(j) - ref[j]) / std::abs(ref[j]), 1e-10) << w;
      EXPECT_LT(s.backwardErrors(j), 1e-14);
      EXPECT_EQ(s.signature(j), 1);
    }
    EXPECT_EQ(s.sturmCount, 2);
  }
}

TEST(GyroscopicModes, SparseAgainstDenseSpinningBeam) {
  for (MassModel model : {MassModel::Lumped, MassModel::Consistent})
    for (double rate : {0.0, 0.3, 1.0, 2.0}) { // rad/s; ω₁ ≈ 2.5 rad/s at rest
      const GyroMatrices g = spinning(skewBeam(model), rate * Eigen::Vector3d(0.0, 0.0, 1.0));
      const GyroscopicModeResult d =
          denseGyroscopicModes(Eigen::MatrixXd(g.K), Eigen::MatrixXd(g.G), Eigen::MatrixXd(g.M));
      GyroscopicModeSolver solver(g.K, g.G, g.M);
      const GyroscopicModeResult s = solver.solve(ModeRequest::lowest(12));
      ASSERT_EQ(s.status, SolveStatus::Success) << s.message;
      ASSERT_GE(s.size(), 12);
      EXPECT_EQ(s.sturmCount, s.size());
      for (Index j = 0; j < s.size(); ++j) {
        EXPECT_LT(std::abs(s.eigenvalues(j) - d.eigenvalues(j)) / std::abs(d.eigenvalues(j)), 1e-8)
            << j << " rate " << rate;
        EXPECT_LE(std::abs(s.eigenvalues(j).real()), 1e-10 * std::abs(s.eigenvalues(j)));
        // Measured 3e-17 (lowest pair) to 9e-12 (top of the requested set, and the exactly
        // repeated Ω = 0 pairs, which skip the Rayleigh–Ritz step).
        EXPECT_LT(s.backwardErrors(j), 2e-11) << j;
        EXPECT_LT(leftResidual(g, s, j).norm() / s.leftShapes.col(j).norm(),
                  1e-10 * (g.K.norm() + std::norm(s.eigenvalues(j)) * g.M.norm()));
        // Shapes up to phase: |φ_dᴴ D φ_s| = 1 for a simple frequency.
        const bool simple = (j == 0 || d.omega(j) - d.omega(j - 1) > 1e-6 * d.omega(j)) &&
                            (j + 1 == d.size() || d.omega(j + 1) - d.omega(j) > 1e-6 * d.omega(j));
        if (!simple) continue;
        const double w = s.omega(j);
        const C h = d.shapes.col(j).dot(2 * w * (g.M * s.shapes.col(j)) -
                                        C(0, 1) * (g.G * s.shapes.col(j)));
        EXPECT_NEAR(std::abs(h), 1.0, 1e-7) << j;
      }
    }
}

TEST(GyroscopicModes, NormalisationAndOrthogonalityEq17) {
  const GyroMatrices g = spinning(skewBeam(MassModel::Consistent), Eigen::Vector3d(0.4, -0.2, 1.1));
  GyroscopicModeSolver solver(g.K, g.G, g.M);
  const GyroscopicModeResult r = solver.solve(ModeRequest::lowest(15));
  ASSERT_TRUE(r.ok()) << r.message;
  Eigen::MatrixXcd PD, PE;
  stateForms(g, r, PD, PE);
  const Eigen::MatrixXcd iI = C(0, 1) * Eigen::MatrixXcd::Identity(r.size(), r.size());
  const Eigen::MatrixXcd W = r.omega.cast<C>().asDiagonal();
  EXPECT_LT((PD - iI).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((PE - W).cwiseAbs().maxCoeff() / r.omega.maxCoeff(), 1e-10);
  for (Index j = 0; j < r.size(); ++j) {
    Index imax = 0;
    r.shapes.col(j).cwiseAbs().maxCoeff(&imax);
    EXPECT_EQ(r.shapes(imax, j).imag(), 0.0);
    EXPECT_GT(r.shapes(imax, j).real(), 0.0);
  }
}

TEST(GyroscopicModes, SturmCountOnRepeatedAndCloseFrequencies) {
  const auto lumped = skewBeam(MassModel::Lumped);
  struct Case {
    const char* name;
    GyroMatrices g;
  };
  const GyroMatrices twin = spinning(lumped, Eigen::Vector3d(0.0, 0.0, 0.8));
  const std::vector<Case> cases{
      {"two identical spinning beams", blockDiagonal(twin, twin)},
      {"two identical eq. 40 systems",
       blockDiagonal(twoMassModel(kM1, kR1, kAE, kEI, 3.0), twoMassModel(kM1, kR1, kAE, kEI, 3.0))},
      {"square section about its own axis (close whirl pairs)", spinning(lumped, 0.05 * kBeamAxis)},
      {"square section at rest (exact pairs)", spinning(lumped, Eigen::Vector3d::Zero())},
  };
  for (const Case& c : cases) {
    const Index n = c.g.K.rows();
    const GyroscopicModeResult d = denseGyroscopicModes(
        Eigen::MatrixXd(c.g.K), Eigen::MatrixXd(c.g.G), Eigen::MatrixXd(c.g.M));
    GyroscopicModeSolver solver(c.g.K, c.g.G, c.g.M);
    const int want = static_cast<int>(std::min<Index>(14, d.size()));
    const GyroscopicModeResult s = solver.solve(ModeRequest::lowest(want));
    ASSERT_EQ(s.status, SolveStatus::Success) << c.name << ": " << s.message;
    ASSERT_GE(s.size(), want) << c.name;
    EXPECT_EQ(s.sturmCount, s.size()) << c.name;
    for (Index j = 0; j < s.size(); ++j)
      EXPECT_LT(std::abs(s.omega(j) - d.omega(j)) / d.omega(j), 1e-8) << c.name << " " << j;
    GyroscopicInertia inertia(c.g.K, c.g.G, c.g.M);
    auto below = [&](double w) { return (s.omega.array() < w).count(); };
    const double top = s.omega(s.size() - 1);
    for (Index j = 0; j < s.size(); ++j) {
      const double w = s.omega(j);
      for (double f : {1 - 1e-7, 1 + 1e-7}) {
        if (w * f >= top) continue;
        EXPECT_EQ(inertia.negativeCount(w * f), below(w * f)) << c.name << " at " << w * f;
      }
      if (j + 1 < s.size() && s.omega(j + 1) - w > 1e-6 * w) {
        const double mid = 0.5 * (w + s.omega(j + 1));
        EXPECT_EQ(inertia.negativeCount(mid), below(mid)) << c.name << " mid " << mid;
      }
    }
    EXPECT_EQ(inertia.negativeCount(0.5 * s.omega(0)), 0);
    (void)n;
  }
}

TEST(GyroscopicModes, BelowFrequencyMatchesCount) {
  const GyroMatrices g = spinning(skewBeam(MassModel::Lumped), Eigen::Vector3d(0.2, 0.3, 1.0));
  const GyroscopicModeResult d =
      denseGyroscopicModes(Eigen::MatrixXd(g.K), Eigen::MatrixXd(g.G), Eigen::MatrixXd(g.M));
  GyroscopicModeSolver solver(g.K, g.G, g.M);
  const double fmax = 0.5 * (d.frequenciesHz(9) + d.frequenciesHz(10));
  const GyroscopicModeResult s = solver.solve(ModeRequest::belowFrequency(fmax));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.size(), 10);
  EXPECT_EQ(s.sturmCount, 10);
  const GyroscopicModeResult b = solver.solve(ModeRequest::band(d.frequenciesHz(3) * 1.0001, fmax));
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_EQ(b.size(), 6);
}

TEST(GyroscopicModes, ZCoordinatesEq21To24) {
  // Static limit: Ż = 0 gives Z1 = aᵀL/ω, Z2 = bᵀL/ω, q = Σ 2(a Z1 + b Z2) = K⁻¹L (all pairs).
  const GyroMatrices g =
      spinning(skewBeam(MassModel::Consistent, 6), Eigen::Vector3d(0.3, 0.1, 1.2));
  const Eigen::MatrixXd K(g.K), G(g.G), M(g.M);
  const GyroscopicModeResult d = denseGyroscopicModes(K, G, M);
  const Index n = K.rows();
  ASSERT_EQ(d.size(), n);
  Eigen::VectorXd L = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  for (Index k = 0; k < n; ++k) {
    const Eigen::VectorXd a = d.shapes.col(k).real(), b = d.shapes.col(k).imag();
    const double w = d.omega(k);
    q += 2.0 * (a * (a.dot(L) / w) + b * (b.dot(L) / w));
  }
  const Eigen::VectorXd qs = K.ldlt().solve(L);
  EXPECT_LT((q - qs).norm() / qs.norm(), 1e-10);

  // Step response of eq. 40 (ω = 3): Z from rest, Z1 = Ze1(1 − cos ωt) − Ze2 sin ωt, … against
  // an RK4 integration of M q̈ + G q̇ + K q = L.
  const GyroMatrices t = twoMassModel(kM1, kR1, kAE, kEI, 3.0);
  const Eigen::MatrixXd Kt(t.K), Gt(t.G), Mt(t.M);
  const GyroscopicModeResult r = denseGyroscopicModes(Kt, Gt, Mt);
  const Eigen::Vector2d Lt(1.0, -0.5);
  const double T = 1.3;
  Eigen::Vector2d qz = Eigen::Vector2d::Zero();
  for (Index k = 0; k < 2; ++k) {
    const Eigen::Vector2d a = r.shapes.col(k).real(), b = r.shapes.col(k).imag();
    const double w = r.omega(k);
    // Ż1 = ωZ2 − bᵀL, Ż2 = −ωZ1 + aᵀL: equilibrium Ze = (aᵀL, bᵀL)/ω, Z(0) = 0.
    const double e1 = a.dot(Lt) / w, e2 = b.dot(Lt) / w;
    const double z1 = e1 - (e1 * std::cos(w * T) + e2 * std::sin(w * T));
    const double z2 = e2 - (e2 * std::cos(w * T) - e1 * std::sin(w * T));
    qz += 2.0 * (a * z1 + b * z2);
  }
  Eigen::Vector4d y = Eigen::Vector4d::Zero();
  const Eigen::Matrix2d Mi = Mt.inverse();
  auto rhs = [&](const Eigen::Vector4d& u) {
    Eigen::Vector4d du;
    du.head<2>() = u.tail<2>();
    du.tail<2>() = Mi * (Lt - Gt * u.tail<2>() - Kt * u.head<2>());
    return du;
  };
  const int steps = 200000;
  const double h = T / steps;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector4d k1 = rhs(y), k2 = rhs(y + 0.5 * h * k1), k3 = rhs(y + 0.5 * h * k2),
                          k4 = rhs(y + h * k3);
    y += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((qz - y.head<2>()).norm() / y.head<2>().norm(), 1e-9);
}

TEST(GyroscopicModes, IndefiniteStiffness) {
  // ω = 10: 12EI/r1³ = 142.2 < M1ω² = 200 < AE/r1: K has one negative, one divergence.
  {
    const GyroMatrices g = twoMassModel(kM1, kR1, kAE, kEI, 10.0);
    GyroscopicModeSolver solver(g.K, g.G, g.M);
    const GyroscopicModeResult s = solver.solve(ModeRequest::lowest(2));
    EXPECT_EQ(s.status, SolveStatus::IndefiniteStiffness);
    EXPECT_EQ(s.stiffnessNegatives, 1);
    EXPECT_NE(s.message.find("indefinite with 1 negative"), std::string::npos) << s.message;
    EXPECT_GE(s.unstableCount, 1) << s.message;
    auto ref = closedForm(10.0);
    bool real = false;
    for (Index j = 0; j < s.size(); ++j)
      if (s.signature(j) == 0) {
        real = true;
        const C sr = std::abs(ref[0].imag()) < std::abs(ref[1].imag()) ? ref[0] : ref[1];
        EXPECT_LT(std::abs(s.eigenvalues(j) - sr) / std::abs(sr), 1e-10) << s.eigenvalues(j);
        EXPECT_LT(leftResidual(g, s, j).norm() / s.leftShapes.col(j).norm(), 1e-10 * g.K.norm());
      }
    EXPECT_TRUE(real);
    const GyroscopicModeResult d =
        denseGyroscopicModes(Eigen::MatrixXd(g.K), Eigen::MatrixXd(g.G), Eigen::MatrixXd(g.M));
    EXPECT_EQ(d.status, SolveStatus::IndefiniteStiffness);
    EXPECT_GE(d.unstableCount, 1);
  }
  // ω = 40: both springs negative (K negative definite) but gyroscopically stable.
  {
    const GyroMatrices g = twoMassModel(kM1, kR1, kAE, kEI, 40.0);
    GyroscopicModeSolver solver(g.K, g.G, g.M);
    const GyroscopicModeResult s = solver.solve(ModeRequest::lowest(2));
    EXPECT_EQ(s.status, SolveStatus::IndefiniteStiffness);
    EXPECT_EQ(s.stiffnessNegatives, 2);
    ASSERT_EQ(s.size(), 2) << s.message;
    EXPECT_EQ(s.unstableCount, 0);
    EXPECT_EQ(s.negativeSignatureCount, 1) << s.message;
    auto ref = closedForm(40.0);
    std::sort(ref.begin(), ref.end(), [](C a, C b) { return a.imag() < b.imag(); });
    for (Index j = 0; j < 2; ++j)
      EXPECT_LT(std::abs(s.eigenvalues(j) - ref[j]) / std::abs(ref[j]), 1e-10);
    Eigen::MatrixXcd PD, PE;
    stateForms(g, s, PD, PE);
    for (Index j = 0; j < 2; ++j)
      EXPECT_NEAR(std::abs(PD(j, j) - C(0, s.signature(j))), 0.0, 1e-10);
  }
}

TEST(GyroscopicModes, BadArguments) {
  const GyroMatrices g = twoMassModel(kM1, kR1, kAE, kEI, 3.0);
  const SparseMatrix big = blockDiag(g.K, g.K);
  EXPECT_THROW(GyroscopicModeSolver(big, g.G, g.M), EigenArgumentError);
  EXPECT_THROW(GyroscopicModeSolver(g.K, big, g.M), EigenArgumentError);
  SparseMatrix asym = g.K;
  asym.coeffRef(0, 1) = 5.0;
  EXPECT_THROW(GyroscopicModeSolver(asym, g.G, g.M), EigenArgumentError);
  SparseMatrix sym = g.G;
  sym.coeffRef(1, 0) = sym.coeff(0, 1);
  EXPECT_THROW(GyroscopicModeSolver(g.K, sym, g.M), EigenArgumentError);
  GyroscopicModeSolver ok(g.K, g.G, g.M);
  EXPECT_THROW(ok.solve(ModeRequest::lowest(0)), EigenArgumentError);
}
