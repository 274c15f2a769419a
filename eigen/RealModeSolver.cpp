#include "eigen/RealModeSolver.hpp"

#include "eigen/MatrixNorms.hpp"

#include "eigen/EigenError.hpp"
#include "eigen/detail/LanczosRun.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

namespace flexdyn::eig {

const char* toString(SolveStatus status) {
  switch (status) {
  case SolveStatus::Success:
    return "success";
  case SolveStatus::NotConverged:
    return "not converged";
  case SolveStatus::FactorizationFailed:
    return "factorization failed";
  case SolveStatus::MissingModes:
    return "missing modes";
  case SolveStatus::SturmMismatch:
    return "Sturm mismatch";
  case SolveStatus::ArpackError:
    return "ARPACK error";
  case SolveStatus::IndefiniteStiffness:
    return "indefinite stiffness";
  }
  return "unknown";
}

namespace {

using Index = Eigen::Index;
constexpr double kInf = std::numeric_limits<double>::infinity();

double omegaSquared(double hz) {
  return std::pow(2.0 * std::numbers::pi * hz, 2);
}

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

struct Pair {
  double lambda;
  Eigen::VectorXd phi; // φᵀMφ = 1
};

} // namespace

RealModeSolver::RealModeSolver(const SparseMatrix& K, const SparseMatrix& M,
                               RealModeOptions options)
    : K_(K), M_(M), options_(std::move(options)), op_(K_, M_, options_.factor) {
  K_.makeCompressed();
  M_.makeCompressed();
  // Both triangles must be stored: a one-triangle matrix would silently give wrong M·x.
  const auto asym = [](const SparseMatrix& A) {
    const SparseMatrix At = A.transpose();
    const double d = (A - At).norm(), s = A.norm();
    return std::isfinite(d) && d > 1e-10 * s;
  };
  if (asym(K_) || asym(M_))
    throw EigenArgumentError(
        "RealModeSolver: K and M must be symmetric with both triangles stored");
  normK_ = oneNorm(K_);
  normM_ = oneNorm(M_);
  diagonalQuotient_ = kInf;
  for (Index j = 0; j < K_.rows(); ++j) {
    const double m = M_.coeff(j, j), k = K_.coeff(j, j);
    if (m > 0.0 && k > 0.0) diagonalQuotient_ = std::min(diagonalQuotient_, k / m);
    if (m > 0.0) ++finiteModes_;
  }
  if (!std::isfinite(diagonalQuotient_)) diagonalQuotient_ = 1.0;
  // A small model may carry mass of lower rank than its DOFs with mass (a CONM2 offset without
  // inertia): the Lanczos basis, in range(M), cannot be longer than rank(M).
  if (K_.rows() <= kDenseRankSize && finiteModes_ > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> m(Eigen::MatrixXd(M_),
                                                           Eigen::EigenvaluesOnly);
    const double top = m.eigenvalues().cwiseAbs().maxCoeff();
    finiteModes_ = (m.eigenvalues().array() > 1e-12 * top).count();
  }
}

RealModeSolver::~RealModeSolver() = default;

/// State of one solve(): the shift sweep, the modes found, counters.
struct SolveSession {
  RealModeSolver& s;
  RealModeResult& res;
  const RealModeOptions& opt;
  ShiftInvertOperator& op;
  const Index n;
  std::vector<Pair> found;
  double lower = 0.0; // modes are collected in [lower, upper)
  double upper = kInf;
  double lambdaRef = 1.0; // ω² scale of the lowest modes (|σ₀|): absolute floor of tolerances
  bool anyNotConverged = false;
  int runIndex = 0;
  Eigen::VectorXd work; // M·x buffer

  SolveSession(RealModeSolver& solver, RealModeResult& result)
      : s(solver), res(result), opt(solver.options_), op(solver.op_), n(solver.K_.rows()),
        work(solver.K_.rows()) {}

  void log(const std::string& text) const {
    if (opt.progress) opt.progress(text);
  }

  FactorStatus factor(double sigma, FactorKind kind) {
    const FactorStatus st = op.setShift(sigma, kind);
    ++res.factorizations;
    std::string line = "factor K - sigma M at sigma = " + fmt(op.shift());
    if (op.perturbations() > 0) line += " (perturbed from " + fmt(sigma) + ")";
    if (st == FactorStatus::Success)
      line += ": " + std::string(toString(op.factorKind())) +
              ", nnz(L) = " + fmt(op.factorNonzeros()) + ", " + fmt(op.lastFactorSeconds()) +
              " s, " + std::to_string(op.negativeCount()) + " eigenvalues below";
    else
      line += ": " + std::string(toString(st));
    log(line);
    return st;
  }

  Index countFound(double a, double b) const {
    return std::count_if(found.begin(), found.end(),
                         [&](const Pair& p) { return p.lambda >= a && p.lambda < b; });
  }

  double mDot(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    work.noalias() = s.M_ * y;
    return x.dot(work);
  }

  /// Add an eigenpair unless it lies in the span of already-found modes of (nearly) the same
  /// eigenvalue; otherwise M-orthogonalise it against them (modified Gram–Schmidt, twice).
  void merge(double lambda, Eigen::VectorXd phi) {
    const double window = 1e-4 * std::abs(lambda) + 1e-6 * lambdaRef;
    std::vector<const Pair*> near;
    for (const Pair& p : found)
      if (std::abs(p.lambda - lambda) <= window + 1e-4 * std::abs(p.lambda)) near.push_back(&p);
    for (int pass = 0; pass < 2; ++pass)
      for (const Pair* p : near) phi -= mDot(p->phi, phi) * p->phi;
    const double norm2 = mDot(phi, phi);
    if (!(norm2 > 0.25)) return; // duplicate of a mode already held
    phi /= std::sqrt(norm2);
    work.noalias() = s.K_ * phi;
    found.push_back({phi.dot(work), std::move(phi)}); // Rayleigh quotient φᵀKφ / φᵀMφ
  }

  Eigen::VectorXd startVector() {
    std::mt19937_64 rng(opt.seed + static_cast<std::uint64_t>(runIndex));
    std::normal_distribution<double> g;
    Eigen::VectorXd v(n);
    for (Index i = 0; i < n; ++i) v(i) = g(rng);
    return v;
  }

  struct Window {
    int converged = 0;
    double bottom = kInf, top = -kInf;
  };

  /// Lanczos about the current shift; purify, refine and merge the converged pairs in
  /// [lower, upper). Returns the span of converged Ritz values (all of them).
  Window lanczos(int nev, bool& arpackError) {
    // range(OP) has dimension rank(M) ≤ (DOFs with mass): a Lanczos basis cannot be longer.
    const int dim = static_cast<int>(std::min<Index>(n, s.finiteModes_));
    const int nevRun = std::clamp(nev, 1, std::max(1, dim - 1));
    const int ncv =
        std::min(dim, std::max(static_cast<int>(std::ceil(opt.lanczosBasisFactor * nevRun)) + 1,
                               nevRun + 20));
    const double sigma = op.shift();
    const auto run = dim < 2 ? detail::oneVectorRun(op, s.K_, s.M_, startVector())
                             : detail::runShiftInvertLanczos(op, s.M_, nevRun, ncv, opt.tolerance,
                                                             opt.maxIterations, startVector());
    ++runIndex;
    ++res.lanczosRuns;
    res.iterations += run.iterations;
    res.operatorApplications += run.operatorApplications;
    Window w;
    w.converged = run.converged;
    if (run.info < 0 || run.info == 3 || run.extractInfo != 0) {
      arpackError = run.info < 0 || run.extractInfo != 0;
      if (arpackError)
        res.message = "ARPACK error at sigma = " + fmt(sigma) + " (dsaupd info " +
                      std::to_string(run.info) + ", dseupd info " +
                      std::to_string(run.extractInfo) + ", n = " + std::to_string(n) +
                      ", nev = " + std::to_string(nevRun) + ", ncv = " + std::to_string(ncv) + ")";
      log("Lanczos at sigma = " + fmt(sigma) + ": ARPACK info " + std::to_string(run.info) +
          ", dseupd info " + std::to_string(run.extractInfo));
      if (!arpackError) anyNotConverged = true;
      return w;
    }
    if (run.info == 1 || run.converged < nevRun) anyNotConverged = true;
    // One more application of OP to every Ritz vector: z ← (K − σM)⁻¹ M z. Null(M)
    // components (ω² = ∞) are annihilated by M, the others kept (one inverse-iteration step).
    // It amplifies, by ν_j/ν_i, what a far-from-σ vector holds of the modes nearest σ; those
    // are in the same Ritz set, so a Rayleigh–Ritz projection on the set removes it again.
    // All of them in one block solve (BLAS-3 on the factor).
    Eigen::MatrixXd Z(n, run.converged);
    {
      const Eigen::MatrixXd MV = s.M_ * run.vectors;
      op.performOp(MV.data(), Z.data(), run.converged);
      res.operatorApplications += run.converged;
    }
    Index kept = 0;
    for (int k = 0; k < run.converged; ++k) {
      if (!std::isfinite(run.eigenvalues(k))) continue;
      const double mnorm2 = mDot(Z.col(k), Z.col(k));
      if (!(mnorm2 > 0.0) || !std::isfinite(mnorm2)) continue;
      Z.col(kept) = Z.col(k) / std::sqrt(mnorm2);
      ++kept;
    }
    if (kept > 0) {
      // Rayleigh–Ritz on span(Z): (ZᵀKZ) q = θ (ZᵀMZ) q; small dense problem.
      Z.conservativeResize(n, kept);
      const Eigen::MatrixXd KZ = s.K_ * Z, MZ = s.M_ * Z;
      Eigen::MatrixXd A = Z.transpose() * KZ, B = Z.transpose() * MZ;
      A = 0.5 * (A + A.transpose()).eval();
      B = 0.5 * (B + B.transpose()).eval();
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> rr(A, B);
      if (rr.info() == Eigen::Success) Z = Z * rr.eigenvectors(); // ZᵀMZ = I
      for (Index k = 0; k < kept; ++k) {
        const double lambda = rr.info() == Eigen::Success ? rr.eigenvalues()(k) : A(k, k);
        w.bottom = std::min(w.bottom, lambda);
        w.top = std::max(w.top, lambda);
        if (lambda < lower || lambda >= upper) continue;
        merge(lambda, Z.col(k));
      }
    }
    log("Lanczos at sigma = " + fmt(sigma) + ": nev = " + std::to_string(nevRun) +
        ", ncv = " + std::to_string(ncv) + ", " + std::to_string(run.converged) + " converged in " +
        std::to_string(run.iterations) + " restarts (" + std::to_string(run.operatorApplications) +
        " solves); " + std::to_string(found.size()) + " modes held");
    return w;
  }

  /// ω² of the count-th lowest mode found, or ∞.
  double lambdaOfRank(int count) const {
    if (static_cast<int>(found.size()) < count) return kInf;
    std::vector<double> l;
    for (const Pair& p : found) l.push_back(p.lambda);
    std::nth_element(l.begin(), l.begin() + (count - 1), l.end());
    return l[count - 1];
  }

  double aboveTop(double lambda) const {
    return lambda + opt.sturmMargin * std::abs(lambda) + opt.sturmMargin * lambdaRef;
  }

  /// Shift sweep. The factor at `lower` is current, with Sturm count Sa. All eigenvalues in
  /// [lower, upper) are collected; a bracket [lower, σ) is accepted once the modes found in it
  /// equal S(σ) − S(lower). For Lowest requests `upper` is set once `count` modes are held.
  SolveStatus sweep(Index Sa, int lowestCount) {
    double sigma = op.shift(), verified = sigma;
    Index Ssigma = Sa;
    int nev = lowestCount > 0 ? std::min(lowestCount, opt.maxNevPerRun) : opt.batchSize;
    int reruns = 0, shifts = 1, runs = 0;
    const int maxRuns = 3 * opt.maxShifts;
    for (;;) {
      if (++runs > maxRuns) return SolveStatus::MissingModes;
      bool arpackError = false;
      const Window w = lanczos(nev, arpackError);
      if (arpackError) return SolveStatus::ArpackError;
      if (lowestCount > 0 && upper == kInf) {
        const double l = lambdaOfRank(lowestCount);
        if (l < kInf) upper = aboveTop(l);
      }
      double next = kInf;
      if (sigma > verified) {
        const Index have = countFound(lower, sigma), want = Ssigma - Sa;
        if (have > want) {
          res.message = "Sturm count " + std::to_string(want) + " below " + fmt(sigma) + " but " +
                        std::to_string(have) + " modes found";
          return SolveStatus::SturmMismatch;
        }
        if (have < want) {
          log("Sturm: " + std::to_string(want) + " eigenvalues in [" + fmt(lower) + ", " +
              fmt(sigma) + "), " + std::to_string(have) + " found");
          if (reruns < 2) { // widen the window about the same shift, fresh start vector
            ++reruns;
            nev = std::min<int>(
                static_cast<int>(n) - 1,
                std::min(2 * opt.maxNevPerRun, nev + static_cast<int>(want - have) + nev / 2));
            continue;
          }
          next = 0.5 * (verified + sigma); // bisect the gap [verified, σ)
        } else {
          verified = sigma;
          log("Sturm: " + std::to_string(want) + " eigenvalues in [" + fmt(lower) + ", " +
              fmt(sigma) + "), all found");
        }
      }
      if (verified >= upper) return SolveStatus::Success;
      if (next == kInf) {
        // The nev Ritz values nearest σ cover (σ − r, σ + r), r = max |λ_i − σ|. The next
        // window (radius r', about r for a two-sided window, r/2 after a one-sided one)
        // must reach down into it: σ' = σ + r + r'/2.
        if (w.converged == 0) return SolveStatus::NotConverged;
        const double r = std::max(w.top - sigma, sigma - w.bottom);
        const double rNext = w.bottom >= sigma ? 0.5 * r : r;
        next = sigma + r >= upper ? upper : std::min(upper, sigma + r + 0.5 * rNext);
      }
      if (++shifts > opt.maxShifts) return SolveStatus::MissingModes;
      const FactorStatus fs = factor(next, FactorKind::LDLt);
      if (fs != FactorStatus::Success) {
        res.message = "factorisation at sigma = " + fmt(next) + ": " + toString(fs);
        return SolveStatus::FactorizationFailed;
      }
      if (next == upper) upper = op.shift(); // the count is taken where the factor is
      sigma = op.shift();
      Ssigma = op.negativeCount();
      reruns = 0;
      nev = opt.batchSize;
      if (sigma >= upper && countFound(lower, sigma) == Ssigma - Sa) {
        log("Sturm: " + std::to_string(Ssigma - Sa) + " eigenvalues in [" + fmt(lower) + ", " +
            fmt(sigma) + "), all found");
        return SolveStatus::Success;
      }
    }
  }

  /// Sort, re-M-orthonormalise clusters (MGS + Rayleigh–Ritz), fix signs, fill the result.
  void finish() {
    std::sort(found.begin(), found.end(),
              [](const Pair& a, const Pair& b) { return a.lambda < b.lambda; });
    const double floor = opt.clusterTolerance * lambdaRef;
    for (std::size_t i = 0; i < found.size();) {
      std::size_t j = i + 1;
      while (j < found.size() && found[j].lambda - found[j - 1].lambda <=
                                     opt.clusterTolerance * std::abs(found[j].lambda) + floor)
        ++j;
      if (j - i > 1) orthonormalizeCluster(i, j);
      i = j;
    }
    const Index k = static_cast<Index>(found.size());
    res.eigenvalues.resize(k);
    res.frequenciesHz.resize(k);
    res.shapes.resize(n, k);
    res.backwardErrors.resize(k);
    Eigen::VectorXd kx(n), mx(n);
    for (Index c = 0; c < k; ++c) {
      Pair& p = found[c];
      Index imax = 0;
      p.phi.cwiseAbs().maxCoeff(&imax);
      if (p.phi(imax) < 0.0) p.phi = -p.phi; // sign: largest component positive
      kx.noalias() = s.K_ * p.phi;
      mx.noalias() = s.M_ * p.phi;
      res.eigenvalues(c) = p.lambda;
      res.frequenciesHz(c) =
          std::copysign(std::sqrt(std::abs(p.lambda)), p.lambda) / (2.0 * std::numbers::pi);
      res.shapes.col(c) = p.phi;
      const double r = (kx - p.lambda * mx).norm(); // 0 / 0 when K = 0 and λ = 0: exact
      res.backwardErrors(c) =
          r > 0 ? r / ((s.normK_ + std::abs(p.lambda) * s.normM_) * p.phi.norm()) : 0.0;
    }
  }

  void orthonormalizeCluster(std::size_t i, std::size_t j) {
    const Index m = static_cast<Index>(j - i);
    Eigen::MatrixXd Phi(n, m);
    for (Index c = 0; c < m; ++c) Phi.col(c) = found[i + c].phi;
    Eigen::MatrixXd MPhi(n, m);
    for (int pass = 0; pass < 2; ++pass) // modified Gram–Schmidt in ⟨x, y⟩ = xᵀMy
      for (Index c = 0; c < m; ++c) {
        for (Index q = 0; q < c; ++q) Phi.col(c) -= MPhi.col(q).dot(Phi.col(c)) * Phi.col(q);
        MPhi.col(c) = s.M_ * Phi.col(c);
        const double nrm = std::sqrt(Phi.col(c).dot(MPhi.col(c)));
        Phi.col(c) /= nrm;
        MPhi.col(c) /= nrm;
      }
    // Rayleigh–Ritz in the cluster: (ΦᵀKΦ) q = θ q, ΦᵀMΦ = I.
    const Eigen::MatrixXd KPhi = s.K_ * Phi;
    Eigen::MatrixXd Kc = Phi.transpose() * KPhi;
    Kc = 0.5 * (Kc + Kc.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Kc);
    const Eigen::MatrixXd rotated = Phi * es.eigenvectors();
    for (Index c = 0; c < m; ++c) {
      found[i + c].phi = rotated.col(c);
      found[i + c].lambda = es.eigenvalues()(c);
    }
  }
};

RealModeResult RealModeSolver::solve(const ModeRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  using Kind = ModeRequest::Kind;
  switch (request.kind) {
  case Kind::Lowest:
    if (request.count < 1 || request.count > finiteModes_)
      throw EigenArgumentError("RealModeSolver: lowest-mode count " +
                               std::to_string(request.count) + " outside [1, " +
                               std::to_string(finiteModes_) + "] (the finite modes: rank(M))");
    break;
  case Kind::BelowFrequency:
    if (!(request.upperHz > 0.0))
      throw EigenArgumentError("RealModeSolver: f_max must be positive");
    break;
  case Kind::Band:
    if (!(request.lowerHz >= 0.0) || !(request.upperHz > request.lowerHz))
      throw EigenArgumentError("RealModeSolver: band needs 0 <= f1 < f2");
    break;
  }

  RealModeResult res;
  SolveSession ss(*this, res);
  const double typical = 1e-8 * diagonalQuotient_; // heuristic ω² scale of the lowest modes
  double sigma0 = -typical;
  if (request.kind != Kind::Lowest) sigma0 = -std::min(typical, omegaSquared(request.upperHz));
  if (options_.shift) sigma0 = *options_.shift;
  ss.lambdaRef = std::max(std::abs(sigma0), 1e-300);

  const bool bandAbove = request.kind == Kind::Band && request.lowerHz > 0.0;
  const double start = bandAbove ? omegaSquared(request.lowerHz) : sigma0;
  if (bandAbove) ss.lambdaRef = std::max(ss.lambdaRef, start);
  FactorStatus fs = ss.factor(start, bandAbove ? FactorKind::LDLt : FactorKind::Auto);
  // Lowest / below-f requests need every eigenvalue above −∞: step σ₀ down while the Sturm
  // count at σ₀ is not zero (a positive user shift, or negative eigenvalues of a buckled K).
  for (int down = 0;
       !bandAbove && fs == FactorStatus::Success && op_.negativeCount() > 0 && down < 6; ++down) {
    sigma0 = std::min(sigma0, 0.0) * 10.0 - typical;
    fs = ss.factor(sigma0, FactorKind::Auto); // LLᵀ if now below the spectrum, else LDLᵀ
  }
  auto done = [&](SolveStatus st) {
    res.status = st;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (res.message.empty()) res.message = toString(st);
    ss.log("modes: " + std::to_string(res.size()) + " returned, Sturm count " +
           std::to_string(res.sturmCount) + " in [" + fmt(res.sturmLower) + ", " +
           fmt(res.sturmUpper) + "): " + res.message);
    return res;
  };
  if (fs != FactorStatus::Success) {
    res.message = "factorisation at sigma = " + fmt(start) + ": " + toString(fs);
    return done(SolveStatus::FactorizationFailed);
  }
  if (!bandAbove && op_.negativeCount() > 0) {
    res.message = std::to_string(op_.negativeCount()) +
                  " eigenvalue(s) below omega^2 = " + fmt(op_.shift()) +
                  ": K is not positive semi-definite";
    return done(SolveStatus::IndefiniteStiffness);
  }
  const Index Sa = op_.negativeCount();
  ss.lower = op_.shift();
  res.sturmLower = ss.lower;
  if (request.kind == Kind::BelowFrequency) ss.upper = omegaSquared(request.upperHz);
  if (request.kind == Kind::Band) ss.upper = omegaSquared(request.upperHz);

  SolveStatus st = ss.sweep(Sa, request.kind == Kind::Lowest ? request.count : 0);
  if (st == SolveStatus::Success && request.kind == Kind::Lowest) {
    // Return the lowest `count` modes plus any that complete a repeated last eigenvalue; if
    // that trims the verified set, recount at the new top.
    std::sort(ss.found.begin(), ss.found.end(),
              [](const Pair& a, const Pair& b) { return a.lambda < b.lambda; });
    const double top = ss.aboveTop(ss.found[request.count - 1].lambda);
    const auto keep = static_cast<std::size_t>(ss.countFound(ss.lower, top));
    if (keep < ss.found.size() || op_.shift() != ss.upper) {
      ss.found.resize(keep);
      if (ss.factor(top, FactorKind::LDLt) != FactorStatus::Success) {
        res.message = "factorisation at the top check failed";
        st = SolveStatus::FactorizationFailed;
      }
      ss.upper = op_.shift();
    }
  }
  if (st == SolveStatus::MissingModes && ss.anyNotConverged) st = SolveStatus::NotConverged;
  const Index Stop = op_.status() == FactorStatus::Success ? op_.negativeCount() : -1;
  res.sturmUpper = ss.upper;
  if (st == SolveStatus::Success || st == SolveStatus::SturmMismatch ||
      st == SolveStatus::MissingModes || st == SolveStatus::NotConverged) {
    // Found modes are kept (and returned) whatever the outcome; the count tells what is missing.
    std::erase_if(ss.found, [&](const Pair& p) { return p.lambda >= ss.upper; });
    if (Stop >= 0 && op_.shift() == ss.upper) res.sturmCount = Stop - Sa;
    if (st == SolveStatus::Success && res.sturmCount != static_cast<Index>(ss.found.size()))
      st = SolveStatus::MissingModes;
  }
  ss.finish();
  if (st == SolveStatus::Success)
    res.message = std::to_string(res.size()) + " modes, Sturm count verified";
  else if (res.message.empty() && res.sturmCount >= 0)
    res.message =
        std::to_string(res.size()) + " modes found, Sturm count " + std::to_string(res.sturmCount);
  return done(st);
}

Eigen::Index countZeroModes(const Eigen::VectorXd& frequenciesHz, double relativeTolerance) {
  Eigen::VectorXd f = frequenciesHz.cwiseAbs();
  std::sort(f.data(), f.data() + f.size());
  Index zeros = 0;
  for (Index j = 1; j < f.size(); ++j)
    if (f(j - 1) < relativeTolerance * f(j)) zeros = j; // the last large jump
  return zeros;
}

Eigen::Index countZeroModes(const Eigen::VectorXd& frequenciesHz, double firstElasticHz,
                            double relativeTolerance) {
  return (frequenciesHz.array().abs() < relativeTolerance * std::abs(firstElasticHz)).count();
}

} // namespace flexdyn::eig
