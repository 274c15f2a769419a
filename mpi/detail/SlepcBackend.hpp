// The interface between flexdyn_mpi and the PETSc/SLEPc module (mpi/detail/backend/), which is
// loaded at run time with its own symbol scope (BackendLoader.hpp). Plain types only: the
// module links neither Eigen nor flexdyn_eigen. Every call but rank()/size() is collective.
#pragma once

#include <cstdint>
#include <vector>

namespace flexdyn::mpi::detail {

/// K and M of one symmetric pencil on one pattern (both triangles, rows sorted), as CSR: row i
/// holds columns columns[rowStart[i] .. rowStart[i+1]). Every rank passes the whole matrices.
struct PencilCsr {
  std::int64_t n = 0;
  const std::int64_t* rowStart = nullptr; ///< n + 1 offsets
  const std::int64_t* columns = nullptr;
  const double* k = nullptr;
  const double* m = nullptr;
};

struct KrylovSchurControls {
  double tolerance = 1e-12; ///< SLEPc's relative residual tolerance
  int maxIterations = 300;  ///< restarts per run
  int partitions = 1;       ///< spectrum-slicing partitions (EPSKrylovSchurSetPartitions)
};

/// Eigenpairs of K φ = λ M φ from one Krylov–Schur run, gathered on every rank.
struct EigenpairBatch {
  std::vector<double> lambda;
  std::vector<double> vectors; ///< n × lambda.size(), column-major
  bool converged = true;       ///< false: SLEPc stopped short (iteration limit)
  /// Spectrum slicing only: the shifts factorised and their inertias (eigenvalues below each).
  std::vector<double> shifts;
  std::vector<std::int64_t> inertias;
  int factorizations = 0;
  int iterations = 0;
  int solves = 0; ///< applications of (K − σM)⁻¹
};

/// Failed PETSc/SLEPc calls throw std::runtime_error carrying PETSc's message.
class SlepcBackend {
public:
  virtual ~SlepcBackend() = default;
  /// SlepcInitialize (MPI_Init when MPI is not yet initialised) / SlepcFinalize.
  virtual void initialize() = 0;
  virtual void finalize() = 0;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Distributes the pencil (each rank keeps its block of rows).
  virtual void setPencil(const PencilCsr& pencil) = 0;
  /// Number of eigenvalues below σ: the inertia of a MUMPS LDLᵀ of K − σM.
  virtual std::int64_t countBelow(double sigma) = 0;
  /// The `count` eigenvalues nearest `target` (shift-invert about it).
  virtual EigenpairBatch nearest(double target, int count, const KrylovSchurControls& c) = 0;
  /// Every eigenvalue in [lower, upper] by spectrum slicing.
  virtual EigenpairBatch interval(double lower, double upper, const KrylovSchurControls& c) = 0;
};

/// The module's one exported symbol: `extern "C" SlepcBackend* flexdyn_create_slepc_backend()`.
inline constexpr const char* kCreateBackendSymbol = "flexdyn_create_slepc_backend";
using CreateBackend = SlepcBackend* (*)();

} // namespace flexdyn::mpi::detail
