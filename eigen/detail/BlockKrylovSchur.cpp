#include "eigen/detail/BlockKrylovSchur.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace flexdyn::eig::detail {

namespace {

using Index = Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double>;

/// The Krylov–Schur state: basis columns [0, k) of V, residual block Q in [k, k + b), and
/// OP V = V H + Q C.
class BlockKrylov {
public:
  BlockKrylov(const ShiftInvertOperator& op, const SparseMatrix& M, const MatrixXd& locked, Index n,
              Index b, Index cap, std::uint64_t seed)
      : op_(op), M_(M), L_(locked), n_(n), b_(b), V_(n, cap + b), MW_(n, b), rng_(seed) {}

  /// Q ← orthonormal basis of OP X, X random.
  void start(BlockKrylovRun& run) {
    MatrixXd X = randomBlock(b_);
    MW_.noalias() = M_ * X;
    op_.performOp(MW_.data(), V_.data(), b_);
    count(run);
    k_ = 0;
    H_.resize(0, 0);
    C_.resize(b_, 0);
    MatrixXd coeff;
    orthogonalize(0, coeff);
    normalizeBlock(0);
  }

  /// V ← [V Q], Q ← next block: one block solve.
  void expand(BlockKrylovRun& run) {
    const Index k = k_, kb = k + b_;
    MW_.noalias() = M_ * V_.middleCols(k, b_);
    op_.performOp(MW_.data(), V_.col(kb).data(), b_); // W = OP Q
    count(run);
    MatrixXd coeff; // (k + b) × b projections of W on [V Q]
    orthogonalize(kb, coeff);
    MatrixXd D = coeff.bottomRows(b_);
    D = 0.5 * (D + D.transpose()).eval();
    const MatrixXd R = normalizeBlock(kb);
    MatrixXd H(kb, kb);
    H.topLeftCorner(k, k) = H_;
    H.topRightCorner(k, b_) = C_.transpose();
    H.bottomLeftCorner(b_, k) = C_;
    H.bottomRightCorner(b_, b_) = D;
    H_ = std::move(H);
    C_ = MatrixXd::Zero(b_, kb);
    C_.rightCols(b_) = R;
    k_ = kb;
    run.basisColumns = std::max(run.basisColumns, static_cast<int>(k_ + b_));
  }

  /// Keep the Ritz vectors V S (S: k × p, orthonormal columns, H S = S diag(θ)).
  void restart(const MatrixXd& S, const VectorXd& theta) {
    const Index p = S.cols();
    constexpr Index chunk = 2048; // in place, a band of rows at a time
    MatrixXd tmp;
    for (Index r = 0; r < n_; r += chunk) {
      const Index rows = std::min(chunk, n_ - r);
      tmp.noalias() = V_.block(r, 0, rows, k_) * S;
      V_.block(r, 0, rows, p) = tmp;
    }
    V_.middleCols(p, b_) = V_.middleCols(k_, b_).eval(); // the residual block follows
    H_ = theta.asDiagonal();
    C_ = (C_ * S).eval();
    k_ = p;
  }

  Index size() const { return k_; }
  const MatrixXd& H() const { return H_; }
  const MatrixXd& C() const { return C_; }
  MatrixXd ritzVectors(const MatrixXd& S) const { return V_.leftCols(k_) * S; }

private:
  const ShiftInvertOperator& op_;
  const SparseMatrix& M_;
  const MatrixXd& L_;
  const Index n_, b_;
  MatrixXd V_, MW_;
  MatrixXd H_, C_;
  Index k_ = 0;
  std::mt19937_64 rng_;

  void count(BlockKrylovRun& run) const {
    ++run.blockSolves;
    run.operatorApplications += static_cast<int>(b_);
  }

  MatrixXd randomBlock(Index cols) {
    std::normal_distribution<double> g;
    MatrixXd X(n_, cols);
    for (Index j = 0; j < cols; ++j)
      for (Index i = 0; i < n_; ++i) X(i, j) = g(rng_);
    return X;
  }

  /// The block at column `at` ← the block minus its M-projections on `locked` and on V
  /// columns [0, at): classical block Gram–Schmidt, twice. Returns the V projections.
  void orthogonalize(Index at, MatrixXd& coeff) {
    auto W = V_.middleCols(at, b_);
    coeff = MatrixXd::Zero(at, b_);
    for (int pass = 0; pass < 2; ++pass) {
      MW_.noalias() = M_ * W;
      if (L_.cols() > 0) {
        const MatrixXd cL = L_.transpose() * MW_;
        W.noalias() -= L_ * cL;
      }
      if (at > 0) {
        const MatrixXd c = V_.leftCols(at).transpose() * MW_;
        W.noalias() -= V_.leftCols(at) * c;
        coeff += c;
      }
    }
  }

  /// M-orthonormalise the block at column `at` (already M-orthogonal to everything before it)
  /// by modified Gram–Schmidt with reorthogonalisation: W = Q R. A column that is numerically
  /// dependent is replaced by a random direction orthogonal to all others (its row of R is 0).
  MatrixXd normalizeBlock(Index at) {
    MatrixXd R = MatrixXd::Zero(b_, b_);
    VectorXd Mw(n_);
    double scale = 0.0;
    for (Index c = 0; c < b_; ++c) {
      Mw.noalias() = M_ * V_.col(at + c);
      scale = std::max(scale, std::sqrt(std::max(0.0, V_.col(at + c).dot(Mw))));
    }
    for (Index c = 0; c < b_; ++c) {
      auto w = V_.col(at + c);
      for (int pass = 0; pass < 2; ++pass) {
        Mw.noalias() = M_ * w;
        for (Index q = 0; q < c; ++q) {
          const double h = V_.col(at + q).dot(Mw);
          w -= h * V_.col(at + q);
          R(q, c) += h;
        }
      }
      Mw.noalias() = M_ * w;
      double norm = std::sqrt(std::max(0.0, w.dot(Mw)));
      if (norm > 1e-12 * scale && norm > 0.0) {
        w /= norm;
        R(c, c) = norm;
        continue;
      }
      // Rank lost: a random direction, M-orthogonal to locked, V and the block so far.
      for (int attempt = 0; attempt < 3; ++attempt) {
        w = randomBlock(1);
        for (int pass = 0; pass < 2; ++pass) {
          Mw.noalias() = M_ * w;
          if (L_.cols() > 0) w -= L_ * (L_.transpose() * Mw);
          const Index before = at + c;
          if (before > 0) w -= V_.leftCols(before) * (V_.leftCols(before).transpose() * Mw);
        }
        Mw.noalias() = M_ * w;
        norm = std::sqrt(std::max(0.0, w.dot(Mw)));
        if (norm > 1e-8 * std::sqrt(w.squaredNorm())) break;
      }
      if (norm > 0.0) w /= norm; // a zero column means the space is exhausted
    }
    return R;
  }
};

/// Indices of the Ritz values in wanted order.
std::vector<Index> wantedOrder(const VectorXd& theta, WantedSide side) {
  std::vector<Index> order(static_cast<std::size_t>(theta.size()));
  std::iota(order.begin(), order.end(), Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) {
    switch (side) {
    case WantedSide::Above:
      return theta(a) > theta(b);
    case WantedSide::Below:
      return theta(a) < theta(b);
    case WantedSide::Nearest:
      break;
    }
    return std::abs(theta(a)) > std::abs(theta(b));
  });
  return order;
}

} // namespace

const char* toString(WantedSide side) {
  switch (side) {
  case WantedSide::Above:
    return "above the shift";
  case WantedSide::Below:
    return "below the shift";
  case WantedSide::Nearest:
    return "nearest the shift";
  }
  return "unknown";
}

namespace {

/// A space too small for a Krylov basis with restarts: all of it at once. Q spans OP applied
/// to `space` random vectors, minus `locked`; H = QᵀM OP Q gives every eigenpair in it.
BlockKrylovRun wholeSpaceRun(const ShiftInvertOperator& op, const SparseMatrix& M,
                             const BlockKrylovOptions& o, const MatrixXd& locked, Index space,
                             BlockKrylovRun& run) {
  BlockKrylov kry(op, M, locked, op.rows(), space, space, o.seed);
  kry.start(run);
  kry.expand(run); // H = QᵀM OP Q; the residual block is rounding (the space is exhausted)
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(kry.H());
  const std::vector<Index> order = wantedOrder(es.eigenvalues(), o.side);
  const Index c = std::min<Index>(o.nev, static_cast<Index>(order.size()));
  MatrixXd S(space, c);
  run.eigenvalues.resize(c);
  Index kept = 0;
  for (Index j = 0; j < c; ++j) {
    const Index i = order[static_cast<std::size_t>(j)];
    if (es.eigenvalues()(i) == 0.0) continue; // a direction OP annihilates: no finite mode
    S.col(kept) = es.eigenvectors().col(i);
    run.eigenvalues(kept++) = op.shift() + 1.0 / es.eigenvalues()(i);
  }
  S.conservativeResize(space, kept);
  run.eigenvalues.conservativeResize(kept);
  run.vectors = kry.ritzVectors(S);
  run.converged = static_cast<int>(kept);
  run.complete = kept == std::min<Index>(o.nev, space);
  return run;
}

} // namespace

BlockKrylovRun runBlockKrylovSchur(const ShiftInvertOperator& op,
                                   const Eigen::SparseMatrix<double>& M,
                                   const BlockKrylovOptions& o, const MatrixXd& locked,
                                   Index dimension) {
  BlockKrylovRun run;
  const Index n = op.rows();
  const Index space = std::min(n, dimension);
  const Index nev = std::clamp<Index>(o.nev, 1, std::max<Index>(1, space));
  const Index b = std::clamp<Index>(o.blockSize, 1, std::max<Index>(1, space));
  Index cap = std::max<Index>(o.maxBasis, std::max(2 * nev, nev + 4 * b));
  cap = std::max(cap, nev + 2 * b);
  if (cap + b >= space) return wholeSpaceRun(op, M, o, locked, space, run);
  const Index keep = std::min(cap - b, std::max(nev + b, (nev + cap) / 2));

  BlockKrylov kry(op, M, locked, n, b, cap, o.seed);
  kry.start(run);
  std::vector<Index> order;
  VectorXd theta, resid;
  Eigen::MatrixXd S;
  for (;;) {
    kry.expand(run);
    const bool full = kry.size() + b > cap;
    if (kry.size() < nev && !full) continue;
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(kry.H());
    theta = es.eigenvalues();
    S = es.eigenvectors();
    order = wantedOrder(theta, o.side);
    resid = (kry.C() * S).colwise().norm().transpose();
    Index conv = 0; // among the first nev in wanted order
    for (Index j = 0; j < std::min<Index>(nev, theta.size()); ++j) {
      const Index i = order[static_cast<std::size_t>(j)];
      if (resid(i) <= o.tolerance * std::abs(theta(i))) ++conv;
    }
    run.complete = conv == nev;
    if (run.complete) break;
    if (!full) continue;
    if (run.restarts >= o.maxRestarts || (o.interrupt && *o.interrupt)) break;
    ++run.restarts;
    const Index p = std::min<Index>(keep, theta.size());
    MatrixXd Sp(S.rows(), p);
    VectorXd tp(p);
    for (Index j = 0; j < p; ++j) {
      Sp.col(j) = S.col(order[static_cast<std::size_t>(j)]);
      tp(j) = theta(order[static_cast<std::size_t>(j)]);
    }
    kry.restart(Sp, tp);
  }

  // The converged wanted pairs, in wanted order.
  std::vector<Index> take;
  for (Index j = 0; j < std::min<Index>(nev, theta.size()); ++j) {
    const Index i = order[static_cast<std::size_t>(j)];
    if (resid(i) <= o.tolerance * std::abs(theta(i)) && theta(i) != 0.0) take.push_back(i);
  }
  const Index c = static_cast<Index>(take.size());
  MatrixXd St(S.rows(), c);
  run.eigenvalues.resize(c);
  for (Index j = 0; j < c; ++j) {
    const Index i = take[static_cast<std::size_t>(j)];
    St.col(j) = S.col(i);
    run.eigenvalues(j) = op.shift() + 1.0 / theta(i);
  }
  run.vectors = kry.ritzVectors(St);
  run.converged = static_cast<int>(c);
  return run;
}

} // namespace flexdyn::eig::detail
