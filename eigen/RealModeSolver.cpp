#include "eigen/RealModeSolver.hpp"

#include "eigen/MatrixNorms.hpp"

#include "eigen/EigenError.hpp"
#include "eigen/detail/BlockKrylovSchur.hpp"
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
  case SolveStatus::Interrupted:
    return "interrupted";
  }
  return "unknown";
}

namespace {

using Index = Eigen::Index;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kRayleighRitzGroup = 24; // vectors per refining Rayleigh–Ritz problem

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
  lowestScale_ = lowestModeScale(K_, M_);
  for (Index j = 0; j < M_.rows(); ++j)
    if (M_.coeff(j, j) > 0.0) ++finiteModes_;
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

  bool interrupted() const { return opt.interrupt && *opt.interrupt; }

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

  /// Found modes in [a, b]: the locked set of a run, so that it finds new ones.
  std::vector<const Pair*> lockedIn(double a, double b) const {
    std::vector<const Pair*> near;
    for (const Pair& p : found)
      if (p.lambda >= a && p.lambda <= b) near.push_back(&p);
    return near;
  }

  /// One block Krylov–Schur run about the current shift for the nev eigenvalues nearest it on
  /// `side`, M-orthogonal to the found modes in [lockFrom, lockTo]; refine and merge the
  /// converged pairs in [lower, upper).
  void run(int nev, detail::WantedSide side, double lockFrom, double lockTo) {
    const double sigma = op.shift();
    // range(OP) has dimension rank(M) ≤ (DOFs with mass): a basis cannot be longer.
    const Index dim = std::min<Index>(n, s.finiteModes_);
    const std::vector<const Pair*> locked = lockedIn(lockFrom, lockTo);
    Eigen::MatrixXd L(n, static_cast<Index>(locked.size()));
    for (std::size_t j = 0; j < locked.size(); ++j) L.col(static_cast<Index>(j)) = locked[j]->phi;
    const Index space = dim - L.cols();
    if (space < 1 || nev < 1) return;
    Eigen::MatrixXd Y;
    Eigen::VectorXd lambdaY;
    if (dim < 2) {
      const auto one = detail::oneVectorRun(op, s.K_, s.M_, startVector());
      res.operatorApplications += one.operatorApplications;
      Y = one.vectors;
      lambdaY = one.eigenvalues;
    } else {
      detail::BlockKrylovOptions bo;
      bo.nev = static_cast<int>(std::min<Index>(nev, std::max<Index>(1, space - 1)));
      bo.side = side;
      bo.blockSize = opt.blockSize;
      bo.maxBasis = static_cast<int>(std::ceil(opt.lanczosBasisFactor * bo.nev));
      bo.tolerance = opt.tolerance > 0.0 ? opt.tolerance : std::numeric_limits<double>::epsilon();
      bo.maxRestarts = opt.maxIterations;
      bo.seed = opt.seed + static_cast<std::uint64_t>(runIndex);
      bo.interrupt = opt.interrupt;
      const auto t0 = std::chrono::steady_clock::now();
      const detail::BlockKrylovRun r = detail::runBlockKrylovSchur(op, s.M_, bo, L, space);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      res.iterations += r.restarts;
      res.operatorApplications += r.operatorApplications;
      if (!r.complete) anyNotConverged = true;
      Y = r.vectors;
      lambdaY = r.eigenvalues;
      log("block Krylov-Schur at sigma = " + fmt(sigma) + " (" + toString(side) +
          "): nev = " + std::to_string(bo.nev) + ", block " + std::to_string(opt.blockSize) + ", " +
          std::to_string(r.converged) + " converged in " + std::to_string(r.restarts) +
          " restarts, " + std::to_string(r.blockSolves) + " block solves (" +
          std::to_string(r.operatorApplications) + " vectors), basis " +
          std::to_string(r.basisColumns) + ", " + std::to_string(L.cols()) + " locked, " +
          fmt(seconds) + " s");
    }
    ++runIndex;
    ++res.lanczosRuns;
    const Index c = Y.cols();
    if (c == 0) return;
    // One more application of OP to every Ritz vector, z ← (K − σM)⁻¹ M y, in one block
    // solve: it annihilates null(M) components (ω² = ∞) and damps the high modes that
    // rounding leaves in y. It also amplifies, by ν_j/ν_i, what y holds of a mode j nearer σ:
    // a Rayleigh–Ritz projection on each group of near eigenvalues (the locked modes among
    // them) takes that out again. Groups, not the whole set: the small dense problem's error
    // is relative to its largest eigenvalue.
    const Index l = L.cols();
    Eigen::MatrixXd Z(n, c + l);
    {
      const Eigen::MatrixXd MY = s.M_ * Y;
      op.performOp(MY.data(), Z.data(), c);
      res.operatorApplications += static_cast<int>(c);
    }
    Z.rightCols(l) = L;
    std::vector<std::pair<double, Index>> items; // (λ, column of Z), ascending λ
    for (Index k = 0; k < c; ++k) items.push_back({lambdaY(k), k});
    for (Index j = 0; j < l; ++j)
      items.push_back({locked[static_cast<std::size_t>(j)]->lambda, c + j});
    std::sort(items.begin(), items.end());
    for (std::size_t i = 0; i < items.size();) {
      // Up to kRayleighRitzGroup items, and never a boundary inside a cluster.
      std::size_t j = i + 1;
      while (j < items.size() && (j - i < kRayleighRitzGroup ||
                                  items[j].first - items[j - 1].first <=
                                      1e-3 * std::abs(items[j].first) + margin(items[j].first)))
        ++j;
      std::vector<Index> cols;
      bool fresh = false;
      for (std::size_t g = i; g < j; ++g) {
        const Index col = items[g].second;
        const double mnorm2 = mDot(Z.col(col), Z.col(col));
        if (!(mnorm2 > 0.0) || !std::isfinite(mnorm2)) continue;
        Z.col(col) /= std::sqrt(mnorm2);
        cols.push_back(col);
        fresh = fresh || col < c;
      }
      i = j;
      if (!fresh) continue; // locked modes only
      // Rayleigh–Ritz on the group: (GᵀKG) q = θ (GᵀMG) q.
      Eigen::MatrixXd G = Z(Eigen::all, cols);
      const Eigen::MatrixXd KG = s.K_ * G, MG = s.M_ * G;
      Eigen::MatrixXd A = G.transpose() * KG, B = G.transpose() * MG;
      A = 0.5 * (A + A.transpose()).eval();
      B = 0.5 * (B + B.transpose()).eval();
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> rr(A, B);
      if (rr.info() == Eigen::Success) G = G * rr.eigenvectors(); // GᵀMG = I
      for (Index k = 0; k < G.cols(); ++k) {
        const double lambda = rr.info() == Eigen::Success ? rr.eigenvalues()(k) : A(k, k);
        if (lambda < lower || lambda >= upper) continue;
        merge(lambda, G.col(k));
      }
    }
  }

  /// ω² of the count-th lowest mode found, or ∞.
  double lambdaOfRank(int count) const {
    if (static_cast<int>(found.size()) < count) return kInf;
    std::vector<double> l;
    for (const Pair& p : found) l.push_back(p.lambda);
    std::nth_element(l.begin(), l.begin() + (count - 1), l.end());
    return l[count - 1];
  }

  double margin(double lambda) const {
    return opt.sturmMargin * std::abs(lambda) + opt.sturmMargin * lambdaRef;
  }
  double aboveTop(double lambda) const { return lambda + margin(lambda); }

  /// A shift in the widest relative gap among the farthest 30 % of `lambdas` (ordered from the
  /// current shift outward), so that the next factor sits between eigenvalues, not on one.
  /// With no gap of 1 % (one mode, or a cluster such as the rigid-body modes), half as far
  /// again beyond the last as it is from the current shift.
  double gapShift(const std::vector<double>& lambdas) const {
    const std::size_t m = lambdas.size();
    const double beyond = lambdas.back() + 0.5 * (lambdas.back() - op.shift());
    if (m < 2) return beyond;
    const std::size_t gaps = std::max<std::size_t>(1, (3 * (m - 1)) / 10);
    double best = -1.0, shift = 0.0;
    for (std::size_t i = m - 1 - gaps; i + 1 < m; ++i) {
      const double a = lambdas[i], b = lambdas[i + 1];
      const double g = std::abs(a - b) / (std::abs(a) + std::abs(b) + lambdaRef);
      if (g > best) {
        best = g;
        shift = 0.5 * (a + b);
      }
    }
    return best >= 0.01 ? shift : beyond;
  }

  /// Factor at `sigma` for a slice's count. Sets `st` on failure.
  bool countAt(double sigma, int& shifts, SolveStatus& st) {
    if (++shifts > opt.maxShifts) {
      st = SolveStatus::MissingModes;
      return false;
    }
    // Below zero K − σM is positive definite unless K is not: LLᵀ first, as at σ₀.
    const FactorStatus fs = factor(sigma, sigma < 0.0 ? FactorKind::Auto : FactorKind::LDLt);
    if (fs == FactorStatus::Success) return true;
    res.message = "factorisation at sigma = " + fmt(sigma) + ": " + toString(fs);
    st = SolveStatus::FactorizationFailed;
    return false;
  }

  /// The slice [a, b) holds `want` eigenvalues by the counts: runs on `side` of the current
  /// shift find what is missing (fresh start blocks, the found modes locked). Success, or why
  /// not.
  SolveStatus verifySlice(double a, double b, Index want, detail::WantedSide side) {
    for (int rerun = 0;; ++rerun) {
      const Index have = countFound(a, b);
      if (have == want) {
        log("Sturm: " + std::to_string(want) + " eigenvalues in [" + fmt(a) + ", " + fmt(b) +
            "), all found");
        return SolveStatus::Success;
      }
      if (have > want) {
        res.message = "Sturm count " + std::to_string(want) + " in [" + fmt(a) + ", " + fmt(b) +
                      ") but " + std::to_string(have) + " modes found";
        return SolveStatus::SturmMismatch;
      }
      log("Sturm: " + std::to_string(want) + " eigenvalues in [" + fmt(a) + ", " + fmt(b) + "), " +
          std::to_string(have) + " found");
      if (rerun == 3) return SolveStatus::MissingModes;
      if (interrupted()) return SolveStatus::Interrupted;
      const double d = b - a;
      run(static_cast<int>(want - have), side, a - d, b + d);
    }
  }

  /// Bottom-up sweep. The factor at `lower` (count Sa) is current. Lowest-N (count > 0): the
  /// count-th mode and those below it. A range (count = 0): every mode in [lower, upper), whose
  /// count Sb was taken at `upper` before. Each run finds the modes just above its shift; the
  /// next shift counts the slice below it and then finds the modes above it: one
  /// factorisation per shift, each used for a count and for a run.
  SolveStatus sweepUp(Index Sa, int count, Index Sb) {
    double verified = lower, previous = lower;
    int shifts = 1;
    SolveStatus st = SolveStatus::Success;
    const bool range = count == 0;
    for (;;) {
      const Index before = countFound(lower, kInf);
      const Index need = range ? (Sb - Sa) - countFound(lower, upper) : count - before;
      // Stopped: what the counts have verified, [lower, verified), is kept.
      const auto stop = [&] {
        upper = verified;
        return SolveStatus::Interrupted;
      };
      if (interrupted()) return stop();
      if (need > 0)
        run(static_cast<int>(std::min<Index>(need, range ? opt.batchSize : opt.maxNevPerRun)),
            detail::WantedSide::Above, previous - margin(previous), kInf);
      if (interrupted()) return stop();
      if (range) { // the counts at both ends check the range as soon as it is full
        const Index have = countFound(lower, upper);
        if (have == Sb - Sa) {
          log("Sturm: " + std::to_string(Sb - Sa) + " eigenvalues in [" + fmt(lower) + ", " +
              fmt(upper) + "), all found");
          return SolveStatus::Success;
        }
      }
      const Index all = countFound(lower, kInf);
      if (all == 0 || (need > 0 && all == before)) return SolveStatus::NotConverged;
      // The last count just above the count-th mode (or at the top of a range); a slice
      // boundary in a gap of the modes found above the verified point, so that the next factor
      // is not on an eigenvalue.
      double tau = range || all < count ? kInf : aboveTop(lambdaOfRank(count));
      if (tau == kInf) {
        std::vector<double> above;
        for (const Pair& p : found)
          if (p.lambda >= verified) above.push_back(p.lambda);
        if (above.empty()) return SolveStatus::NotConverged; // the run found only lower ones
        std::sort(above.begin(), above.end());
        tau = gapShift(above);
        if (range && !(tau < upper)) tau = upper;
      }
      if (!countAt(tau, shifts, st)) return st;
      const double t = op.shift();
      st = verifySlice(lower, t, op.negativeCount() - Sa, detail::WantedSide::Below);
      if (st == SolveStatus::Interrupted) return stop();
      if (st != SolveStatus::Success || (range && t >= upper)) return st;
      previous = verified;
      verified = t;
      if (!range && countFound(lower, t) >= count) {
        upper = t;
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
    for (Index c = 0; c < k; ++c) { // the shapes are held once: each vector moves in
      Pair& p = found[static_cast<std::size_t>(c)];
      res.eigenvalues(c) = p.lambda;
      res.shapes.col(c) = p.phi;
      p.phi = Eigen::VectorXd();
    }
    found.clear();
    orthogonalizeUpward(res.shapes);
    Eigen::VectorXd kx(n), mx(n);
    for (Index c = 0; c < k; ++c) {
      auto phi = res.shapes.col(c);
      const double lambda = res.eigenvalues(c);
      Index imax = 0;
      phi.cwiseAbs().maxCoeff(&imax);
      if (phi(imax) < 0.0) phi = -phi; // sign: largest component positive
      kx.noalias() = s.K_ * phi;
      mx.noalias() = s.M_ * phi;
      res.frequenciesHz(c) = frequencyHz(lambda);
      const double r = (kx - lambda * mx).norm(); // 0 / 0 when K = 0 and λ = 0: exact
      res.backwardErrors(c) =
          r > 0 ? r / ((s.normK_ + std::abs(lambda) * s.normM_) * phi.norm()) : 0.0;
    }
  }

  /// Modes found about different shifts are M-orthogonal only as far as each is accurate.
  /// Gram–Schmidt in ascending ω², in blocks, twice: each mode loses what it holds of the
  /// lower ones, which changes its K-residual by no more than that amount relative to ‖Kφ‖
  /// (a lower mode has less stiffness), and leaves the lowest modes as they are.
  void orthogonalizeUpward(Eigen::MatrixXd& Phi) const {
    const Index k = Phi.cols();
    constexpr Index band = 32;
    Eigen::MatrixXd MB, P;
    Eigen::VectorXd mx(n);
    for (Index c = 0; c < k; c += band) {
      const Index w = std::min(band, k - c);
      auto B = Phi.middleCols(c, w);
      for (int pass = 0; pass < 2; ++pass) {
        MB.noalias() = s.M_ * B;
        if (c > 0) {
          P.noalias() = Phi.leftCols(c).transpose() * MB;
          B.noalias() -= Phi.leftCols(c) * P;
        }
        for (Index j = 0; j < w; ++j) { // within the band: modified Gram–Schmidt
          for (Index q = 0; q < j; ++q) {
            mx.noalias() = s.M_ * B.col(q);
            B.col(j) -= mx.dot(B.col(j)) * B.col(q);
          }
          mx.noalias() = s.M_ * B.col(j);
          B.col(j) /= std::sqrt(B.col(j).dot(mx));
        }
      }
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

namespace {

/// The smallest kExtremePivots pivots of the first factor, ascending, and the largest.
void keepExtremePivots(std::vector<FactorPivot> pivots, RealModeResult& res) {
  if (pivots.empty()) return;
  const auto less = [](const FactorPivot& a, const FactorPivot& b) { return a.value < b.value; };
  res.largestPivot = *std::max_element(pivots.begin(), pivots.end(), less);
  const std::size_t k = std::min(pivots.size(), RealModeResult::kExtremePivots);
  std::partial_sort(pivots.begin(), pivots.begin() + static_cast<std::ptrdiff_t>(k), pivots.end(),
                    less);
  res.smallestPivots.assign(pivots.begin(), pivots.begin() + static_cast<std::ptrdiff_t>(k));
}

} // namespace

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
  const double typical = lowestScale_;
  double sigma0 = firstShift(typical, request, options_.shift);
  ss.lambdaRef = std::max(std::abs(sigma0), 1e-300);

  auto done = [&](SolveStatus st) {
    res.status = st;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (res.message.empty()) res.message = toString(st);
    ss.log("modes: " + std::to_string(res.size()) + " returned, Sturm count " +
           std::to_string(res.sturmCount) + " in [" + fmt(res.sturmLower) + ", " +
           fmt(res.sturmUpper) + "): " + res.message);
    return res;
  };
  auto failed = [&](double sigma, FactorStatus fs) {
    res.message = "factorisation at sigma = " + fmt(sigma) + ": " + toString(fs);
    return done(SolveStatus::FactorizationFailed);
  };

  // A range is counted at its top first; the sweep then starts from its bottom.
  Index Sb = 0;
  if (request.kind != Kind::Lowest) {
    const double b = omegaSquared(request.upperHz);
    if (const FactorStatus fs = ss.factor(b, FactorKind::LDLt); fs != FactorStatus::Success)
      return failed(b, fs);
    ss.upper = op_.shift();
    Sb = op_.negativeCount();
  }
  Index Sa = 0;
  if (request.kind == Kind::Band && request.lowerHz > 0.0) {
    const double a = omegaSquared(request.lowerHz);
    ss.lambdaRef = std::max(ss.lambdaRef, a);
    if (const FactorStatus fs = ss.factor(a, FactorKind::LDLt); fs != FactorStatus::Success)
      return failed(a, fs);
    Sa = op_.negativeCount();
  } else {
    // Every eigenvalue above −∞ is wanted: step σ₀ down while its Sturm count is not zero (a
    // positive user shift, or negative eigenvalues of a buckled K).
    FactorStatus fs = ss.factor(sigma0, FactorKind::Auto);
    for (int down = 0; fs == FactorStatus::Success && op_.negativeCount() > 0 && down < 6; ++down) {
      sigma0 = std::min(sigma0, 0.0) * 10.0 - typical;
      fs = ss.factor(sigma0, FactorKind::Auto); // LLᵀ if now below the spectrum, else LDLᵀ
    }
    if (fs != FactorStatus::Success) return failed(sigma0, fs);
    keepExtremePivots(op_.pivots(), res);
    if (op_.negativeCount() > 0) {
      res.message = std::to_string(op_.negativeCount()) +
                    " eigenvalue(s) below omega^2 = " + fmt(op_.shift()) +
                    ": K is not positive semi-definite";
      return done(SolveStatus::IndefiniteStiffness);
    }
  }
  ss.lower = op_.shift();
  SolveStatus st = ss.sweepUp(Sa, request.kind == Kind::Lowest ? request.count : 0, Sb);
  res.sturmLower = ss.lower;
  res.sturmUpper = ss.upper;
  if (st == SolveStatus::MissingModes && ss.anyNotConverged) st = SolveStatus::NotConverged;
  // Found modes are kept (and returned) whatever the outcome; the count tells what is missing.
  std::erase_if(ss.found, [&](const Pair& p) { return p.lambda >= ss.upper; });
  if (st == SolveStatus::Success) {
    res.sturmCount = static_cast<Index>(ss.found.size());
    if (request.kind == Kind::Lowest) {
      // The lowest `count` modes plus any that complete a repeated last eigenvalue. Every
      // eigenvalue below `upper` is found, so the count below the new top is the modes kept.
      std::sort(ss.found.begin(), ss.found.end(),
                [](const Pair& a, const Pair& b) { return a.lambda < b.lambda; });
      const double top = std::min(ss.upper, ss.aboveTop(ss.found[request.count - 1].lambda));
      ss.found.resize(static_cast<std::size_t>(ss.countFound(ss.lower, top)));
      res.sturmCount = static_cast<Index>(ss.found.size());
      res.sturmUpper = top;
    }
  }
  if (st == SolveStatus::Interrupted) res.sturmCount = static_cast<Index>(ss.found.size());
  ss.finish();
  if (st == SolveStatus::Success)
    res.message = std::to_string(res.size()) + " modes, Sturm count verified";
  else if (st == SolveStatus::Interrupted)
    res.message = "interrupted: " + std::to_string(res.size()) +
                  " modes below omega^2 = " + fmt(res.sturmUpper) +
                  ", Sturm count verified; none above";
  else if (res.message.empty())
    res.message = std::to_string(res.size()) + " modes found; " + toString(st);
  return done(st);
}

double omegaSquared(double hz) {
  return std::pow(2.0 * std::numbers::pi * hz, 2);
}

double frequencyHz(double omegaSquared) {
  return std::copysign(std::sqrt(std::abs(omegaSquared)), omegaSquared) / (2.0 * std::numbers::pi);
}

double lowestModeScale(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M) {
  double quotient = kInf;
  for (Index j = 0; j < K.rows(); ++j) {
    const double m = M.coeff(j, j), k = K.coeff(j, j);
    if (m > 0.0 && k > 0.0) quotient = std::min(quotient, k / m);
  }
  return 1e-8 * (std::isfinite(quotient) ? quotient : 1.0);
}

double firstShift(double scale, const ModeRequest& request, std::optional<double> userShift) {
  if (userShift) return *userShift;
  if (request.kind == ModeRequest::Kind::Lowest) return -scale;
  return -std::min(scale, omegaSquared(request.upperHz));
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
