// One implicitly restarted Lanczos run (ARPACK dsaupd/dseupd) in shift-invert mode 3 about the
// shift of a factorised ShiftInvertOperator.
#pragma once

#include "eigen/ShiftInvertOperator.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace flexdyn::eig::detail {

struct LanczosRun {
  Eigen::VectorXd eigenvalues; ///< λ = σ + 1/ν of the converged Ritz pairs
  Eigen::MatrixXd vectors;     ///< n × converged, M-orthonormal Ritz vectors (dseupd)
  int converged = 0;
  int iterations = 0;           ///< implicit restarts (iparam[2] on exit)
  int operatorApplications = 0; ///< solves with K − σM
  int info = 0;                 ///< dsaupd info: 0 ok, 1 max iterations, 3 no shifts, < 0 error
  int extractInfo = 0;          ///< dseupd info
};

/// Solves K φ = λ M φ for the `nev` eigenvalues nearest op.shift(): Lanczos on
/// OP = (K − σM)⁻¹ M, symmetric in the M inner product (bmat = 'G'), which = 'LM' on
/// ν = 1/(λ − σ). `start` is the starting vector (ARPACK first forces it into range(OP), which
/// removes null-space components of a singular M).
LanczosRun runShiftInvertLanczos(const ShiftInvertOperator& op,
                                 const Eigen::SparseMatrix<double>& M, int nev, int ncv,
                                 double tolerance, int maxIterations, const Eigen::VectorXd& start);

/// The same outcome when rank(M) = 1, where ARPACK cannot run (it needs nev < ncv <= rank):
/// range(OP) is one vector, the only finite mode, so z = OP start, λ = zᵀKz / zᵀMz.
LanczosRun oneVectorRun(const ShiftInvertOperator& op, const Eigen::SparseMatrix<double>& K,
                        const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& start);

} // namespace flexdyn::eig::detail
