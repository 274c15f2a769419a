#include "mpi/SlepcModeSolver.hpp"

#include "eigen/EigenError.hpp"
#include "eigen/MatrixNorms.hpp"
#include "mpi/SlepcEngineError.hpp"
#include "mpi/detail/ModeFinishing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace flexdyn::mpi {

namespace {

using Index = Eigen::Index;
using Kind = eig::ModeRequest::Kind;

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

/// A backend call; PETSc's failures become SlepcEngineError.
template <class Call> auto engineCall(Call call) {
  try {
    return call();
  } catch (const SlepcEngineError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw SlepcEngineError(std::string("SLEPc engine: ") + e.what());
  }
}

std::vector<detail::Eigenpair> pairsOf(const detail::EigenpairBatch& b, Index n) {
  std::vector<detail::Eigenpair> pairs;
  for (std::size_t i = 0; i < b.lambda.size(); ++i)
    pairs.push_back({b.lambda[i], Eigen::Map<const Eigen::VectorXd>(
                                      b.vectors.data() + static_cast<Index>(i) * n, n)});
  return pairs;
}

} // namespace

SlepcModeSolver::SlepcModeSolver(MpiSession& session, const SparseMatrix& K, const SparseMatrix& M,
                                 eig::RealModeOptions options, SlepcModeOptions slepc)
    : session_(session), options_(std::move(options)), slepc_(slepc) {
  if (K.rows() != K.cols() || M.rows() != M.cols() || K.rows() != M.rows())
    throw eig::EigenArgumentError("SlepcModeSolver: K and M must be square and of one size");
  // One pattern for both, the union (explicit zeros kept), so K − σM keeps it.
  K_ = K + 0.0 * M;
  M_ = M + 0.0 * K;
  K_.makeCompressed();
  M_.makeCompressed();
  const auto asym = [](const SparseMatrix& A) {
    const SparseMatrix At = A.transpose();
    const double d = (A - At).norm(), s = A.norm();
    return std::isfinite(d) && d > 1e-10 * s;
  };
  if (asym(K_) || asym(M_))
    throw eig::EigenArgumentError(
        "SlepcModeSolver: K and M must be symmetric with both triangles stored");
  const Index n = K_.rows();
  if (K_.nonZeros() != M_.nonZeros() ||
      !std::equal(K_.innerIndexPtr(), K_.innerIndexPtr() + K_.nonZeros(), M_.innerIndexPtr()))
    throw eig::EigenArgumentError("SlepcModeSolver: K and M patterns could not be merged");
  normK_ = eig::oneNorm(K_);
  normM_ = eig::oneNorm(M_);
  lowestScale_ = eig::lowestModeScale(K_, M_);
  for (Index j = 0; j < n; ++j)
    if (M_.coeff(j, j) > 0.0) ++finiteModes_;

  // Symmetric and column-major: column j's entries are row j's, so the arrays are K's CSR.
  std::vector<std::int64_t> rowStart(K_.outerIndexPtr(), K_.outerIndexPtr() + n + 1),
      columns(K_.innerIndexPtr(), K_.innerIndexPtr() + K_.nonZeros());
  const detail::PencilCsr pencil{n, rowStart.data(), columns.data(), K_.valuePtr(), M_.valuePtr()};
  engineCall([&] { session_.backend().setPencil(pencil); });
}

eig::RealModeResult SlepcModeSolver::solve(const eig::ModeRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  switch (request.kind) {
  case Kind::Lowest:
    if (request.count < 1 || request.count > finiteModes_)
      throw eig::EigenArgumentError(
          "SlepcModeSolver: lowest-mode count " + std::to_string(request.count) + " outside [1, " +
          std::to_string(finiteModes_) + "] (the finite modes: DOFs with mass)");
    break;
  case Kind::BelowFrequency:
    if (!(request.upperHz > 0.0))
      throw eig::EigenArgumentError("SlepcModeSolver: f_max must be positive");
    break;
  case Kind::Band:
    if (!(request.lowerHz >= 0.0) || !(request.upperHz > request.lowerHz))
      throw eig::EigenArgumentError("SlepcModeSolver: band needs 0 <= f1 < f2");
    break;
  }
  detail::SlepcBackend& engine = session_.backend();
  const Index n = K_.rows();
  const auto log = [&](const std::string& text) {
    if (options_.progress) options_.progress("slepc: " + text);
  };
  const detail::KrylovSchurControls controls{slepc_.tolerance, options_.maxIterations,
                                             slepc_.partitions};
  eig::RealModeResult res;
  const auto countBelow = [&](double sigma) {
    ++res.factorizations;
    const std::int64_t c = engineCall([&] { return engine.countBelow(sigma); });
    log("inertia of K - sigma M at sigma = " + fmt(sigma) + ": " + std::to_string(c) +
        " eigenvalue(s) below");
    return static_cast<Index>(c);
  };
  const auto account = [&](const detail::EigenpairBatch& b) {
    res.factorizations += b.factorizations;
    res.lanczosRuns += 1;
    res.iterations += b.iterations;
    res.operatorApplications += b.solves;
  };
  const auto slice = [&](double lower, double upper, Index& countAtUpper) {
    log("spectrum slicing in [" + fmt(lower) + ", " + fmt(upper) + "]");
    detail::EigenpairBatch b = engineCall([&] { return engine.interval(lower, upper, controls); });
    account(b);
    const auto at = std::find(b.shifts.begin(), b.shifts.end(), upper);
    countAtUpper =
        at != b.shifts.end()
            ? static_cast<Index>(b.inertias[static_cast<std::size_t>(at - b.shifts.begin())])
            : countBelow(upper);
    return b;
  };

  // σ₀ as RealModeSolver chooses it: below the spectrum, near the lowest modes' scale.
  const double typical = lowestScale_;
  double sigma0 = eig::firstShift(typical, request, options_.shift);
  const bool bandAbove = request.kind == Kind::Band && request.lowerHz > 0.0;
  double lower = bandAbove ? eig::omegaSquared(request.lowerHz) : sigma0;
  Index below = countBelow(lower);
  for (int down = 0; !bandAbove && below > 0 && down < 6; ++down) {
    sigma0 = std::min(sigma0, 0.0) * 10.0 - typical;
    lower = sigma0;
    below = countBelow(lower);
  }
  const double lambdaRef = std::max({std::abs(sigma0), bandAbove ? lower : 0.0, 1e-300});
  const auto done = [&](eig::SolveStatus st) {
    res.status = st;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (res.message.empty()) res.message = eig::toString(st);
    log(std::to_string(res.size()) + " modes, Sturm count " + std::to_string(res.sturmCount) +
        " in [" + fmt(res.sturmLower) + ", " + fmt(res.sturmUpper) + "): " + res.message);
    return res;
  };
  res.sturmLower = lower;
  if (!bandAbove && below > 0) {
    res.message = std::to_string(below) + " eigenvalue(s) below omega^2 = " + fmt(lower) +
                  ": K is not positive semi-definite";
    return done(eig::SolveStatus::IndefiniteStiffness);
  }

  std::vector<detail::Eigenpair> pairs;
  bool converged = true;
  double upper = 0.0;
  Index belowUpper = -1;
  if (request.kind == Kind::Lowest) {
    log("the " + std::to_string(request.count) + " eigenvalues nearest " + fmt(lower));
    detail::EigenpairBatch b =
        engineCall([&] { return engine.nearest(lower, request.count, controls); });
    account(b);
    converged = b.converged;
    pairs = pairsOf(b, n);
    if (static_cast<int>(pairs.size()) < request.count) {
      res.message = "SLEPc converged " + std::to_string(pairs.size()) + " of the " +
                    std::to_string(request.count) + " modes asked for";
      detail::finishModes(K_, M_, {normK_, normM_, options_.clusterTolerance, lambdaRef},
                          std::move(pairs), res);
      return done(eig::SolveStatus::NotConverged);
    }
    std::vector<double> lambdas;
    for (const auto& p : pairs) lambdas.push_back(p.lambda);
    std::nth_element(lambdas.begin(), lambdas.begin() + request.count - 1, lambdas.end());
    const double last = lambdas[static_cast<std::size_t>(request.count - 1)];
    upper = last + options_.sturmMargin * std::abs(last) + options_.sturmMargin * lambdaRef;
    belowUpper = countBelow(upper);
    const auto inside = std::count_if(pairs.begin(), pairs.end(), [&](const auto& p) {
      return p.lambda >= lower && p.lambda < upper;
    });
    if (belowUpper - below != inside) { // a missed mode or an unfinished repeated λ_N
      log("Sturm: " + std::to_string(belowUpper - below) + " eigenvalues in [" + fmt(lower) + ", " +
          fmt(upper) + "), " + std::to_string(inside) + " found: slicing it");
      const detail::EigenpairBatch s = slice(lower, upper, belowUpper);
      converged = s.converged;
      pairs = pairsOf(s, n);
    }
  } else {
    upper = eig::omegaSquared(request.upperHz);
    const detail::EigenpairBatch s = slice(lower, upper, belowUpper);
    converged = s.converged;
    pairs = pairsOf(s, n);
  }
  std::erase_if(pairs, [&](const auto& p) { return p.lambda < lower || p.lambda >= upper; });
  res.sturmUpper = upper;
  res.sturmCount = belowUpper - below;
  const Index found = static_cast<Index>(pairs.size());
  detail::finishModes(K_, M_, {normK_, normM_, options_.clusterTolerance, lambdaRef},
                      std::move(pairs), res);
  if (found > res.sturmCount) {
    res.message = "Sturm count " + std::to_string(res.sturmCount) + " in [" + fmt(lower) + ", " +
                  fmt(upper) + ") but " + std::to_string(found) + " modes found";
    return done(eig::SolveStatus::SturmMismatch);
  }
  if (found < res.sturmCount) {
    res.message =
        std::to_string(found) + " modes found, Sturm count " + std::to_string(res.sturmCount);
    return done(converged ? eig::SolveStatus::MissingModes : eig::SolveStatus::NotConverged);
  }
  res.message = std::to_string(found) + " modes, Sturm count verified";
  return done(eig::SolveStatus::Success);
}

} // namespace flexdyn::mpi
