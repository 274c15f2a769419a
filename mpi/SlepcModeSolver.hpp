// Real modes K φ = ω² M φ on a cluster: SLEPc Krylov–Schur shift-and-invert on PETSc MPIAIJ
// matrices, K − σM factored by MUMPS's parallel LDLᵀ, Sturm counts from the inertia of those
// factors. Returns what eig::RealModeSolver returns, for the same eig::ModeRequest kinds.
//
// Intervals (ω², Sturm-checked at both ends, count(σ) = eigenvalues below σ by inertia):
//   BelowFrequency f:  [σ₀, (2πf)²) by spectrum slicing (EPSSetInterval, EPS_ALL);
//   Band f₁, f₂:       [(2πf₁)², (2πf₂)²) the same (σ₀ for f₁ = 0);
//   Lowest N:          one run of N eigenvalues nearest σ₀ (shift-invert about σ₀), then the
//                      count at top = λ_N (1 + margin) + margin·|σ₀|; if it exceeds the modes found
//                      below top (a missed mode, or a repeated λ_N with members beyond N), the
//                      interval [σ₀, top) is sliced, which returns all of them.
// σ₀ < 0 is RealModeSolver's automatic shift (or options.shift), stepped down until its count is
// 0, so rigid-body (zero) modes are included. Collective: every rank calls it with the same K, M
// and gets the same result.
#pragma once

#include "eigen/RealModeSolver.hpp"
#include "mpi/MpiSession.hpp"

#include <Eigen/SparseCore>

namespace flexdyn::mpi {

struct SlepcModeOptions {
  /// Spectrum-slicing partitions (EPSKrylovSchurSetPartitions): each partition of ranks
  /// factors and slices its own sub-interval. 1: every rank works on every factor.
  int partitions = 1;
  /// SLEPc's relative residual tolerance; the Rayleigh quotients returned are accurate to
  /// about its square.
  double tolerance = 1e-12;
};

class SlepcModeSolver {
public:
  using SparseMatrix = Eigen::SparseMatrix<double>;

  /// K, M symmetric, both triangles stored, M positive semi-definite; distributes them.
  /// Throws eig::EigenArgumentError on size mismatch, SlepcEngineError if PETSc fails.
  SlepcModeSolver(MpiSession& session, const SparseMatrix& K, const SparseMatrix& M,
                  eig::RealModeOptions options = {}, SlepcModeOptions slepc = {});

  /// Throws eig::EigenArgumentError for an impossible request (as RealModeSolver),
  /// SlepcEngineError when a PETSc/SLEPc call fails.
  eig::RealModeResult solve(const eig::ModeRequest& request);

  /// An upper bound on the finite modes: the DOFs with M_ii > 0.
  Eigen::Index finiteModes() const { return finiteModes_; }

private:
  MpiSession& session_;
  SparseMatrix K_, M_;
  eig::RealModeOptions options_;
  SlepcModeOptions slepc_;
  double normK_ = 0.0, normM_ = 0.0;
  double lowestScale_ = 1.0; ///< eig::lowestModeScale(K, M)
  Eigen::Index finiteModes_ = 0;
};

} // namespace flexdyn::mpi
