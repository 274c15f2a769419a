// The SLEPc engine's eigenpairs into an eig::RealModeResult, as eig::RealModeSolver returns
// them: ascending, every pair's eigenvalue its Rayleigh quotient, clusters re-M-orthonormalised
// (modified Gram–Schmidt, then Rayleigh–Ritz in the cluster), φᵀMφ = 1, the largest |component|
// positive, normwise backward errors.
#pragma once

#include "eigen/RealModeSolver.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <vector>

namespace flexdyn::mpi::detail {

struct Eigenpair {
  double lambda;
  Eigen::VectorXd phi;
};

struct FinishingScales {
  double normK = 1.0, normM = 1.0; ///< ‖K‖₁, ‖M‖₁ for backward errors
  double clusterTolerance = 1e-6;  ///< relative ω² spread taken as one cluster
  double lambdaRef = 1.0;          ///< ω² scale of the lowest modes: absolute cluster floor
};

/// Fills eigenvalues, frequenciesHz, shapes and backwardErrors of `result` from `pairs`.
void finishModes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                 const FinishingScales& scales, std::vector<Eigenpair> pairs,
                 eig::RealModeResult& result);

} // namespace flexdyn::mpi::detail
