#include "eigen/detail/LanczosRun.hpp"

#include "eigen/detail/Arpack.hpp"

#include <cmath>
#include <vector>

namespace flexdyn::eig::detail {

LanczosRun runShiftInvertLanczos(const ShiftInvertOperator& op,
                                 const Eigen::SparseMatrix<double>& M, int nev, int ncv,
                                 double tolerance, int maxIterations,
                                 const Eigen::VectorXd& start) {
  const int n = static_cast<int>(op.rows());
  LanczosRun run;
  const int lworkl = ncv * (ncv + 8);
  Eigen::VectorXd resid = start;
  std::vector<double> v(static_cast<std::size_t>(n) * ncv), workd(3 * static_cast<std::size_t>(n));
  std::vector<double> workl(lworkl), mx(n);
  int iparam[11] = {}, ipntr[11] = {};
  iparam[0] = 1;             // exact shifts (implicit restart with unwanted Ritz values)
  iparam[2] = maxIterations; // restarts allowed
  iparam[6] = 3;             // mode 3: OP = (K − σM)⁻¹ M, B = M
  int ido = 0, info = 1;     // info = 1: use `resid` as the starting vector
  using Map = Eigen::Map<Eigen::VectorXd>;
  using CMap = Eigen::Map<const Eigen::VectorXd>;
  Map mxv(mx.data(), n);
  for (;;) {
    dsaupd_c(&ido, "G", n, "LM", nev, tolerance, resid.data(), ncv, v.data(), n, iparam, ipntr,
             workd.data(), workl.data(), lworkl, &info);
    double* x = workd.data() + ipntr[0] - 1;
    double* y = workd.data() + ipntr[1] - 1;
    if (ido == -1) { // y = (K − σM)⁻¹ M x (M x not yet available)
      mxv.noalias() = M * CMap(x, n);
      op.performOp(mx.data(), y);
      ++run.operatorApplications;
    } else if (ido == 1) { // y = (K − σM)⁻¹ (M x), M x supplied by ARPACK at ipntr[2]
      op.performOp(workd.data() + ipntr[2] - 1, y);
      ++run.operatorApplications;
    } else if (ido == 2) { // y = B x = M x for the M inner product
      Map(y, n).noalias() = M * CMap(x, n);
    } else {
      break;
    }
  }
  run.info = info;
  run.iterations = iparam[2];
  if (info < 0 || info == 3) return run;
  const int nconv = iparam[4];
  if (nconv <= 0) return run;
  std::vector<int> select(ncv);
  Eigen::VectorXd d(nev);
  Eigen::MatrixXd z(n, nev);
  int einfo = 0;
  // dseupd returns λ = σ + 1/ν and purified M-orthonormal Ritz vectors
  // (x ← x + (residual correction) removes the null(M) component, Ericsson–Nour-Omid).
  dseupd_c(1, "A", select.data(), d.data(), z.data(), n, op.shift(), "G", n, "LM", nev, tolerance,
           resid.data(), ncv, v.data(), n, iparam, ipntr, workd.data(), workl.data(), lworkl,
           &einfo);
  run.extractInfo = einfo;
  if (einfo != 0) return run;
  run.converged = nconv;
  run.eigenvalues = d.head(nconv);
  run.vectors = z.leftCols(nconv);
  return run;
}

LanczosRun oneVectorRun(const ShiftInvertOperator& op, const Eigen::SparseMatrix<double>& K,
                        const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& start) {
  LanczosRun run;
  const Eigen::VectorXd mStart = M * start;
  Eigen::VectorXd z(start.size());
  op.performOp(mStart.data(), z.data());
  run.operatorApplications = 1;
  const double mz = z.dot(M * z);
  if (!(mz > 0.0) || !std::isfinite(mz)) return run; // start M-orthogonal to the mode
  z /= std::sqrt(mz);
  run.converged = 1;
  run.eigenvalues = Eigen::VectorXd::Constant(1, z.dot(K * z));
  run.vectors = z;
  return run;
}

} // namespace flexdyn::eig::detail
