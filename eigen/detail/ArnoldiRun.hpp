// One implicitly restarted Arnoldi run (ARPACK dnaupd/dneupd, mode 1, which = "LM") on a real
// operator given as a callback: the gyroscopic solver's shift-invert companion operator.
#pragma once

#include <Eigen/Dense>

#include <functional>
#include <string>

namespace flexdyn::eig::detail {

/// y = OP x, both of length N (no aliasing). Called inside the reverse-communication loop: it
/// must not allocate.
using RealOperator = std::function<void(const double* x, double* y)>;

struct ArnoldiRun {
  Eigen::VectorXcd eigenvalues; ///< θ of the converged Ritz pairs (conjugates both listed)
  Eigen::MatrixXcd vectors;     ///< N × converged Ritz vectors, unit 2-norm
  int converged = 0;
  int iterations = 0; ///< implicit restarts (iparam[2] on exit)
  int operatorApplications = 0;
  int info = 0;        ///< dnaupd info: 0 ok, 1 max iterations, 3 no shifts, < 0 error
  int extractInfo = 0; ///< dneupd info
};

/// What an ARPACK failure of `run` (info < 0 or 3, extractInfo ≠ 0) means, from ARPACK's
/// documentation of dnaupd and dneupd, and what to do about it; "" if there is none.
std::string arpackFailure(const ArnoldiRun& run, int nev, int ncv);

/// The `nev` eigenvalues of OP of largest modulus (a conjugate pair may make it nev + 1).
/// Requires nev + 2 ≤ ncv ≤ N.
ArnoldiRun runArnoldi(Eigen::Index N, const RealOperator& op, int nev, int ncv, double tolerance,
                      int maxIterations, const Eigen::VectorXd& start);

} // namespace flexdyn::eig::detail
