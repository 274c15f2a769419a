#include "mpi/detail/ModeFinishing.hpp"

#include <algorithm>
#include <cmath>

namespace flexdyn::mpi::detail {

namespace {

using Index = Eigen::Index;
using SparseMatrix = Eigen::SparseMatrix<double>;

/// Columns [i, j) of `pairs` M-orthonormalised, then rotated to the Ritz vectors of K in them.
void orthonormalizeCluster(const SparseMatrix& K, const SparseMatrix& M,
                           std::vector<Eigenpair>& pairs, std::size_t i, std::size_t j) {
  const Index n = pairs[i].phi.size(), m = static_cast<Index>(j - i);
  Eigen::MatrixXd Phi(n, m), MPhi(n, m);
  for (Index c = 0; c < m; ++c) Phi.col(c) = pairs[i + static_cast<std::size_t>(c)].phi;
  for (int pass = 0; pass < 2; ++pass) // modified Gram–Schmidt in ⟨x, y⟩ = xᵀMy
    for (Index c = 0; c < m; ++c) {
      for (Index q = 0; q < c; ++q) Phi.col(c) -= MPhi.col(q).dot(Phi.col(c)) * Phi.col(q);
      MPhi.col(c) = M * Phi.col(c);
      const double norm = std::sqrt(Phi.col(c).dot(MPhi.col(c)));
      Phi.col(c) /= norm;
      MPhi.col(c) /= norm;
    }
  // Rayleigh–Ritz in the cluster: (ΦᵀKΦ) q = θ q, ΦᵀMΦ = I.
  Eigen::MatrixXd Kc = Phi.transpose() * (K * Phi);
  Kc = 0.5 * (Kc + Kc.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Kc);
  const Eigen::MatrixXd rotated = Phi * es.eigenvectors();
  for (Index c = 0; c < m; ++c) {
    pairs[i + static_cast<std::size_t>(c)].phi = rotated.col(c);
    pairs[i + static_cast<std::size_t>(c)].lambda = es.eigenvalues()(c);
  }
}

} // namespace

void finishModes(const SparseMatrix& K, const SparseMatrix& M, const FinishingScales& scales,
                 std::vector<Eigenpair> pairs, eig::RealModeResult& res) {
  for (Eigenpair& p : pairs) { // M-normalise; the Rayleigh quotient is accurate to O(‖δφ‖²)
    p.phi /= std::sqrt(p.phi.dot(M * p.phi));
    p.lambda = p.phi.dot(K * p.phi);
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Eigenpair& a, const Eigenpair& b) { return a.lambda < b.lambda; });
  const double floor = scales.clusterTolerance * scales.lambdaRef;
  for (std::size_t i = 0; i < pairs.size();) {
    std::size_t j = i + 1;
    while (j < pairs.size() && pairs[j].lambda - pairs[j - 1].lambda <=
                                   scales.clusterTolerance * std::abs(pairs[j].lambda) + floor)
      ++j;
    if (j - i > 1) orthonormalizeCluster(K, M, pairs, i, j);
    i = j;
  }
  const Index k = static_cast<Index>(pairs.size()), n = K.rows();
  res.eigenvalues.resize(k);
  res.frequenciesHz.resize(k);
  res.shapes.resize(n, k);
  res.backwardErrors.resize(k);
  for (Index c = 0; c < k; ++c) {
    Eigenpair& p = pairs[static_cast<std::size_t>(c)];
    Index imax = 0;
    p.phi.cwiseAbs().maxCoeff(&imax);
    if (p.phi(imax) < 0.0) p.phi = -p.phi; // sign: largest component positive
    res.eigenvalues(c) = p.lambda;
    res.frequenciesHz(c) = eig::frequencyHz(p.lambda);
    const double r = (K * p.phi - p.lambda * (M * p.phi)).norm(); // 0 / 0 if K = 0, λ = 0
    res.backwardErrors(c) =
        r > 0 ? r / ((scales.normK + std::abs(p.lambda) * scales.normM) * p.phi.norm()) : 0.0;
    res.shapes.col(c) = std::move(p.phi);
  }
}

} // namespace flexdyn::mpi::detail
