// Shift-invert operator y = (K − σM)⁻¹ x backed by sparse direct factorisations (Spectra's
// SymShiftInvert interface: rows/cols/setShift/performOp). The eigen driver never sees CHOLMOD
// or MUMPS.
//
//  * The pattern of A(σ) = K − σM (union of the upper triangles of K and M) is analysed once in
//    the constructor (fill-reducing ordering + supernodal symbolic factor); every setShift() is a
//    numeric factorisation only.
//  * σ below the spectrum (A SPD): CHOLMOD supernodal LLᵀ, BLAS-3 kernels from OpenBLAS.
//  * σ inside the spectrum (A indefinite): MUMPS multifrontal LDLᵀ (sequential, SYM = 2, 1×1 and
//    2×2 threshold pivots, BLAS-3 on the fronts), by default on CHOLMOD's fill-reducing order;
//    its symbolic analysis is done once, at the first indefinite shift. By Sylvester's law of
//    inertia the number of negative pivots of D equals the number of eigenvalues of
//    K φ = λ M φ below σ (the Sturm count); with M positive semi-definite only finite
//    eigenvalues are counted.
//  * A null pivot means σ sits on an eigenvalue: the shift is perturbed and the matrix
//    refactorised (shift() reports the shift actually used).
//  * One numeric factor is held at a time: switching kinds frees the other's numeric factor.
// performOp() does no allocation in this code: right-hand side, solution and CHOLMOD solve
// workspace are preallocated and reused (cholmod_l_solve2); the MUMPS solve works in place on
// y (its Fortran solve phase sizes its own internal workspace). Not thread-safe.
#pragma once

#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace flexdyn::eig {

/// How K − σM is factorised.
enum class FactorKind {
  Auto,     ///< supernodal LLᵀ first; if K − σM is not positive definite, LDLᵀ
  Cholesky, ///< supernodal LLᵀ only (σ expected below the lowest eigenvalue)
  LDLt,     ///< multifrontal LDLᵀ, MUMPS (any σ not on an eigenvalue; exact inertia)
};

/// Outcome of a factorisation.
enum class FactorStatus {
  Success,
  NotPositiveDefinite, ///< Cholesky requested but K − σM is not positive definite
  SingularShift,       ///< zero or tiny pivots remained after every shift perturbation
  NonFinite,           ///< NaN or Inf in K − σM or in the factor
  OutOfMemory,
  Failed,       ///< any other CHOLMOD or MUMPS error
  NotFactorized ///< setShift() has not succeeded yet
};

const char* toString(FactorStatus status);
const char* toString(FactorKind kind);

/// A pivot of a factor and the DOF it eliminates.
struct FactorPivot {
  double value = 0;
  Eigen::Index dof = 0;
};

/// Inertia of K − σM: counts of negative, zero and positive pivots.
struct Inertia {
  Eigen::Index negative = 0;
  Eigen::Index zero = 0;
  Eigen::Index positive = 0;
};

struct ShiftInvertOptions {
  int maxShiftPerturbations = 4;   ///< retries when σ lands on an eigenvalue
  double shiftPerturbation = 1e-6; ///< relative step δσ = step·max(|σ|, spectral scale)
  /// LDLᵀ pivot with |d| ≤ tol·‖A‖ counts as a zero pivot (MUMPS null-pivot detection).
  /// Threshold partial pivoting (MUMPS's default u = 0.01: |l_ij| ≤ 1/u) bounds the growth.
  double pivotTolerance = 1e-13;
  /// MUMPS eliminates in CHOLMOD's order (AMD or METIS, the same fill as the LLᵀ) instead of
  /// choosing its own (SCOTCH, PORD or AMF).
  bool reuseOrdering = true;
};

class ShiftInvertOperator {
public:
  using SparseMatrix = Eigen::SparseMatrix<double>;
  using Index = Eigen::Index;

  /// K, M symmetric with both triangles stored (only the upper triangles are read).
  /// Throws EigenArgumentError on size mismatch. Analyses the pattern; no factorisation yet.
  ShiftInvertOperator(const SparseMatrix& K, const SparseMatrix& M,
                      const ShiftInvertOptions& options = {});
  ~ShiftInvertOperator();
  ShiftInvertOperator(const ShiftInvertOperator&) = delete;
  ShiftInvertOperator& operator=(const ShiftInvertOperator&) = delete;
  ShiftInvertOperator(ShiftInvertOperator&&) noexcept;
  ShiftInvertOperator& operator=(ShiftInvertOperator&&) noexcept;

  Index rows() const;
  Index cols() const { return rows(); }

  /// Factorise K − σM. On Success, shift() is σ or a slightly perturbed σ.
  FactorStatus setShift(double sigma, FactorKind kind = FactorKind::Auto);

  /// y = (K − σM)⁻¹ x, x and y of length rows() (may not alias). Requires status() == Success.
  void performOp(const double* x, double* y) const;
  /// Y = (K − σM)⁻¹ X for `columns` vectors (column-major, leading dimension rows()), one block
  /// solve: BLAS-3 on the factor, much cheaper than `columns` single solves. Outside inner
  /// loops: may allocate the block buffers.
  void performOp(const double* X, double* Y, Index columns) const;

  FactorStatus status() const;
  double shift() const;          ///< shift of the current factor
  double requestedShift() const; ///< σ passed to the last setShift()
  int perturbations() const;     ///< perturbations applied in the last setShift()
  FactorKind factorKind() const; ///< Cholesky or LDLt: what the current factor is
  Inertia inertia() const;
  /// Sturm count: number of eigenvalues of K φ = λ M φ below shift().
  Index negativeCount() const { return inertia().negative; }
  double factorNonzeros() const; ///< entries of L in the current factor (LLᵀ: symbolic count)
  /// The pivots d_k = L_kk² of the current LLᵀ factor, in elimination order, each with the
  /// DOF (row of K) it eliminates: a pivot tiny against the others is a DOF that the DOFs
  /// eliminated before it hardly restrain; min/max d is CHOLMOD's rcond estimate. Empty for an
  /// LDLᵀ factor or none.
  std::vector<FactorPivot> pivots() const;
  /// Live CHOLMOD allocations (lets tests check that performOp allocates nothing).
  long cholmodAllocations() const;
  int factorizations() const; ///< numeric factorisations done so far
  double analyseSeconds() const;
  double lastFactorSeconds() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace flexdyn::eig
