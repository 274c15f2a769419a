// Block Krylov–Schur (thick-restart block Lanczos with full reorthogonalisation) for the
// shift-invert operator OP = (K − σM)⁻¹ M, self-adjoint in the M inner product.
//
// The basis grows b vectors at a time: one block solve with the factor of K − σM serves b
// vectors (BLAS-3 on the factor, which is bound by memory bandwidth). With the basis V
// (VᵀMV = I) and the residual block Q (QᵀMV = 0, QᵀMQ = I):
//     OP V = V H + Q C,     H = VᵀM OP V symmetric,
// the Ritz pairs (θ, V s) of H have residual ‖OP V s − θ V s‖_M = ‖C s‖₂. A restart keeps the
// wanted Ritz vectors (H becomes diagonal, C ← C S): Stewart's Krylov–Schur, in blocks.
//
// A repeated eigenvalue of multiplicity ≤ b is found whole from one start block; a residual
// block that loses rank (an invariant subspace, or a multiplicity above b) is refilled with
// random directions, so higher multiplicities are found too. The caller checks the Sturm count.
#pragma once

#include "eigen/ShiftInvertOperator.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <csignal>
#include <cstdint>

namespace flexdyn::eig::detail {

/// Which eigenvalues λ of K φ = λ M φ a run converges, relative to the shift σ.
enum class WantedSide {
  Above,   ///< the nev nearest above σ (largest ν = 1/(λ − σ))
  Below,   ///< the nev nearest below σ (most negative ν)
  Nearest, ///< the nev nearest on either side (largest |ν|)
};

const char* toString(WantedSide side);

struct BlockKrylovOptions {
  int nev = 10;
  WantedSide side = WantedSide::Nearest;
  int blockSize = 16;
  int maxBasis = 0;         ///< basis columns before a restart; 0: max(2 nev, nev + 4b)
  double tolerance = 1e-14; ///< ‖OP y − θ y‖_M ≤ tol·|θ|
  int maxRestarts = 200;
  std::uint64_t seed = 1; ///< random start block (deterministic)
  /// Nonzero (a signal's number) ends the run at its next restart, with what has converged.
  const volatile std::sig_atomic_t* interrupt = nullptr;
};

struct BlockKrylovRun {
  Eigen::VectorXd eigenvalues; ///< λ = σ + 1/θ of the converged wanted pairs, wanted order
  Eigen::MatrixXd vectors;     ///< n × converged, M-orthonormal, M-orthogonal to `locked`
  int converged = 0;
  bool complete = false; ///< all nev wanted pairs converged
  int restarts = 0;
  int operatorApplications = 0; ///< vectors solved with K − σM
  int blockSolves = 0;
  int basisColumns = 0; ///< largest basis held (memory: n × (basisColumns + b))
};

/// Runs at op.shift(). `locked` (n × l, M-orthonormal, may be empty) are eigenvectors found
/// before: the basis is kept M-orthogonal to them, so they are not found again. The basis is
/// at most the space left: rank(M) − l (pass it as `dimension`).
BlockKrylovRun runBlockKrylovSchur(const ShiftInvertOperator& op,
                                   const Eigen::SparseMatrix<double>& M,
                                   const BlockKrylovOptions& options, const Eigen::MatrixXd& locked,
                                   Eigen::Index dimension);

} // namespace flexdyn::eig::detail
