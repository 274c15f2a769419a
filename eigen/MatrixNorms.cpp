#include "eigen/MatrixNorms.hpp"

#include <algorithm>
#include <cmath>

namespace flexdyn::eig {

double oneNorm(const Eigen::SparseMatrix<double>& A) {
  double n = 0.0;
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    double c = 0.0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) c += std::abs(it.value());
    n = std::max(n, c);
  }
  return n;
}

} // namespace flexdyn::eig
