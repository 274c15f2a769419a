// Real modes K φ = ω² M φ of a sparse symmetric model by block shift-invert Krylov–Schur
// (eigen/detail/BlockKrylovSchur) on factors of K − σM (CHOLMOD LLᵀ below the spectrum, MUMPS
// LDLᵀ inside it), with Sturm-sequence verification: spectrum slices, each checked by the
// inertia of the factor at its top, which then also serves the next run.
//
// Transformed problem: for a shift σ, ν = 1/(ω² − σ) are the eigenvalues of
// OP = (K − σM)⁻¹ M, self-adjoint in the M inner product; the eigenvalues nearest σ become the
// largest |ν| and converge first. M may be singular positive semi-definite (massless DOFs):
// those directions are ν = 0 (ω² = ∞) and are purged from the returned shapes.
// See eigen/README.md for the theory (shift-invert, Sturm check, singular M).
#pragma once

#include "eigen/ShiftInvertOperator.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <csignal>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace flexdyn::eig {

/// Which modes to compute.
struct ModeRequest {
  enum class Kind { Lowest, BelowFrequency, Band };
  Kind kind = Kind::Lowest;
  int count = 10;       ///< Lowest: number of modes (a repeated last eigenvalue is completed)
  double lowerHz = 0.0; ///< Band: f1
  double upperHz = 0.0; ///< BelowFrequency: f_max; Band: f2

  static ModeRequest lowest(int count) { return {Kind::Lowest, count, 0.0, 0.0}; }
  static ModeRequest belowFrequency(double fmaxHz) {
    return {Kind::BelowFrequency, 0, 0.0, fmaxHz};
  }
  static ModeRequest band(double f1Hz, double f2Hz) { return {Kind::Band, 0, f1Hz, f2Hz}; }
};

enum class SolveStatus {
  Success,
  NotConverged,        ///< Krylov–Schur hit its restart limit and modes are missing
  FactorizationFailed, ///< K − σM could not be factorised (NaN, out of memory, ...)
  MissingModes,        ///< Sturm count exceeds the modes found
  SturmMismatch,       ///< more modes found than the Sturm count allows
  ArpackError,         ///< ARPACK reported an error (info < 0; the gyroscopic solver)
  IndefiniteStiffness, ///< eigenvalues far below zero: K is not positive semi-definite
  Interrupted,         ///< RealModeOptions::interrupt: the modes of the slices verified so far
};

const char* toString(SolveStatus status);

using ProgressCallback = std::function<void(const std::string&)>;

struct RealModeOptions {
  /// Initial shift σ₀ in (rad/s)². Default: automatic, negative (−c·typical ω²), so that rigid
  /// (zero) modes are found and K − σ₀M is positive definite.
  std::optional<double> shift;
  /// Eigenpairs per block Krylov–Schur run (one spectrum slice) for frequency-range requests.
  int batchSize = 150;
  int maxNevPerRun = 150; ///< cap on eigenpairs per run (a slice) for lowest-N requests
  /// Vectors per block: each pass over the factor of K − σM solves this many at once.
  int blockSize = 8;
  /// Krylov basis per run as a multiple of nev (at least nev + 2 blocks), memory n·basis
  /// doubles.
  double lanczosBasisFactor = 3.0;
  int maxIterations = 300; ///< Krylov–Schur restarts per run
  /// Krylov–Schur convergence test on the Ritz residuals, ‖OP x − ν x‖_M ≤ tol·|ν| (0:
  /// machine ε). Every converged Ritz vector then gets one more OP application and a
  /// Rayleigh–Ritz projection, which is what sets the final accuracy (eigen/README.md).
  double tolerance = 1e-14;
  int maxShifts = 200;            ///< factorisations per solve
  double sturmMargin = 1e-6;      ///< the top Sturm check is at ω²_top (1 + margin)
  double clusterTolerance = 1e-6; ///< relative ω² spread re-orthonormalised as one cluster
  std::uint64_t seed = 20240517;  ///< Krylov start blocks (deterministic)
  ProgressCallback progress;      ///< factorisation, iteration and convergence messages
  /// Nonzero (a signal's number, set by its handler) stops the sweep at the next Krylov–Schur
  /// restart or slice: status Interrupted, with every mode below the last verified count
  /// (sturmUpper), none after. A factorisation under way is finished first.
  const volatile std::sig_atomic_t* interrupt = nullptr;
  ShiftInvertOptions factor;
};

struct RealModeResult {
  SolveStatus status = SolveStatus::Success;
  std::string message;           ///< one line: what happened (set for every status)
  Eigen::VectorXd eigenvalues;   ///< ω², ascending
  Eigen::VectorXd frequenciesHz; ///< sign(ω²) √|ω²| / 2π
  Eigen::MatrixXd shapes;        ///< n × k, φᵀMφ = 1, largest |component| positive
  /// Normwise backward error ‖Kφ − ω²Mφ‖ / ((‖K‖₁ + |ω²| ‖M‖₁) ‖φ‖) of each mode.
  Eigen::VectorXd backwardErrors;
  Eigen::Index sturmCount = -1; ///< eigenvalues in [sturmLower, sturmUpper) by inertia
  double sturmLower = 0.0;      ///< ω² shift of the lower count (below the spectrum: count 0)
  double sturmUpper = 0.0;      ///< ω² shift of the upper count
  /// The first factor's smallest pivots (ascending) and its largest, when it is an LLᵀ
  /// (ShiftInvertOperator::pivots): the condition of K − σ₀M, and where it is softest.
  static constexpr std::size_t kExtremePivots = 12;
  std::vector<FactorPivot> smallestPivots;
  FactorPivot largestPivot;
  int factorizations = 0;
  int lanczosRuns = 0;
  int iterations = 0;           ///< Krylov–Schur restarts, all runs
  int operatorApplications = 0; ///< solves with K − σM, all runs
  double seconds = 0.0;

  Eigen::Index size() const { return eigenvalues.size(); }
  bool ok() const { return status == SolveStatus::Success; }
};

class RealModeSolver {
public:
  using SparseMatrix = Eigen::SparseMatrix<double>;

  /// K, M symmetric, both triangles stored, M positive semi-definite. Copies them and analyses
  /// the pattern of K − σM once. Throws EigenArgumentError on size mismatch or asymmetry.
  RealModeSolver(const SparseMatrix& K, const SparseMatrix& M, RealModeOptions options = {});
  ~RealModeSolver();

  /// Throws EigenArgumentError for an impossible request (count < 1 or > finiteModes(),
  /// f2 ≤ f1, f < 0).
  RealModeResult solve(const ModeRequest& request);

  RealModeResult lowest(int count) { return solve(ModeRequest::lowest(count)); }
  RealModeResult belowFrequency(double fmaxHz) {
    return solve(ModeRequest::belowFrequency(fmaxHz));
  }
  RealModeResult band(double f1Hz, double f2Hz) { return solve(ModeRequest::band(f1Hz, f2Hz)); }

  const RealModeOptions& options() const { return options_; }
  RealModeOptions& options() { return options_; }
  Eigen::Index size() const { return K_.rows(); }
  /// An upper bound on the finite modes, rank(M): exact up to kDenseRankSize DOFs (a dense
  /// eigen-solution of M), the DOFs with M_ii > 0 above that.
  Eigen::Index finiteModes() const { return finiteModes_; }
  static constexpr Eigen::Index kDenseRankSize = 300;

private:
  SparseMatrix K_, M_;
  RealModeOptions options_;
  ShiftInvertOperator op_;
  double normK_ = 0.0, normM_ = 0.0; ///< ‖·‖₁ for backward errors
  double lowestScale_ = 1.0;         ///< lowestModeScale(K, M)
  Eigen::Index finiteModes_ = 0;     ///< bounds rank(M): see finiteModes()

  friend struct SolveSession;
};

/// ω² = (2π f)² of a frequency f [Hz].
double omegaSquared(double hz);
/// The frequency f = sign(ω²) √|ω²| / 2π [Hz] of an eigenvalue ω².
double frequencyHz(double omegaSquared);

/// A heuristic ω² scale of the lowest modes, 10⁻⁸ min K_ii / M_ii over M_ii > 0, K_ii > 0
/// (10⁻⁸ if there is none): how far below zero a first shift goes.
double lowestModeScale(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M);

/// The first shift of a request: the user's, else −scale, and for a frequency range at most
/// −ω²(f_max) below zero.
double firstShift(double scale, const ModeRequest& request, std::optional<double> userShift);

/// Number of zero (rigid-body) modes among ascending frequencies: the modes before the last
/// jump |f_{j}| > |f_{j−1}| / relativeTolerance, i.e. |f| below relativeTolerance times the
/// first elastic frequency. 0 if there is no such jump.
Eigen::Index countZeroModes(const Eigen::VectorXd& frequenciesHz, double relativeTolerance = 1e-4);

/// Number of modes with |f| < relativeTolerance · firstElasticHz.
Eigen::Index countZeroModes(const Eigen::VectorXd& frequenciesHz, double firstElasticHz,
                            double relativeTolerance);

} // namespace flexdyn::eig
