#include "eigen/ShiftInvertOperator.hpp"

#include "eigen/EigenError.hpp"
#include "eigen/detail/MumpsLdlt.hpp"

#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace flexdyn::eig {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

} // namespace

const char* toString(FactorStatus status) {
  switch (status) {
  case FactorStatus::Success:
    return "success";
  case FactorStatus::NotPositiveDefinite:
    return "not positive definite";
  case FactorStatus::SingularShift:
    return "singular (shift on an eigenvalue)";
  case FactorStatus::NonFinite:
    return "non-finite entries";
  case FactorStatus::OutOfMemory:
    return "out of memory";
  case FactorStatus::Failed:
    return "factorisation failure";
  case FactorStatus::NotFactorized:
    return "not factorised";
  }
  return "unknown";
}

const char* toString(FactorKind kind) {
  switch (kind) {
  case FactorKind::Auto:
    return "auto";
  case FactorKind::Cholesky:
    return "supernodal LLt";
  case FactorKind::LDLt:
    return "multifrontal LDLt (MUMPS)";
  }
  return "unknown";
}

struct ShiftInvertOperator::Impl {
  using Long = SuiteSparse_long;

  ShiftInvertOptions options;
  Long n = 0;
  cholmod_common common{};
  cholmod_sparse* A = nullptr; // upper triangle of K − σM on the union pattern (stype = 1)
  std::vector<double> kValues; // K on A's pattern
  std::vector<double> mValues; // M on A's pattern
  std::vector<Long> diagonal;  // position of A_jj in A->x (−1 if structurally absent)
  cholmod_factor* cholesky = nullptr;       // supernodal symbolic/numeric LLᵀ
  std::unique_ptr<detail::MumpsLdlt> mumps; // indefinite LDLᵀ, built on first use
  bool ready = false;                       // the factor of `kind` is valid
  cholmod_dense* rhs = nullptr;
  cholmod_dense* solution = nullptr;
  cholmod_dense* workY = nullptr;
  cholmod_dense* workE = nullptr;
  cholmod_dense* blockRhs = nullptr; // block solves (several right-hand sides)
  cholmod_dense* blockSolution = nullptr;
  cholmod_dense* blockY = nullptr;
  cholmod_dense* blockE = nullptr;
  double spectralScale = 1.0; // small eigenvalue scale for perturbing σ = 0
  FactorStatus status = FactorStatus::NotFactorized;
  FactorKind kind = FactorKind::Cholesky;
  double sigma = 0.0;
  double requested = 0.0;
  int perturbations = 0;
  int factorizations = 0;
  Inertia inertia;
  double cholmodNonzeros = 0.0; // nnz(L) from the symbolic analysis
  double analyseSeconds = 0.0;
  double factorSeconds = 0.0;

  Impl(const SparseMatrix& K, const SparseMatrix& M, const ShiftInvertOptions& opts);
  ~Impl();
  void buildPattern(const SparseMatrix& K, const SparseMatrix& M);
  bool assemble(double s); // A = K − sM; false if non-finite
  double maxAbsDiagonal() const;
  FactorStatus statusFromCommon() const;
  FactorStatus factorCholesky();
  FactorStatus factorLDLt();
};

ShiftInvertOperator::Impl::Impl(const SparseMatrix& K, const SparseMatrix& M,
                                const ShiftInvertOptions& opts)
    : options(opts) {
  if (K.rows() != K.cols() || M.rows() != M.cols() || K.rows() != M.rows())
    throw EigenArgumentError("ShiftInvertOperator: K is " + std::to_string(K.rows()) + "x" +
                             std::to_string(K.cols()) + ", M is " + std::to_string(M.rows()) + "x" +
                             std::to_string(M.cols()) + "; both must be square, same size");
  if (K.rows() == 0) throw EigenArgumentError("ShiftInvertOperator: empty matrices");
  n = static_cast<Long>(K.rows());

  const auto t0 = Clock::now();
  cholmod_l_start(&common);
  common.print = 0;                       // failures are reported through FactorStatus, not printed
  common.supernodal = CHOLMOD_SUPERNODAL; // BLAS-3 supernodal LLᵀ for the SPD shifts
  buildPattern(K, M);

  // Symbolic analysis once: fill-reducing ordering (AMD, METIS when it pays) + supernodes.
  cholesky = cholmod_l_analyze(A, &common);
  if (!cholesky || common.status < CHOLMOD_OK) {
    const bool oom = common.status == CHOLMOD_OUT_OF_MEMORY;
    cholmod_l_free_sparse(&A, &common);
    cholmod_l_finish(&common);
    throw EigenArgumentError(std::string("ShiftInvertOperator: CHOLMOD analysis failed") +
                             (oom ? " (out of memory)" : ""));
  }
  const auto* colCount = static_cast<const Long*>(cholesky->ColCount);
  for (Long j = 0; j < n; ++j) cholmodNonzeros += static_cast<double>(colCount[j]);
  rhs = cholmod_l_zeros(n, 1, CHOLMOD_REAL, &common);
  solution = cholmod_l_zeros(n, 1, CHOLMOD_REAL, &common);
  analyseSeconds = secondsSince(t0);
}

ShiftInvertOperator::Impl::~Impl() {
  cholmod_l_free_dense(&rhs, &common);
  cholmod_l_free_dense(&solution, &common);
  cholmod_l_free_dense(&workY, &common);
  cholmod_l_free_dense(&workE, &common);
  cholmod_l_free_dense(&blockRhs, &common);
  cholmod_l_free_dense(&blockSolution, &common);
  cholmod_l_free_dense(&blockY, &common);
  cholmod_l_free_dense(&blockE, &common);
  cholmod_l_free_factor(&cholesky, &common);
  mumps.reset();
  cholmod_l_free_sparse(&A, &common);
  cholmod_l_finish(&common);
}

void ShiftInvertOperator::Impl::buildPattern(const SparseMatrix& K, const SparseMatrix& M) {
  // Column-wise union of triu(K) and triu(M): marker/position scatter, then sort each column.
  std::vector<Long> colPtr(n + 1, 0);
  std::vector<Long> rowIdx;
  std::vector<double> kv, mv;
  rowIdx.reserve(K.nonZeros() / 2 + M.nonZeros() / 2 + n);
  std::vector<Long> mark(n, -1), pos(n, 0);
  std::vector<Long> order;
  diagonal.assign(n, -1);
  for (Long j = 0; j < n; ++j) {
    const Long start = static_cast<Long>(rowIdx.size());
    auto scatter = [&](const SparseMatrix& S, bool isK) {
      for (SparseMatrix::InnerIterator it(S, j); it; ++it) {
        const Long i = it.row();
        if (i > j) continue;
        if (mark[i] != j) {
          mark[i] = j;
          pos[i] = static_cast<Long>(rowIdx.size());
          rowIdx.push_back(i);
          kv.push_back(0.0);
          mv.push_back(0.0);
        }
        (isK ? kv : mv)[pos[i]] += it.value();
      }
    };
    scatter(K, true);
    scatter(M, false);
    const Long end = static_cast<Long>(rowIdx.size());
    order.resize(end - start);
    std::iota(order.begin(), order.end(), start);
    std::sort(order.begin(), order.end(), [&](Long a, Long b) { return rowIdx[a] < rowIdx[b]; });
    std::vector<Long> ri(order.size());
    std::vector<double> kk(order.size()), mm(order.size());
    for (std::size_t q = 0; q < order.size(); ++q) {
      ri[q] = rowIdx[order[q]];
      kk[q] = kv[order[q]];
      mm[q] = mv[order[q]];
    }
    std::copy(ri.begin(), ri.end(), rowIdx.begin() + start);
    std::copy(kk.begin(), kk.end(), kv.begin() + start);
    std::copy(mm.begin(), mm.end(), mv.begin() + start);
    if (end > start && rowIdx[end - 1] == j) diagonal[j] = end - 1;
    colPtr[j + 1] = end;
  }
  const Long nnz = colPtr[n];
  A = cholmod_l_allocate_sparse(n, n, nnz, true, true, 1, CHOLMOD_REAL, &common);
  if (!A) throw EigenArgumentError("ShiftInvertOperator: out of memory for K - sigma M");
  std::copy(colPtr.begin(), colPtr.end(), static_cast<Long*>(A->p));
  std::copy(rowIdx.begin(), rowIdx.end(), static_cast<Long*>(A->i));
  kValues = std::move(kv);
  mValues = std::move(mv);

  // Spectral scale for perturbing σ = 0: Rayleigh quotients e_iᵀKe_i / e_iᵀMe_i bound the lowest
  // eigenvalue from above; the lowest elastic modes of a fine mesh sit many decades lower.
  double qmin = std::numeric_limits<double>::infinity();
  for (Long j = 0; j < n; ++j) {
    if (diagonal[j] < 0) continue;
    const double m = mValues[diagonal[j]], k = kValues[diagonal[j]];
    if (m > 0.0 && k > 0.0) qmin = std::min(qmin, k / m);
  }
  spectralScale = std::isfinite(qmin) ? 1e-8 * qmin : 1.0;
}

bool ShiftInvertOperator::Impl::assemble(double s) {
  auto* x = static_cast<double*>(A->x);
  bool finite = true;
  for (std::size_t q = 0; q < kValues.size(); ++q) {
    x[q] = kValues[q] - s * mValues[q]; // A(σ) = K − σM
    finite = finite && std::isfinite(x[q]);
  }
  return finite;
}

double ShiftInvertOperator::Impl::maxAbsDiagonal() const {
  const auto* x = static_cast<const double*>(A->x);
  double d = 0.0;
  for (Long j = 0; j < n; ++j)
    if (diagonal[j] >= 0) d = std::max(d, std::abs(x[diagonal[j]]));
  return d;
}

FactorStatus ShiftInvertOperator::Impl::statusFromCommon() const {
  if (common.status == CHOLMOD_OUT_OF_MEMORY) return FactorStatus::OutOfMemory;
  if (common.status < CHOLMOD_OK) return FactorStatus::Failed;
  return FactorStatus::Success;
}

FactorStatus ShiftInvertOperator::Impl::factorCholesky() {
  common.status = CHOLMOD_OK;
  cholmod_l_factorize(A, cholesky, &common);
  ++factorizations;
  if (const auto st = statusFromCommon(); st != FactorStatus::Success) return st;
  if (cholesky->minor < static_cast<std::size_t>(n)) return FactorStatus::NotPositiveDefinite;
  if (mumps) mumps->releaseFactors();      // one numeric factor in memory at a time
  inertia = {0, 0, static_cast<Index>(n)}; // LLᵀ exists ⇔ K − σM SPD ⇔ σ below the spectrum
  kind = FactorKind::Cholesky;
  ready = true;
  return FactorStatus::Success;
}

FactorStatus ShiftInvertOperator::Impl::factorLDLt() {
  // Free the numeric LLᵀ (keep its symbolic analysis): one numeric factor at a time.
  if (cholesky->xtype != CHOLMOD_PATTERN) {
    cholmod_l_change_factor(CHOLMOD_PATTERN, true, true, true, true, cholesky, &common);
    if (common.status < CHOLMOD_OK) return statusFromCommon();
  }
  if (!mumps) {
    // Same pattern; CHOLMOD's fill-reducing order (AMD or METIS) unless MUMPS is to choose.
    const auto* perm = options.reuseOrdering ? static_cast<const Long*>(cholesky->Perm) : nullptr;
    mumps = std::make_unique<detail::MumpsLdlt>(n, static_cast<const Long*>(A->p),
                                                static_cast<const Long*>(A->i),
                                                static_cast<const double*>(A->x), perm);
  }
  // P(K − σM)Pᵀ = L D Lᵀ, D with 1×1 and 2×2 blocks (threshold partial pivoting).
  const detail::MumpsStatus st = mumps->factorize(options.pivotTolerance);
  ++factorizations;
  switch (st) {
  case detail::MumpsStatus::Success:
    break;
  case detail::MumpsStatus::Singular: // a null pivot: σ (numerically) on an eigenvalue
    return FactorStatus::SingularShift;
  case detail::MumpsStatus::OutOfMemory:
    return FactorStatus::OutOfMemory;
  case detail::MumpsStatus::Failed:
    return FactorStatus::Failed;
  }
  // Sylvester: inertia(K − σM) = inertia(D); MUMPS counts the negative pivots (INFOG(12)).
  const Index negative = mumps->negativePivots();
  inertia = {negative, 0, static_cast<Index>(n) - negative};
  kind = FactorKind::LDLt;
  ready = true;
  return FactorStatus::Success;
}

ShiftInvertOperator::ShiftInvertOperator(const SparseMatrix& K, const SparseMatrix& M,
                                         const ShiftInvertOptions& options)
    : impl_(std::make_unique<Impl>(K, M, options)) {}

ShiftInvertOperator::~ShiftInvertOperator() = default;
ShiftInvertOperator::ShiftInvertOperator(ShiftInvertOperator&&) noexcept = default;
ShiftInvertOperator& ShiftInvertOperator::operator=(ShiftInvertOperator&&) noexcept = default;

Eigen::Index ShiftInvertOperator::rows() const {
  return static_cast<Index>(impl_->n);
}

FactorStatus ShiftInvertOperator::setShift(double sigma, FactorKind kind) {
  Impl& p = *impl_;
  const auto t0 = Clock::now();
  p.requested = sigma;
  p.perturbations = 0;
  p.ready = false;
  p.status = FactorStatus::NotFactorized;
  bool tryCholesky = kind != FactorKind::LDLt;
  const double step = p.options.shiftPerturbation * std::max(std::abs(sigma), p.spectralScale);
  FactorStatus st = FactorStatus::SingularShift;
  for (int attempt = 0; attempt <= p.options.maxShiftPerturbations; ++attempt) {
    const double s = sigma + attempt * step; // σ on an eigenvalue: step off it
    p.perturbations = attempt;
    if (!p.assemble(s)) {
      st = FactorStatus::NonFinite;
      break;
    }
    if (tryCholesky) {
      st = p.factorCholesky();
      if (st == FactorStatus::Success) {
        p.sigma = s;
        break;
      }
      if (st != FactorStatus::NotPositiveDefinite || kind == FactorKind::Cholesky) break;
      tryCholesky = false; // indefinite: LDLᵀ from now on
    }
    st = p.factorLDLt();
    if (st == FactorStatus::Success) {
      p.sigma = s;
      break;
    }
    if (st != FactorStatus::SingularShift) break;
  }
  p.status = st;
  if (st != FactorStatus::Success) p.ready = false;
  p.factorSeconds = secondsSince(t0);
  return st;
}

void ShiftInvertOperator::performOp(const double* x, double* y) const {
  Impl& p = *impl_;
  if (!p.ready) throw EigenArgumentError("ShiftInvertOperator::performOp: no valid factorisation");
  if (p.kind == FactorKind::LDLt) {
    std::memcpy(y, x, sizeof(double) * p.n);
    p.mumps->solve(y, 1); // y ← Pᵀ L⁻ᵀ D⁻¹ L⁻¹ P y, in place
    return;
  }
  std::memcpy(p.rhs->x, x, sizeof(double) * p.n);
  // x ← P⁻¹ L⁻ᵀ L⁻¹ P b; workspace Y, E allocated on the first call only.
  cholmod_l_solve2(CHOLMOD_A, p.cholesky, p.rhs, nullptr, &p.solution, nullptr, &p.workY, &p.workE,
                   &p.common);
  std::memcpy(y, p.solution->x, sizeof(double) * p.n);
}

void ShiftInvertOperator::performOp(const double* X, double* Y, Index columns) const {
  Impl& p = *impl_;
  if (!p.ready) throw EigenArgumentError("ShiftInvertOperator::performOp: no valid factorisation");
  if (columns < 0) throw EigenArgumentError("ShiftInvertOperator::performOp: negative columns");
  if (columns == 0) return;
  const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(p.n) * columns;
  if (p.kind == FactorKind::LDLt) {
    std::memcpy(Y, X, bytes);
    p.mumps->solve(Y, static_cast<int>(columns)); // one multi-RHS solve: BLAS-3 on the fronts
    return;
  }
  if (!p.blockRhs || static_cast<Index>(p.blockRhs->ncol) != columns) {
    cholmod_l_free_dense(&p.blockRhs, &p.common);
    p.blockRhs = cholmod_l_allocate_dense(p.n, columns, p.n, CHOLMOD_REAL, &p.common);
    if (!p.blockRhs) throw EigenArgumentError("ShiftInvertOperator::performOp: out of memory");
  }
  std::memcpy(p.blockRhs->x, X, bytes);
  // Supernodal block solve: dtrsm/dgemm per supernode instead of one dtrsv per column.
  cholmod_l_solve2(CHOLMOD_A, p.cholesky, p.blockRhs, nullptr, &p.blockSolution, nullptr, &p.blockY,
                   &p.blockE, &p.common);
  if (!p.blockSolution) throw EigenArgumentError("ShiftInvertOperator::performOp: out of memory");
  std::memcpy(Y, p.blockSolution->x, bytes);
}

FactorStatus ShiftInvertOperator::status() const {
  return impl_->status;
}
double ShiftInvertOperator::shift() const {
  return impl_->sigma;
}
double ShiftInvertOperator::requestedShift() const {
  return impl_->requested;
}
int ShiftInvertOperator::perturbations() const {
  return impl_->perturbations;
}
FactorKind ShiftInvertOperator::factorKind() const {
  return impl_->kind;
}
Inertia ShiftInvertOperator::inertia() const {
  return impl_->inertia;
}
int ShiftInvertOperator::factorizations() const {
  return impl_->factorizations;
}
double ShiftInvertOperator::analyseSeconds() const {
  return impl_->analyseSeconds;
}
double ShiftInvertOperator::lastFactorSeconds() const {
  return impl_->factorSeconds;
}

double ShiftInvertOperator::factorNonzeros() const {
  const Impl& p = *impl_;
  if (p.kind == FactorKind::LDLt && p.mumps && p.mumps->factored()) return p.mumps->factorEntries();
  return p.cholmodNonzeros;
}

std::vector<FactorPivot> ShiftInvertOperator::pivots() const {
  using Long = Impl::Long;
  const Impl& p = *impl_;
  if (p.kind != FactorKind::Cholesky || !p.ready || p.status != FactorStatus::Success) return {};
  const cholmod_factor* L = p.cholesky; // supernodal: column j of supernode s at x[px[s] + ...]
  const auto* super = static_cast<const Long*>(L->super);
  const auto* pi = static_cast<const Long*>(L->pi);
  const auto* px = static_cast<const Long*>(L->px);
  const auto* perm = static_cast<const Long*>(L->Perm);
  const auto* x = static_cast<const double*>(L->x);
  std::vector<FactorPivot> out(static_cast<std::size_t>(p.n));
  for (std::size_t s = 0; s < L->nsuper; ++s) {
    const Long rows = pi[s + 1] - pi[s];
    for (Long k = super[s]; k < super[s + 1]; ++k) {
      const Long j = k - super[s];
      const double l = x[px[s] + j + j * rows];
      out[static_cast<std::size_t>(k)] = {l * l, perm ? perm[k] : k};
    }
  }
  return out;
}

long ShiftInvertOperator::cholmodAllocations() const {
  return static_cast<long>(impl_->common.malloc_count);
}

} // namespace flexdyn::eig
