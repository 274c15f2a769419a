#include "eigen/GyroscopicInertia.hpp"

#include "eigen/EigenError.hpp"
#include "eigen/detail/MumpsLdlt.hpp"

#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

namespace flexdyn::eig {

namespace {

/// CHOLMOD's fill-reducing order (AMD or METIS, as for the LLᵀ of K) of the n × n block pattern
/// (upper triangle, compressed columns), expanded to the 2n real form: block k eliminates
/// variables 2p, 2p + 1 (p = perm[k]), which keeps each 2×2 block in one front. Empty on
/// failure (MUMPS then orders by itself).
std::vector<std::int64_t> blockOrder(Eigen::Index n, const std::vector<std::int64_t>& colPtr,
                                     const std::vector<std::int64_t>& rowIdx, double& lnz) {
  using Long = SuiteSparse_long;
  std::vector<std::int64_t> perm2;
  cholmod_common cm{};
  cholmod_l_start(&cm);
  cm.print = 0;
  cm.supernodal = CHOLMOD_SIMPLICIAL; // only the ordering and column counts are needed
  cholmod_sparse* A = cholmod_l_allocate_sparse(n, n, static_cast<std::size_t>(colPtr[n]), true,
                                                true, 1, CHOLMOD_PATTERN, &cm);
  if (A) {
    std::copy(colPtr.begin(), colPtr.end(), static_cast<Long*>(A->p));
    std::copy(rowIdx.begin(), rowIdx.end(), static_cast<Long*>(A->i));
    cholmod_factor* L = cholmod_l_analyze(A, &cm);
    if (L && cm.status >= CHOLMOD_OK) {
      const auto* perm = static_cast<const Long*>(L->Perm);
      perm2.resize(static_cast<std::size_t>(2 * n));
      for (Eigen::Index k = 0; k < n; ++k) {
        perm2[2 * k] = 2 * perm[k];
        perm2[2 * k + 1] = 2 * perm[k] + 1;
      }
      lnz = cm.lnz;
    }
    cholmod_l_free_factor(&L, &cm);
    cholmod_l_free_sparse(&A, &cm);
  }
  cholmod_l_finish(&cm);
  return perm2;
}

} // namespace

GyroscopicInertia::GyroscopicInertia(const Eigen::SparseMatrix<double>& K,
                                     const Eigen::SparseMatrix<double>& G,
                                     const Eigen::SparseMatrix<double>& M,
                                     ShiftInvertOptions options)
    : n_(K.rows()), options_(options) {
  if (K.rows() != K.cols() || G.rows() != G.cols() || M.rows() != M.cols() ||
      G.rows() != K.rows() || M.rows() != K.rows() || K.rows() == 0)
    throw EigenArgumentError("GyroscopicInertia: K, G, M must be square, non-empty, same size");
  // Block (i, j) of the real form, i ≤ j (block upper triangle):
  //   [A_ij  −B_ij]     A = K − ω²M, B = ωG (H_ij = A_ij + iB_ij)
  //   [B_ij   A_ij]
  // Collected per block column j, rows i ≤ j, as (k, m, g) of entry (i, j).
  struct Entry {
    double k = 0, m = 0, g = 0;
  };
  std::vector<std::map<Eigen::Index, Entry>> cols(static_cast<std::size_t>(n_));
  auto collect = [&](const Eigen::SparseMatrix<double>& S, int which) {
    for (Eigen::Index j = 0; j < S.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(S, j); it; ++it) {
        const Eigen::Index i = it.row(), c = it.col();
        if (i > c) continue;
        Entry& e = cols[c][i];
        (which == 0 ? e.k : which == 1 ? e.m : e.g) += it.value();
      }
  };
  collect(K, 0);
  collect(M, 1);
  collect(G, 2);
  for (Eigen::Index j = 0; j < n_; ++j) cols[j][j]; // every diagonal block present
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::int64_t> perm2;
  if (options_.reuseOrdering) {
    std::vector<std::int64_t> bp(static_cast<std::size_t>(n_ + 1), 0), bi;
    for (Eigen::Index j = 0; j < n_; ++j) {
      for (const auto& entry : cols[j]) bi.push_back(entry.first);
      bp[j + 1] = static_cast<std::int64_t>(bi.size());
    }
    perm2 = blockOrder(n_, bp, bi, blockFactorEntries_);
  }
  orderSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Scalar column 2j + t (t = 0 real, 1 imaginary part) holds, for block rows i ≤ j:
  //   t = 0: (2i, 2j) = A_ij, (2i+1, 2j) = B_ij
  //   t = 1: (2i, 2j+1) = −B_ij, (2i+1, 2j+1) = A_ij      (rows ≤ column only)
  // B_ij for i > j is −B_ji: the lower block's contribution to column 2j is row 2i+1 > 2j, not
  // stored. So only blocks i ≤ j appear.
  const Eigen::Index N = 2 * n_;
  colPtr_.assign(static_cast<std::size_t>(N + 1), 0);
  double qmin = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < n_; ++j) {
    for (int t = 0; t < 2; ++t) {
      const Eigen::Index c = 2 * j + t;
      for (const auto& [i, e] : cols[j]) {
        for (int r = 0; r < 2; ++r) {
          const Eigen::Index row = 2 * i + r;
          if (row > c) continue;
          double k = 0, m = 0, g = 0;
          if (r == t) { // A_ij
            k = e.k;
            m = e.m;
          } else if (r == 1) { // (2i+1, 2j): B_ij
            g = e.g;
          } else { // (2i, 2j+1): −B_ij
            g = -e.g;
          }
          rowIdx_.push_back(row);
          kPart_.push_back(k);
          mPart_.push_back(m);
          gPart_.push_back(g);
        }
      }
      colPtr_[c + 1] = static_cast<std::int64_t>(rowIdx_.size());
    }
    const Entry& d = cols[j][j];
    if (d.m > 0 && d.k > 0) qmin = std::min(qmin, d.k / d.m);
  }
  spectralScale_ = std::isfinite(qmin) ? 1e-8 * std::sqrt(qmin) : 1.0;
  values_.assign(kPart_.size(), 0.0);
  ldlt_ = std::make_unique<detail::MumpsLdlt>(N, colPtr_.data(), rowIdx_.data(), values_.data(),
                                              perm2.empty() ? nullptr : perm2.data());
}

GyroscopicInertia::~GyroscopicInertia() = default;

double GyroscopicInertia::analyseSeconds() const {
  return orderSeconds_ + ldlt_->analyseSeconds();
}

double GyroscopicInertia::factorEntries() const {
  return ldlt_->factored() ? ldlt_->factorEntries() : 0.0;
}

Eigen::Index GyroscopicInertia::negativeCount(double omega) {
  const double step = options_.shiftPerturbation * std::max(std::abs(omega), spectralScale_);
  status_ = FactorStatus::SingularShift;
  for (int attempt = 0; attempt <= options_.maxShiftPerturbations; ++attempt) {
    const double w = omega + attempt * step;
    perturbations_ = attempt;
    bool finite = true;
    for (std::size_t q = 0; q < values_.size(); ++q) {
      values_[q] = kPart_[q] - w * w * mPart_[q] + w * gPart_[q];
      finite = finite && std::isfinite(values_[q]);
    }
    if (!finite) {
      status_ = FactorStatus::NonFinite;
      return -1;
    }
    const detail::MumpsStatus st = ldlt_->factorize(options_.pivotTolerance);
    ++factorizations_;
    if (st == detail::MumpsStatus::OutOfMemory) {
      status_ = FactorStatus::OutOfMemory;
      return -1;
    }
    if (st == detail::MumpsStatus::Failed) {
      status_ = FactorStatus::Failed;
      return -1;
    }
    if (st == detail::MumpsStatus::Singular) continue;
    const Eigen::Index neg = ldlt_->negativePivots();
    if (neg % 2 != 0) continue; // eigenvalues come twice: an odd count means ω on a frequency
    status_ = FactorStatus::Success;
    omegaUsed_ = w;
    return neg / 2;
  }
  return -1;
}

} // namespace flexdyn::eig
