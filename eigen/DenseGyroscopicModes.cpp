// Dense reference for gyroscopic modes: exact condensation of null(M), then the standard
// companion eigenproblem of the reduced 2r state form (eq. 17) by Eigen's real EigenSolver.
#include "eigen/EigenError.hpp"
#include "eigen/GyroscopicModeSolver.hpp"

#include <chrono>
#include <sstream>

namespace flexdyn::eig {

GyroscopicModeResult denseGyroscopicModes(const Eigen::MatrixXd& K, const Eigen::MatrixXd& G,
                                          const Eigen::MatrixXd& M) {
  using Index = Eigen::Index;
  using C = std::complex<double>;
  const auto t0 = std::chrono::steady_clock::now();
  const Index n = K.rows();
  if (n == 0 || K.cols() != n || G.rows() != n || G.cols() != n || M.rows() != n || M.cols() != n)
    throw EigenArgumentError("denseGyroscopicModes: K, G, M must be square, non-empty, same size");
  GyroscopicModeResult res;
  // M = U diag(μ) Uᵀ: range R (μ > 1e-12 max μ) and null N.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> me(0.5 * (M + M.transpose()));
  const double top = me.eigenvalues().cwiseAbs().maxCoeff();
  const Index nullDim = (me.eigenvalues().array() <= 1e-12 * top).count(); // ascending
  const Index r = n - nullDim;
  if (r == 0) throw EigenArgumentError("denseGyroscopicModes: M is zero");
  const Eigen::MatrixXd N = me.eigenvectors().leftCols(nullDim);
  const Eigen::MatrixXd R = me.eigenvectors().rightCols(r);
  Eigen::MatrixXd T(n, r);
  if (nullDim > 0) {
    if ((N.transpose() * G).norm() > 1e-12 * std::max(G.norm(), 1e-300) && G.norm() > 0.0)
      throw EigenArgumentError("denseGyroscopicModes: G couples massless DOFs (Nᵀ G ≠ 0)");
    const Eigen::FullPivLU<Eigen::MatrixXd> knn(N.transpose() * K * N);
    if (!knn.isInvertible())
      throw EigenArgumentError("denseGyroscopicModes: K is singular on the massless DOFs");
    T = R - N * knn.solve(N.transpose() * K * R); // x₂ = −(NᵀKN)⁻¹NᵀKR x₁
  } else {
    T = Eigen::MatrixXd::Identity(n, n);
  }
  const Eigen::MatrixXd Mr = T.transpose() * M * T, Gr = T.transpose() * G * T,
                        Kr = T.transpose() * K * T;
  const Eigen::LLT<Eigen::MatrixXd> mr(Mr);
  // Balanced standard form: [x; s x/c]' = [[0, c I], [−Mr⁻¹Kr/c, −Mr⁻¹Gr]] [x; s x/c],
  // c = ‖Mr⁻¹Kr‖₁^½ (keeps ‖A‖ at the ω scale instead of ω²).
  const Eigen::MatrixXd MK = mr.solve(Kr);
  double scale = std::sqrt(MK.cwiseAbs().colwise().sum().maxCoeff());
  if (!(scale > 0.0)) scale = 1.0;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * r, 2 * r);
  A.topRightCorner(r, r) = scale * Eigen::MatrixXd::Identity(r, r);
  A.bottomLeftCorner(r, r) = -MK / scale;
  A.bottomRightCorner(r, r) = -mr.solve(Gr);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXcd lam = es.eigenvalues();
  const Eigen::MatrixXcd V = es.eigenvectors();
  std::vector<GyroscopicCandidate> cands;
  for (Index j = 0; j < 2 * r; ++j) {
    GyroscopicCandidate c{lam(j), T.cast<C>() * V.col(j).head(r), {}};
    Index p = 0; // partner: the eigenvalue nearest −s (left vector, eq. 17)
    (lam.array() + lam(j)).abs().minCoeff(&p);
    c.partner = T.cast<C>() * V.col(p).head(r);
    cands.push_back(std::move(c));
  }
  const Eigen::SparseMatrix<double> Ks = K.sparseView(), Gs = G.sparseView(), Ms = M.sparseView();
  finishGyroscopicModes(Ks, Gs, Ms, std::move(cands), res);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ke(K, Eigen::EigenvaluesOnly);
  res.stiffnessNegatives = (ke.eigenvalues().array() < 0.0).count();
  std::ostringstream msg;
  msg << res.size() << " gyroscopic pairs (dense, " << nullDim << " massless directions condensed)";
  if (res.stiffnessNegatives > 0) {
    res.status = SolveStatus::IndefiniteStiffness;
    msg << "; K is indefinite with " << res.stiffnessNegatives << " negative eigenvalues, "
        << res.unstableCount << " divergence/flutter eigenvalues, " << res.negativeSignatureCount
        << " negative-signature pairs";
  }
  res.message = msg.str();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

} // namespace flexdyn::eig
