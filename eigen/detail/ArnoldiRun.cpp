#include "eigen/detail/ArnoldiRun.hpp"

#include "eigen/detail/Arpack.hpp"

#include <vector>

namespace flexdyn::eig::detail {

std::string arpackFailure(const ArnoldiRun& run, int nev, int ncv) {
  const std::string sizes = " (nev = " + std::to_string(nev) + ", ncv = " + std::to_string(ncv) +
                            ", " + std::to_string(run.iterations) + " restarts)";
  if (run.info == 3)
    return "ARPACK dnaupd info = 3: no shifts could be applied in an implicit restart" + sizes +
           "; a larger basis (ncv) relative to nev usually cures it";
  if (run.info == -8)
    return "ARPACK dnaupd info = -8: LAPACK's eigenvalue computation of the Hessenberg matrix "
           "failed" +
           sizes + "; the operator may hold NaN or overflowing values: check the shift's factor";
  if (run.info == -9) return "ARPACK dnaupd info = -9: the start vector is zero" + sizes;
  if (run.info == -9999)
    return "ARPACK dnaupd info = -9999: no Arnoldi factorisation could be built" + sizes +
           ": the operator's range is smaller than the basis (a model with few DOFs carrying "
           "mass), or it returns NaN";
  if (run.info < 0)
    return "ARPACK dnaupd info = " + std::to_string(run.info) +
           ": an argument is out of range (an internal error: please report it)" + sizes;
  if (run.extractInfo == -14)
    return "ARPACK dneupd info = -14: no eigenvalue converged to the tolerance" + sizes +
           "; raise the restart limit or loosen the tolerance";
  if (run.extractInfo == -8 || run.extractInfo == -9)
    return "ARPACK dneupd info = " + std::to_string(run.extractInfo) +
           ": LAPACK failed on the Schur form or its eigenvectors" + sizes +
           "; the converged Ritz values are ill-conditioned (a defective pair, e.g. at a "
           "critical spin rate where two frequencies meet)";
  if (run.extractInfo != 0)
    return "ARPACK dneupd info = " + std::to_string(run.extractInfo) + sizes +
           ": the eigenvector extraction failed (an internal error: please report it)";
  return "";
}

ArnoldiRun runArnoldi(Eigen::Index N, const RealOperator& op, int nev, int ncv, double tolerance,
                      int maxIterations, const Eigen::VectorXd& start) {
  const int n = static_cast<int>(N);
  ArnoldiRun run;
  const int lworkl = 3 * ncv * ncv + 6 * ncv;
  Eigen::VectorXd resid = start;
  std::vector<double> v(static_cast<std::size_t>(n) * ncv), workd(3 * static_cast<std::size_t>(n));
  std::vector<double> workl(lworkl);
  int iparam[11] = {}, ipntr[14] = {};
  iparam[0] = 1;             // exact shifts
  iparam[2] = maxIterations; // restarts allowed
  iparam[6] = 1;             // mode 1: standard problem for the supplied OP
  int ido = 0, info = 1;     // info = 1: `resid` is the start vector
  for (;;) {
    dnaupd_c(&ido, "I", n, "LM", nev, tolerance, resid.data(), ncv, v.data(), n, iparam, ipntr,
             workd.data(), workl.data(), lworkl, &info);
    if (ido != -1 && ido != 1) break;
    op(workd.data() + ipntr[0] - 1, workd.data() + ipntr[1] - 1);
    ++run.operatorApplications;
  }
  run.info = info;
  run.iterations = iparam[2];
  if (info < 0 || info == 3) return run;
  const int nconv = iparam[4];
  if (nconv <= 0) return run;
  std::vector<int> select(ncv);
  std::vector<double> dr(nev + 1), di(nev + 1), workev(3 * ncv);
  Eigen::MatrixXd z(n, nev + 1);
  int einfo = 0;
  dneupd_c(1, "A", select.data(), dr.data(), di.data(), z.data(), n, 0.0, 0.0, workev.data(), "I",
           n, "LM", nev, tolerance, resid.data(), ncv, v.data(), n, iparam, ipntr, workd.data(),
           workl.data(), lworkl, &einfo);
  run.extractInfo = einfo;
  if (einfo != 0) return run;
  int count = std::min(iparam[4], nev + 1);
  run.eigenvalues.resize(count);
  run.vectors.resize(n, count);
  using C = std::complex<double>;
  int kept = 0;
  for (int j = 0; j < count; ++j) {
    if (di[j] == 0.0) {
      run.eigenvalues(kept) = {dr[j], di[j]};
      run.vectors.col(kept++) = z.col(j).cast<C>();
      continue;
    }
    if (j + 1 > nev) break; // the partner column of a split pair is not there
    const Eigen::VectorXcd w = z.col(j).cast<C>() + C(0, 1) * z.col(j + 1).cast<C>();
    run.eigenvalues(kept) = {dr[j], di[j]};
    run.vectors.col(kept++) = w;
    if (j + 1 < count) {
      run.eigenvalues(kept) = {dr[j], -di[j]};
      run.vectors.col(kept++) = w.conjugate();
    }
    ++j;
  }
  count = kept;
  run.eigenvalues.conservativeResize(count);
  run.vectors.conservativeResize(n, count);
  for (int j = 0; j < count; ++j) run.vectors.col(j).normalize();
  run.converged = count;
  return run;
}

} // namespace flexdyn::eig::detail
