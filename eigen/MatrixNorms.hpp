#pragma once
// Norms of sparse matrices for backward errors and scale-relative tolerances.

#include <Eigen/SparseCore>

namespace flexdyn::eig {

/// ‖A‖₁, the largest absolute column sum, without densifying.
double oneNorm(const Eigen::SparseMatrix<double>& A);

} // namespace flexdyn::eig
