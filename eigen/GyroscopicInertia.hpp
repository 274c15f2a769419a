// Sturm count of a gyroscopic system M q̈ + G q̇ + K q = 0 (eigen/README.md, "Gyroscopic
// modes"): the number of negative eigenvalues of the Hermitian H(ω) = K − ω²M + iωG, which for
// K positive definite equals the number of gyroscopic frequencies in (0, ω).
//
// H = A + iB (A symmetric, B skew) has the eigenvalues of the real symmetric 2n matrix
// [A −B; B A], each twice. It is stored interleaved (Re x_0, Im x_0, Re x_1, …): the pattern of
// K ∪ M ∪ G with 2×2 blocks, analysed once and refactorised per ω by the multifrontal LDLᵀ of
// detail::MumpsLdlt; negatives / 2 is the count. The elimination order is CHOLMOD's
// fill-reducing order of the n × n block pattern expanded ⊗2 (each 2×2 block stays in one front:
// the fill of the n-size LLᵀ times four), or MUMPS's own with reuseOrdering = false.
#pragma once

#include "eigen/ShiftInvertOperator.hpp"

#include <Eigen/SparseCore>

#include <cstdint>
#include <memory>
#include <vector>

namespace flexdyn::eig {

namespace detail {
class MumpsLdlt;
}

/// Negative eigenvalues of H(ω) = K − ω²M + iωG by LDLᵀ of the real 2n form (pattern analysed
/// once per object).
class GyroscopicInertia {
public:
  /// K symmetric, G skew, M symmetric, all n × n with both triangles stored (not checked here:
  /// GyroscopicModeSolver checks). Throws EigenArgumentError on size mismatch.
  GyroscopicInertia(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& G,
                    const Eigen::SparseMatrix<double>& M, ShiftInvertOptions options = {});
  ~GyroscopicInertia();
  GyroscopicInertia(const GyroscopicInertia&) = delete;
  GyroscopicInertia& operator=(const GyroscopicInertia&) = delete;

  /// Count, or -1 with `status()` set if the factorisation failed / ω is (numerically) a
  /// frequency after the perturbations ω ← ω(1 + k·δ), k = 1 … maxShiftPerturbations.
  Eigen::Index negativeCount(double omega);

  FactorStatus status() const { return status_; }
  double omegaUsed() const { return omegaUsed_; } ///< ω of the last count (after perturbation)
  int perturbations() const { return perturbations_; }
  int factorizations() const { return factorizations_; }
  /// Ordering and MUMPS analysis (done at the first count), seconds.
  double analyseSeconds() const;
  /// Entries of the LDLᵀ factors of the last count (MUMPS INFOG(29)); 0 before.
  double factorEntries() const;
  Eigen::Index rows() const { return n_; } ///< n (the real form has 2n rows)

private:
  Eigen::Index n_ = 0;
  ShiftInvertOptions options_;
  std::vector<std::int64_t> colPtr_, rowIdx_; // upper triangle of the 2n form, CSC
  std::vector<double> kPart_, mPart_, gPart_; // value = k − ω² m + ω g per entry
  std::vector<double> values_;
  std::unique_ptr<detail::MumpsLdlt> ldlt_;
  FactorStatus status_ = FactorStatus::NotFactorized;
  double omegaUsed_ = 0.0;
  double spectralScale_ = 1.0;
  double orderSeconds_ = 0.0;
  double blockFactorEntries_ = 0.0; // nnz(L) of the n-size block pattern (CHOLMOD's count)
  int perturbations_ = 0;
  int factorizations_ = 0;
};

} // namespace flexdyn::eig
