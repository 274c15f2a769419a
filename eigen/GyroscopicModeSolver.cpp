#include "eigen/GyroscopicModeSolver.hpp"

#include "eigen/EigenError.hpp"
#include "eigen/detail/ArnoldiRun.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

namespace flexdyn::eig {

namespace {

using Index = Eigen::Index;
using C = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Index kDenseLimit = 600; // DOFs up to which a request for every pair is solved densely

using Clock = std::chrono::steady_clock;

std::string seconds(Clock::time_point t0) {
  std::ostringstream s;
  s.precision(3);
  s << std::chrono::duration<double>(Clock::now() - t0).count();
  return s.str();
}

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

double toOmega(double hz) {
  return 2.0 * std::numbers::pi * hz;
}

/// The mode fields of `from` into `to` (its status, counts and statistics kept).
void takeModes(GyroscopicModeResult& to, GyroscopicModeResult& from) {
  to.omega = std::move(from.omega);
  to.frequenciesHz = std::move(from.frequenciesHz);
  to.eigenvalues = std::move(from.eigenvalues);
  to.shapes = std::move(from.shapes);
  to.leftShapes = std::move(from.leftShapes);
  to.backwardErrors = std::move(from.backwardErrors);
  to.signature = std::move(from.signature);
  to.negativeSignatureCount = (to.signature.array() < 0).count();
  to.unstableCount = (to.signature.array() == 0).count();
}

/// Columns `keep` of the mode fields of r.
void selectModes(GyroscopicModeResult& r, const std::vector<Index>& keep) {
  const Index k = static_cast<Index>(keep.size()), n = r.shapes.rows();
  GyroscopicModeResult s;
  s.omega.resize(k);
  s.frequenciesHz.resize(k);
  s.eigenvalues.resize(k);
  s.shapes.resize(n, k);
  s.leftShapes.resize(n, k);
  s.backwardErrors.resize(k);
  s.signature.resize(k);
  for (Index q = 0; q < k; ++q) {
    const Index j = keep[q];
    s.omega(q) = r.omega(j);
    s.frequenciesHz(q) = r.frequenciesHz(j);
    s.eigenvalues(q) = r.eigenvalues(j);
    s.shapes.col(q) = r.shapes.col(j);
    s.leftShapes.col(q) = r.leftShapes.col(j);
    s.backwardErrors(q) = r.backwardErrors(j);
    s.signature(q) = r.signature(j);
  }
  takeModes(r, s);
}

} // namespace

GyroscopicModeSolver::GyroscopicModeSolver(const SparseMatrix& K, const SparseMatrix& G,
                                           const SparseMatrix& M, GyroscopicModeOptions options)
    : K_(K), G_(G), M_(M), options_(std::move(options)), op_(K_, M_, options_.factor) {
  if (G.rows() != K.rows() || G.cols() != K.cols())
    throw EigenArgumentError("GyroscopicModeSolver: G is " + std::to_string(G.rows()) + "x" +
                             std::to_string(G.cols()) + ", K is " + std::to_string(K.rows()) + "x" +
                             std::to_string(K.cols()));
  K_.makeCompressed();
  G_.makeCompressed();
  M_.makeCompressed();
  const auto defect = [](const SparseMatrix& A, double sign) {
    const SparseMatrix At = A.transpose();
    const double d = (A - sign * At).norm(), s = A.norm();
    return !std::isfinite(d) || d > 1e-10 * s;
  };
  if (defect(K_, 1.0) || defect(M_, 1.0))
    throw EigenArgumentError(
        "GyroscopicModeSolver: K and M must be symmetric with both triangles stored");
  if (defect(G_, -1.0))
    throw EigenArgumentError(
        "GyroscopicModeSolver: G must be skew-symmetric (G = -G^T) with both triangles stored");
}

GyroscopicModeSolver::~GyroscopicModeSolver() = default;

/// State of one solve(): held modes, the deflated companion operator, counters.
struct GyroscopicSession {
  GyroscopicModeSolver& s;
  GyroscopicModeResult& res;
  const GyroscopicModeOptions& opt;
  const Index n, N;
  int runIndex = 0;
  std::vector<GyroscopicCandidate> held;
  // Operator buffers (no allocation inside the Arnoldi loop).
  Eigen::VectorXd rhs, sol;
  // Oblique (Wielandt) deflation of the held pairs: OP' = OP − Σ θ_j z_j r_jᵀ / (r_jᵀ z_j) + c.c.
  // z_j = [x; s x] (right), r_j = [−K y/s; M y] (left state vector times B, y_jᵀQ(s_j) = 0).
  Eigen::MatrixXd Zr, Zi, Rr, Ri;
  Eigen::VectorXd fr, fi, cr, ci, dr, di;

  GyroscopicSession(GyroscopicModeSolver& solver, GyroscopicModeResult& result)
      : s(solver), res(result), opt(solver.options_), n(solver.K_.rows()), N(2 * n), rhs(n),
        sol(n) {}

  void log(const std::string& t) const {
    if (opt.progress) opt.progress(t);
  }

  /// y = OP x = [−K⁻¹(M v + G u); u], x = [u; v].
  void apply(const double* x, double* y) {
    using CMap = Eigen::Map<const Eigen::VectorXd>;
    const CMap u(x, n), v(x + n, n);
    rhs.noalias() = s.M_ * v;
    rhs.noalias() += s.G_ * u;
    s.op_.performOp(rhs.data(), sol.data());
    Eigen::Map<Eigen::VectorXd>(y, n) = -sol;
    Eigen::Map<Eigen::VectorXd>(y + n, n) = u;
    ++res.operatorApplications;
  }

  void applyDeflated(const double* x, double* y) {
    apply(x, y);
    if (Zr.cols() == 0) return;
    const Eigen::Map<const Eigen::VectorXd> xv(x, N);
    Eigen::Map<Eigen::VectorXd> yv(y, N);
    cr.noalias() = Rr.transpose() * xv;
    ci.noalias() = Ri.transpose() * xv;
    dr = fr.cwiseProduct(cr) - fi.cwiseProduct(ci);
    di = fr.cwiseProduct(ci) + fi.cwiseProduct(cr);
    yv.noalias() -= Zr * dr;
    yv.noalias() += Zi * di;
  }

  void buildDeflation() {
    const Index h = static_cast<Index>(held.size());
    Zr.resize(N, h);
    Zi.resize(N, h);
    Rr.resize(N, h);
    Ri.resize(N, h);
    fr.resize(h);
    fi.resize(h);
    cr.resize(h);
    ci.resize(h);
    dr.resize(h);
    di.resize(h);
    for (Index j = 0; j < h; ++j) {
      const GyroscopicCandidate& m = held[j];
      const C sj = m.s;
      const Eigen::VectorXcd& x = m.x;
      const Eigen::VectorXcd y =
          m.partner.size() == n ? m.partner : Eigen::VectorXcd(x.conjugate());
      Eigen::VectorXcd z(N), r(N);
      z << x, sj * x;
      r << -(s.K_ * y) / sj, s.M_ * y;
      const C theta = 1.0 / sj;
      const double weight = sj.imag() == 0.0 ? 1.0 : 2.0; // a complex pair: the conjugate too
      const C f = weight * theta / r.conjugate().dot(z);
      Zr.col(j) = z.real();
      Zi.col(j) = z.imag();
      Rr.col(j) = r.real();
      Ri.col(j) = r.imag();
      fr(j) = f.real();
      fi(j) = f.imag();
    }
  }

  Eigen::VectorXd startVector() {
    std::mt19937_64 rng(opt.seed + static_cast<std::uint64_t>(runIndex));
    std::normal_distribution<double> g;
    Eigen::VectorXd v(N), w(N);
    for (Index i = 0; i < N; ++i) v(i) = g(rng);
    // Two applications: into range(OP²), away from the null(M) (infinite-s) Jordan chains.
    applyDeflated(v.data(), w.data());
    applyDeflated(w.data(), v.data());
    return v / v.norm();
  }

  /// Y = OP X for the columns of X (N × m): one block solve with the factor of K.
  void applyBlock(const Eigen::MatrixXd& X, Eigen::MatrixXd& Y) {
    const Index m = X.cols();
    Eigen::MatrixXd R = s.M_ * X.bottomRows(n);
    R.noalias() += s.G_ * X.topRows(n);
    Eigen::MatrixXd S(n, m);
    s.op_.performOp(R.data(), S.data(), m);
    Y.resize(N, m);
    Y.topRows(n) = -S;
    Y.bottomRows(n) = X.topRows(n);
    res.operatorApplications += static_cast<int>(m);
  }

  /// x parts of OP² z_j / θ_j² (complex z, real OP): removes the null(M) part of the Ritz
  /// vectors, all of them in two block applications (real and imaginary parts as columns).
  std::vector<Eigen::VectorXcd> purify(const Eigen::MatrixXcd& Z, const std::vector<C>& theta) {
    const Index k = Z.cols();
    std::vector<Eigen::VectorXcd> x;
    if (k == 0) return x;
    Eigen::MatrixXd A(N, 2 * k), B;
    for (Index j = 0; j < k; ++j) {
      A.col(2 * j) = Z.col(j).real();
      A.col(2 * j + 1) = Z.col(j).imag();
    }
    applyBlock(A, B);
    applyBlock(B, A);
    for (Index j = 0; j < k; ++j)
      x.push_back((A.col(2 * j).head(n).cast<C>() + C(0, 1) * A.col(2 * j + 1).head(n).cast<C>()) /
                  (theta[j] * theta[j]));
    return x;
  }

  /// One deflated Arnoldi run for `pairs` more pairs; new candidates merged into `held`.
  /// Returns the number of new pairs, −1 on an ARPACK error.
  std::string failure; // why run() returned -1

  int run(int pairs, double basisFactor) {
    const int finiteDim =
        static_cast<int>(std::min<Index>(N, 2 * (s.M_.diagonal().array() > 0).count()));
    const int remaining = std::max(finiteDim - 2 * static_cast<int>(held.size()), 2);
    const int cap = static_cast<int>(N) - 2;
    int nev = std::clamp(2 * pairs + 2, 1, std::max(1, std::min(cap, remaining)));
    const int ncv =
        std::min<int>(static_cast<int>(N),
                      std::max(static_cast<int>(std::ceil(basisFactor * nev)) + 1, nev + 20));
    nev = std::min(nev, ncv - 2);
    if (nev < 1) {
      failure = "no room for an Arnoldi basis: " + std::to_string(N) +
                " first-order DOFs, ncv = " + std::to_string(ncv);
      return -1;
    }
    buildDeflation();
    const Eigen::VectorXd start = startVector();
    const detail::RealOperator opFn = [this](const double* x, double* y) { applyDeflated(x, y); };
    const auto t0 = Clock::now();
    const detail::ArnoldiRun ar =
        detail::runArnoldi(N, opFn, nev, ncv, opt.tolerance, opt.maxIterations, start);
    ++runIndex;
    ++res.arnoldiRuns;
    log("Arnoldi run " + std::to_string(runIndex) + ": nev = " + std::to_string(nev) +
        ", ncv = " + std::to_string(ncv) + ", " + std::to_string(ar.converged) +
        " converged, info = " + std::to_string(ar.info) + ", " +
        std::to_string(ar.operatorApplications) + " applications, " + seconds(t0) + " s");
    if (ar.info < 0 || ar.extractInfo < 0) {
      failure = detail::arpackFailure(ar, nev, ncv);
      return -1;
    }
    const auto t1 = Clock::now();
    const double thetaMax = ar.converged > 0 ? ar.eigenvalues.cwiseAbs().maxCoeff() : 0.0;
    std::vector<GyroscopicCandidate> fresh;
    std::vector<C> sAll, thetas;
    std::vector<Index> cols;
    for (int j = 0; j < ar.converged; ++j) {
      const C th = ar.eigenvalues(j);
      if (!(std::abs(th) > 1e-10 * thetaMax) || th.imag() > 0.0) continue; // Im s ≥ 0 only
      cols.push_back(j);
      thetas.push_back(th);
      sAll.push_back(1.0 / th);
    }
    Eigen::MatrixXcd Z(N, static_cast<Index>(cols.size()));
    for (std::size_t q = 0; q < cols.size(); ++q)
      Z.col(static_cast<Index>(q)) = ar.vectors.col(cols[q]);
    const std::vector<Eigen::VectorXcd> xAll = purify(Z, thetas);
    Z.resize(0, 0);
    for (std::size_t j = 0; j < sAll.size(); ++j) {
      GyroscopicCandidate c{sAll[j], xAll[j], {}};
      // Partner −s̄ (its conjugate is the right vector at −s: the left vector of s).
      for (std::size_t p = 0; p < sAll.size(); ++p)
        if (std::abs(sAll[p] + std::conj(sAll[j])) <= 1e-6 * std::abs(sAll[j]))
          c.partner = xAll[p].conjugate();
      fresh.push_back(std::move(c));
    }
    const std::size_t before = held.size();
    std::vector<GyroscopicCandidate> all = held;
    for (auto& c : fresh) all.push_back(std::move(c));
    GyroscopicModeResult tmp;
    finishGyroscopicModes(s.K_, s.G_, s.M_, std::move(all), tmp, opt.clusterTolerance,
                          opt.realPartTolerance);
    held.clear();
    for (Index q = 0; q < tmp.size(); ++q) {
      if (tmp.backwardErrors(q) > 1e-6) continue; // not an eigenpair (a stray Ritz vector)
      GyroscopicCandidate c{tmp.eigenvalues(q), tmp.shapes.col(q), {}};
      if (tmp.signature(q) == 0) c.partner = tmp.leftShapes.col(q);
      held.push_back(std::move(c));
    }
    log("refinement (purification, Rayleigh quotients, Rayleigh-Ritz): " +
        std::to_string(held.size()) + " pairs held, " + seconds(t1) + " s");
    return static_cast<int>(held.size()) - static_cast<int>(before);
  }

  Index heldBelow(double w) const {
    return std::count_if(held.begin(), held.end(), [&](const auto& c) { return c.s.imag() < w; });
  }

  double topOmega() const {
    double t = 0.0;
    for (const auto& c : held) t = std::max(t, c.s.imag());
    return t;
  }

  Index count(double w) {
    const auto t0 = Clock::now();
    if (!s.inertia_) s.inertia_ = std::make_unique<GyroscopicInertia>(s.K_, s.G_, s.M_, opt.factor);
    const int f0 = s.inertia_->factorizations();
    const Index c = s.inertia_->negativeCount(w);
    res.factorizations += s.inertia_->factorizations() - f0;
    log("inertia of H(omega) at omega = " + fmt(s.inertia_->omegaUsed()) + ": " +
        (c >= 0 ? std::to_string(c) + " frequencies below" : std::string("failed")) + ", " +
        seconds(t0) + " s (2n = " + std::to_string(N) + " LDLt, " +
        fmt(s.inertia_->factorEntries()) + " factor entries; ordering and analysis " +
        fmt(s.inertia_->analyseSeconds()) + " s)");
    return c;
  }
};

GyroscopicModeResult GyroscopicModeSolver::solve(const ModeRequest& request) {
  using Kind = ModeRequest::Kind;
  if (request.kind == Kind::Lowest && request.count < 1)
    throw EigenArgumentError("GyroscopicModeSolver: count must be at least 1");
  if (request.kind == Kind::BelowFrequency && !(request.upperHz > 0.0))
    throw EigenArgumentError("GyroscopicModeSolver: the frequency limit must be positive");
  if (request.kind == Kind::Band && !(request.lowerHz >= 0.0 && request.upperHz > request.lowerHz))
    throw EigenArgumentError("GyroscopicModeSolver: band needs 0 <= f1 < f2");
  const auto t0 = std::chrono::steady_clock::now();
  GyroscopicModeResult res;
  GyroscopicSession ss(*this, res);
  auto finish = [&](SolveStatus st, const std::string& msg) {
    res.status = st;
    res.message = msg;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };

  // Q(0) = K: LLᵀ when K is positive definite, LDLᵀ (inertia p) otherwise.
  const FactorStatus fs = op_.setShift(0.0);
  ++res.factorizations;
  if (fs != FactorStatus::Success || op_.perturbations() > 0)
    return finish(SolveStatus::FactorizationFailed,
                  fs != FactorStatus::Success
                      ? std::string("K could not be factorised: ") + toString(fs)
                      : std::string("K is singular (s = 0 is an eigenvalue: rigid-body or "
                                    "mechanism modes); constrain them"));
  res.stiffnessNegatives = op_.negativeCount();
  const bool definite = res.stiffnessNegatives == 0;
  {
    std::ostringstream m;
    m.precision(3);
    m << "factor K: " << toString(op_.factorKind()) << ", " << res.stiffnessNegatives
      << " negative eigenvalues, nnz(L) " << op_.factorNonzeros() << ", analysis "
      << op_.analyseSeconds() << " s, factorisation " << op_.lastFactorSeconds() << " s";
    ss.log(m.str());
  }

  // (Nearly) every pair of a small model: ARPACK needs nev + 1 < dim(OP), so the dense state
  // form takes the request, checked by the same count.
  Index withMass = 0;
  for (Index i = 0; i < M_.rows(); ++i) withMass += M_.coeff(i, i) > 0;
  if (definite && request.kind == Kind::Lowest && K_.rows() <= kDenseLimit &&
      request.count + 2 >= withMass) {
    GyroscopicModeResult dense =
        denseGyroscopicModes(Eigen::MatrixXd(K_), Eigen::MatrixXd(G_), Eigen::MatrixXd(M_));
    if (!dense.ok()) return finish(dense.status, "dense state form: " + dense.message);
    std::vector<Index> keep;
    for (Index q = 0; q < std::min<Index>(request.count, dense.size()); ++q) keep.push_back(q);
    selectModes(dense, keep);
    takeModes(res, dense);
    if (res.size() == 0) return finish(SolveStatus::Success, "dense state form: no finite pair");
    res.sturmOmega = res.omega(res.size() - 1) * (1.0 + options_.sturmMargin);
    res.sturmCount = ss.count(res.sturmOmega);
    if (res.sturmCount != res.size())
      return finish(SolveStatus::SturmMismatch, "dense state form: " + std::to_string(res.size()) +
                                                    " pairs below omega = " + fmt(res.sturmOmega) +
                                                    ", the inertia counts " +
                                                    std::to_string(res.sturmCount));
    return finish(SolveStatus::Success, "dense state form: every pair of the " +
                                            std::to_string(withMass) +
                                            " DOFs with mass, Sturm count verified");
  }

  const double wLow = request.kind == Kind::Band ? toOmega(request.lowerHz) : 0.0;
  const double wMax = request.kind == Kind::Lowest ? kInf : toOmega(request.upperHz);
  Index target = request.kind == Kind::Lowest ? request.count : -1;
  if (request.kind != Kind::Lowest) {
    if (definite) {
      target = ss.count(wMax);
      res.sturmCount = target;
      res.sturmOmega = wMax;
      if (target < 0)
        return finish(SolveStatus::FactorizationFailed, "H(omega_max) could not be factorised");
    } else {
      target = 10;
    }
  }
  bool complete = target == 0;
  double basis = 2.0;
  int stalls = 0;
  double checkOmega = 0.0;
  Index checkCount = -1;
  while (!complete && res.arnoldiRuns < options_.maxRuns) {
    const Index have =
        request.kind == Kind::Lowest ? static_cast<Index>(ss.held.size()) : ss.heldBelow(wMax);
    const int fresh = ss.run(static_cast<int>(std::max<Index>(target - have, 1)), basis);
    if (fresh < 0) return finish(SolveStatus::ArpackError, ss.failure);
    if (fresh == 0) {
      basis *= 2.0; // nothing new: larger basis, fresh start vector
      if (++stalls > 2) break;
    }
    std::sort(ss.held.begin(), ss.held.end(),
              [](const auto& a, const auto& b) { return a.s.imag() < b.s.imag(); });
    if (request.kind == Kind::Lowest) {
      if (static_cast<Index>(ss.held.size()) < target) continue;
      if (!definite) {
        complete = true;
        break;
      }
      checkOmega = ss.held[target - 1].s.imag() * (1.0 + options_.sturmMargin);
      checkCount = ss.count(checkOmega);
      if (checkCount < 0)
        return finish(SolveStatus::FactorizationFailed, "H(omega) could not be factorised");
      const Index below = ss.heldBelow(checkOmega);
      if (checkCount == below)
        complete = true;
      else if (checkCount > below)
        target = checkCount; // a missing or repeated pair: fetch it
      else
        break; // more than the count allows
    } else if (definite) {
      checkOmega = wMax;
      checkCount = target;
      complete = ss.heldBelow(wMax) >= target;
    } else {
      if (ss.topOmega() >= wMax)
        complete = true;
      else
        target = 2 * static_cast<Index>(ss.held.size()) + 2;
    }
  }

  // Result: modes of the request; Sturm bookkeeping.
  GyroscopicModeResult modes;
  finishGyroscopicModes(K_, G_, M_, ss.held, modes, options_.clusterTolerance,
                        options_.realPartTolerance);
  std::vector<Index> keep;
  for (Index q = 0; q < modes.size(); ++q) {
    const double w = modes.omega(q);
    const bool in = request.kind == Kind::Lowest
                        ? (definite ? w < checkOmega || checkCount < 0 : q < request.count)
                        : (w >= wLow && w < wMax);
    if (in) keep.push_back(q);
  }
  selectModes(modes, keep);
  takeModes(res, modes);
  if (checkCount >= 0) {
    res.sturmCount = checkCount;
    res.sturmOmega = checkOmega;
  }
  if (!definite) {
    // Count with K indefinite: p + downward − upward crossings; reported, proves nothing.
    const double w = res.size() > 0 ? res.omega.maxCoeff() * (1.0 + options_.sturmMargin) : wMax;
    if (std::isfinite(w) && w > 0.0) {
      res.sturmOmega = w;
      res.sturmCount = ss.count(w);
    }
    std::ostringstream m;
    m << "K is indefinite with " << res.stiffnessNegatives
      << " negative eigenvalues: " << res.size() << " pairs, " << res.unstableCount
      << " with a real part (divergence/flutter), " << res.negativeSignatureCount
      << " of negative signature; the count " << res.sturmCount << " of H(" << fmt(res.sturmOmega)
      << ") is p + downward - upward crossings, no completeness proof";
    return finish(SolveStatus::IndefiniteStiffness, m.str());
  }
  if (!complete) {
    std::ostringstream m;
    const Index below =
        checkCount >= 0 ? ss.heldBelow(checkOmega) : static_cast<Index>(ss.held.size());
    if (checkCount >= 0 && below > checkCount)
      return finish(SolveStatus::SturmMismatch,
                    std::to_string(below) + " pairs found below omega = " + fmt(checkOmega) +
                        " but the Sturm count is " + std::to_string(checkCount));
    m << "Sturm count " << checkCount << " below omega = " << fmt(checkOmega) << ", " << below
      << " pairs found after " << res.arnoldiRuns << " Arnoldi runs (limit " << options_.maxRuns
      << ")";
    return finish(SolveStatus::MissingModes, m.str());
  }
  std::ostringstream m;
  m << res.size() << " gyroscopic pairs, Sturm count " << res.sturmCount
    << " below omega = " << fmt(res.sturmOmega) << " agrees; " << res.arnoldiRuns
    << " Arnoldi runs, " << res.operatorApplications << " operator applications";
  return finish(SolveStatus::Success, m.str());
}

} // namespace flexdyn::eig
