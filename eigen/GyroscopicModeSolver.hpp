// Complex (gyroscopic) modes of M q̈ + G q̇ + K q = 0: K symmetric (spin-softened and -stiffened
// K'), G skew (Coriolis), M symmetric positive semi-definite (massless DOFs: infinite
// eigenvalues, purged). Eigenpairs q = x e^{st}, Q(s) x = (s²M + sG + K) x = 0.
//
// Shift-invert Arnoldi (ARPACK dnaupd, real) on the companion pencil A z = s B z,
// z = [x; s x], A = [0 I; −K −G], B = [I 0; 0 M], about σ = 0: OP = A⁻¹B,
// OP [u; v] = [−K⁻¹(M v + G u); u], θ = 1/s, one solve with the factor of K per application
// (ShiftInvertOperator at σ = 0). Sturm-checked by the inertia of H(ω) = K − ω²M + iωG
// (GyroscopicInertia). Modes normalised in the state form of eq. 17 (see eigen/README.md).
#pragma once

#include "eigen/GyroscopicInertia.hpp"
#include "eigen/RealModeSolver.hpp"
#include "eigen/ShiftInvertOperator.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <complex>
#include <cstdint>
#include <memory>
#include <string>

namespace flexdyn::eig {

struct GyroscopicModeOptions {
  double tolerance = 1e-14; ///< ARPACK Ritz estimate test ‖OP z − θ z‖ ≤ tol·|θ|
  int maxIterations = 500;  ///< ARPACK implicit restarts per run
  std::uint64_t seed = 20240517;
  double sturmMargin = 1e-6; ///< top count at ω_top (1 + margin)
  ProgressCallback progress; ///< from RealModeSolver.hpp
  ShiftInvertOptions factor;
  int maxRuns = 8;                ///< Arnoldi runs per solve (deflated reruns for missing pairs)
  double clusterTolerance = 1e-6; ///< relative |Δs| treated as one repeated frequency
  /// |Re s| > realPartTolerance·|s|: a divergence (real s) or flutter (complex s) eigenvalue.
  double realPartTolerance = 1e-8;
};

struct GyroscopicModeResult {
  /// Reuse of SolveStatus; IndefiniteStiffness when K is not positive definite.
  SolveStatus status = SolveStatus::Success;
  std::string message;   ///< one line, set for every status
  Eigen::VectorXd omega; ///< ω_k = Im s_k ≥ 0 rad per time unit, ascending (one per pair)
  Eigen::VectorXd frequenciesHz; ///< ω / 2π
  Eigen::VectorXcd eigenvalues;  ///< s_k ≈ iω_k (real part kept: ~0 when conservative)
  Eigen::MatrixXcd shapes; ///< right x_k, n × k: (ω²xᴴMx + xᴴKx)/ω = ±1, max |x_i| real > 0
  /// Left y_k (y_kᵀ Q(s_k) = 0), paired as ψ_kᵀDφ_k = i·signature_k, ψ = [−s y; y]
  /// (y = x̄ for s = iω).
  Eigen::MatrixXcd leftShapes;
  Eigen::VectorXd backwardErrors; ///< ‖Q(s)x‖ / ((‖K‖₁ + |s|‖G‖₁ + |s|²‖M‖₁)‖x‖)
  /// +1 / −1: sign of ω²m + k (Krein signature); 0 for a divergence or flutter eigenvalue
  /// (Re s ≠ 0: the D-form of the mode vanishes).
  Eigen::VectorXi signature;
  Eigen::Index stiffnessNegatives = 0;     ///< negative eigenvalues of K (inertia of Q(0))
  Eigen::Index sturmCount = -1;            ///< negatives of H(sturmOmega)
  double sturmOmega = 0;                   ///< ω of the count (rad per time unit)
  Eigen::Index negativeSignatureCount = 0; ///< pairs with signature −1
  Eigen::Index unstableCount = 0; ///< eigenvalues with Re s > tol·|s| (divergence, flutter)
  int factorizations = 0, operatorApplications = 0, arnoldiRuns = 0;
  double seconds = 0;
  Eigen::Index size() const { return omega.size(); }
  bool ok() const { return status == SolveStatus::Success; }
};

class GyroscopicModeSolver {
public:
  using SparseMatrix = Eigen::SparseMatrix<double>;
  /// K symmetric, G skew, M symmetric psd, all n × n, both triangles stored. Throws
  /// EigenArgumentError on size/symmetry errors.
  GyroscopicModeSolver(const SparseMatrix& K, const SparseMatrix& G, const SparseMatrix& M,
                       GyroscopicModeOptions options = {});
  ~GyroscopicModeSolver();
  /// Lowest(count): count pairs (a repeated last frequency completed); BelowFrequency(f):
  /// every pair with f_k < f; Band(f1, f2): f1 ≤ f_k < f2. Throws EigenArgumentError for an
  /// impossible request.
  GyroscopicModeResult solve(const ModeRequest& request);

  const GyroscopicModeOptions& options() const { return options_; }
  GyroscopicModeOptions& options() { return options_; }
  Eigen::Index size() const { return K_.rows(); }

private:
  SparseMatrix K_, G_, M_;
  GyroscopicModeOptions options_;
  ShiftInvertOperator op_;
  std::unique_ptr<GyroscopicInertia> inertia_; // built on the first count
  friend struct GyroscopicSession;
};

/// Dense reference for small models (Eigen, on the 2n state form; M may be singular: infinite
/// eigenvalues purged), same normalisation. For tests and for --dense. null(M) is condensed
/// exactly (x = R x₁ + N x₂, x₂ = −(NᵀKN)⁻¹NᵀKR x₁), which needs Nᵀ G = 0 (no Coriolis
/// coupling on massless DOFs) and NᵀKN nonsingular; otherwise EigenArgumentError.
GyroscopicModeResult denseGyroscopicModes(const Eigen::MatrixXd& K, const Eigen::MatrixXd& G,
                                          const Eigen::MatrixXd& M);

/// A candidate eigenpair for finishGyroscopicModes.
struct GyroscopicCandidate {
  std::complex<double> s;
  Eigen::VectorXcd x;       ///< approximate right vector
  Eigen::VectorXcd partner; ///< right vector at −s (gives the left vector), empty if unknown
};

/// Shared post-processing (eq. 17–20): quadratic Rayleigh quotient s of each x (kept if it
/// lowers the backward error), duplicates dropped and repeated frequencies orthogonalised in
/// the D-form, normalisation, phase, left vectors, signatures, backward errors; fills the mode
/// fields of `out` (ascending ω). Candidates with Im s < 0, or real s < 0, are dropped.
void finishGyroscopicModes(const Eigen::SparseMatrix<double>& K,
                           const Eigen::SparseMatrix<double>& G,
                           const Eigen::SparseMatrix<double>& M,
                           std::vector<GyroscopicCandidate> candidates, GyroscopicModeResult& out,
                           double clusterTolerance = 1e-6, double realPartTolerance = 1e-8);

} // namespace flexdyn::eig
