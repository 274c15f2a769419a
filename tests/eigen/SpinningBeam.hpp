// Independent test generator (not fem/): gyroscopic matrices of a spinning structure.
//  * spinning(b, Ω): from a 6-DOF-per-node beam (BeamMatrices.hpp spaceBeam), spin vector Ω
//    about an axis through the clamped root. With Mt the translational part of M and
//    Ω̂ = I ⊗ Ω̃ on the translations: G = Mt Ω̂ + Ω̂ Mt (= 2 S ⊗ Ω̃ for lumped S), skew;
//    K' = K + Ω̂ Mt Ω̂ (= K − diag(m) ⊗ (Ω²I − ΩΩᵀ) for lumped mass: spin softening).
//  * twoMassModel: eq. 40 of the report, a mass M1 at radius r1, radial spring AE/r1,
//    transverse 12EI/r1³, spin ω.
//  * blockDiagonal: two uncoupled copies (every frequency exactly twice).
#pragma once

#include "BeamMatrices.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <vector>

namespace flexdyn::eig::test {

struct GyroMatrices {
  SparseMatrix K, G, M;
};

inline Eigen::Matrix3d skew3(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

/// Spinning 6-DOF-per-node beam (node DOFs u, v, w, θx, θy, θz; translations 0..2).
inline GyroMatrices spinning(const BeamMatrices& b, const Eigen::Vector3d& spin) {
  const Eigen::Index n = b.M.rows();
  Eigen::MatrixXd Mt = Eigen::MatrixXd::Zero(n, n), W = Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd Md(b.M);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (i % 6 < 3 && j % 6 < 3) Mt(i, j) = Md(i, j);
  for (Eigen::Index a = 0; a + 2 < n; a += 6) W.block<3, 3>(a, a) = skew3(spin);
  const Eigen::MatrixXd G = Mt * W + W * Mt, Kp = Eigen::MatrixXd(b.K) + W * Mt * W;
  return {Kp.sparseView(1e-300, 1), G.sparseView(1e-300, 1), b.M};
}

/// Eq. 40: M = M1 I₂, G = [0 −2M1ω; 2M1ω 0], K = diag(AE/r1 − M1ω², 12EI/r1³ − M1ω²).
inline GyroMatrices twoMassModel(double M1, double r1, double AE, double EI, double w) {
  Eigen::Matrix2d K, G, M;
  K << AE / r1 - M1 * w * w, 0, 0, 12 * EI / (r1 * r1 * r1) - M1 * w * w;
  G << 0, -2 * M1 * w, 2 * M1 * w, 0;
  M = M1 * Eigen::Matrix2d::Identity();
  return {K.sparseView(), G.sparseView(), M.sparseView()};
}

inline SparseMatrix blockDiag(const SparseMatrix& A, const SparseMatrix& B) {
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it)
      t.emplace_back(it.row(), it.col(), it.value());
  for (int k = 0; k < B.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(B, k); it; ++it)
      t.emplace_back(A.rows() + it.row(), A.cols() + it.col(), it.value());
  SparseMatrix S(A.rows() + B.rows(), A.cols() + B.cols());
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

inline GyroMatrices blockDiagonal(const GyroMatrices& a, const GyroMatrices& b) {
  return {blockDiag(a.K, b.K), blockDiag(a.G, b.G), blockDiag(a.M, b.M)};
}

} // namespace flexdyn::eig::test
