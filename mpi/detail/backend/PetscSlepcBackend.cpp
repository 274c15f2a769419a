// The PETSc/SLEPc side of the SLEPc engine: MPIAIJ matrices, Krylov–Schur shift-invert (one
// target, or spectrum slicing over an interval) on Cholesky PCs factored by MUMPS's parallel
// LDLᵀ, and inertia counts from those factors. MUMPS ICNTL(13) = 1 keeps the root front off
// ScaLAPACK, so that the inertia of the factor (INFOG(12)) is exact on any number of ranks.
#include "mpi/detail/SlepcBackend.hpp"
#include "mpi/detail/backend/PetscCheck.hpp"

#include <slepceps.h>

#include <algorithm>
#include <string>
#include <vector>

namespace flexdyn::mpi::detail {

namespace {

std::string& recordedError() {
  static std::string text;
  return text;
}

} // namespace

PetscErrorCode recordingErrorHandler(MPI_Comm, int, const char* function, const char*,
                                     PetscErrorCode code, PetscErrorType type, const char* message,
                                     void*) {
  if (type == PETSC_ERROR_INITIAL)
    recordedError() = std::string(function ? function : "?") + ": " + (message ? message : "");
  return code;
}

std::string takeRecordedPetscError() {
  std::string text;
  text.swap(recordedError());
  return text;
}

namespace {

/// Cholesky on MUMPS with exact inertia for a PC (before PCSetUp).
void useMumpsLdlt(PC pc) {
  FLEXDYN_PETSC(PCSetType(pc, PCCHOLESKY));
  FLEXDYN_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  FLEXDYN_PETSC(PCFactorSetUpMatSolverType(pc));
  Mat F = nullptr;
  FLEXDYN_PETSC(PCFactorGetMatrix(pc, &F));
  FLEXDYN_PETSC(MatMumpsSetIcntl(F, 13, 1));  // inertia exact: no ScaLAPACK root
  FLEXDYN_PETSC(MatMumpsSetIcntl(F, 14, 50)); // +50 % workspace for delayed 2×2 pivots
}

class PetscSlepcBackend final : public SlepcBackend {
public:
  void initialize() override {
    PetscBool initialised = PETSC_FALSE;
    FLEXDYN_PETSC(SlepcInitialized(&initialised));
    if (!initialised) {
      // No argv: flexdyn's own options are not PETSc's. PETSC_OPTIONS (environment) tunes.
      FLEXDYN_PETSC(SlepcInitialize(nullptr, nullptr, nullptr, nullptr));
      ownsInitialization_ = true;
    }
    FLEXDYN_PETSC(PetscPushErrorHandler(recordingErrorHandler, nullptr));
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank_);
    MPI_Comm_size(PETSC_COMM_WORLD, &size_);
  }

  void finalize() override {
    destroyPencil();
    if (ownsInitialization_) FLEXDYN_PETSC(SlepcFinalize());
    ownsInitialization_ = false;
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void setPencil(const PencilCsr& p) override {
    destroyPencil();
    const std::int64_t share = p.n / size_, extra = p.n % size_;
    const std::int64_t first = rank_ * share + std::min<std::int64_t>(rank_, extra);
    const std::int64_t rows = share + (rank_ < extra ? 1 : 0);
    const std::int64_t base = p.rowStart[first];
    std::vector<PetscInt> offsets(static_cast<std::size_t>(rows) + 1), columns;
    for (std::int64_t i = 0; i <= rows; ++i)
      offsets[static_cast<std::size_t>(i)] = static_cast<PetscInt>(p.rowStart[first + i] - base);
    const std::int64_t nnz = p.rowStart[first + rows] - base;
    columns.resize(static_cast<std::size_t>(nnz));
    for (std::int64_t e = 0; e < nnz; ++e)
      columns[static_cast<std::size_t>(e)] = static_cast<PetscInt>(p.columns[base + e]);
    const auto create = [&](const double* values, Mat* A) {
      const auto local = static_cast<PetscInt>(rows), global = static_cast<PetscInt>(p.n);
      FLEXDYN_PETSC(MatCreateMPIAIJWithArrays(PETSC_COMM_WORLD, local, local, global, global,
                                              offsets.data(), columns.data(), values + base, A));
      FLEXDYN_PETSC(MatSetOption(*A, MAT_SYMMETRIC, PETSC_TRUE));
      FLEXDYN_PETSC(MatSetOption(*A, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
    };
    create(p.k, &K_);
    create(p.m, &M_);
    n_ = p.n;
  }

  std::int64_t countBelow(double sigma) override {
    Mat A = nullptr;
    PC pc = nullptr;
    try {
      FLEXDYN_PETSC(MatDuplicate(K_, MAT_COPY_VALUES, &A));
      FLEXDYN_PETSC(MatAXPY(A, -sigma, M_, SAME_NONZERO_PATTERN)); // K − σM
      FLEXDYN_PETSC(MatSetOption(A, MAT_SYMMETRIC, PETSC_TRUE));
      FLEXDYN_PETSC(PCCreate(PETSC_COMM_WORLD, &pc));
      FLEXDYN_PETSC(PCSetOperators(pc, A, A));
      useMumpsLdlt(pc);
      FLEXDYN_PETSC(PCSetUp(pc));
      PCFailedReason reason = PC_NOERROR;
      FLEXDYN_PETSC(PCGetFailedReason(pc, &reason));
      if (reason != PC_NOERROR)
        throw std::runtime_error("MUMPS LDL^T of K - sigma M failed at sigma = " +
                                 std::to_string(sigma) + " (" + PCFailedReasons[reason] + ")");
      Mat F = nullptr;
      FLEXDYN_PETSC(PCFactorGetMatrix(pc, &F));
      PetscInt negative = 0;
      FLEXDYN_PETSC(MatGetInertia(F, &negative, nullptr, nullptr)); // λ < σ
      FLEXDYN_PETSC(PCDestroy(&pc));
      FLEXDYN_PETSC(MatDestroy(&A));
      return negative;
    } catch (...) {
      PCDestroy(&pc);
      MatDestroy(&A);
      throw;
    }
  }

  EigenpairBatch nearest(double target, int count, const KrylovSchurControls& c) override {
    return run(c, [&](EPS eps) {
      FLEXDYN_PETSC(EPSSetTarget(eps, target));
      FLEXDYN_PETSC(EPSSetWhichEigenpairs(eps, EPS_TARGET_MAGNITUDE));
      FLEXDYN_PETSC(EPSSetDimensions(eps, count, PETSC_DEFAULT, PETSC_DEFAULT));
      return shiftInvert(eps, false);
    });
  }

  EigenpairBatch interval(double lower, double upper, const KrylovSchurControls& c) override {
    return run(c, [&](EPS eps) {
      FLEXDYN_PETSC(EPSSetInterval(eps, lower, upper));
      FLEXDYN_PETSC(EPSSetWhichEigenpairs(eps, EPS_ALL));
      if (c.partitions > 1)
        FLEXDYN_PETSC(EPSKrylovSchurSetPartitions(eps, static_cast<PetscInt>(c.partitions)));
      return shiftInvert(eps, true);
    });
  }

  ~PetscSlepcBackend() override = default; // finalize() releases the PETSc objects

private:
  /// Shift-and-invert with a direct MUMPS solve, and its KSP: the ST's, or Krylov–Schur's own
  /// when slicing, which counts with the inertia of every shift's factor (LDLᵀ).
  KSP shiftInvert(EPS eps, bool slicing) {
    ST st = nullptr;
    KSP ksp = nullptr;
    PC pc = nullptr;
    FLEXDYN_PETSC(EPSGetST(eps, &st));
    FLEXDYN_PETSC(STSetType(st, STSINVERT));
    FLEXDYN_PETSC(STSetMatStructure(st, SAME_NONZERO_PATTERN));
    if (slicing)
      FLEXDYN_PETSC(EPSKrylovSchurGetKSP(eps, &ksp));
    else
      FLEXDYN_PETSC(STGetKSP(st, &ksp));
    FLEXDYN_PETSC(KSPSetType(ksp, KSPPREONLY));
    FLEXDYN_PETSC(KSPGetPC(ksp, &pc));
    if (slicing) {
      useMumpsLdlt(pc);
    } else {
      FLEXDYN_PETSC(PCSetType(pc, PCCHOLESKY));
      FLEXDYN_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
    }
    return ksp;
  }

  /// One Krylov–Schur solve; `configure` sets the request and the ST and returns its KSP.
  template <class Configure> EigenpairBatch run(const KrylovSchurControls& c, Configure configure) {
    EPS eps = nullptr;
    Vec x = nullptr, all = nullptr;
    VecScatter gather = nullptr;
    const auto release = [&] {
      VecScatterDestroy(&gather);
      VecDestroy(&all);
      VecDestroy(&x);
      EPSDestroy(&eps);
    };
    try {
      FLEXDYN_PETSC(EPSCreate(PETSC_COMM_WORLD, &eps));
      FLEXDYN_PETSC(EPSSetOperators(eps, K_, M_));
      FLEXDYN_PETSC(EPSSetProblemType(eps, EPS_GHEP));
      FLEXDYN_PETSC(EPSSetType(eps, EPSKRYLOVSCHUR));
      FLEXDYN_PETSC(EPSSetTolerances(eps, c.tolerance, c.maxIterations));
      KSP ksp = configure(eps);
      FLEXDYN_PETSC(EPSSetFromOptions(eps)); // PETSC_OPTIONS may tune (-eps_krylovschur_...)
      FLEXDYN_PETSC(EPSSolve(eps));

      EigenpairBatch b;
      EPSConvergedReason reason = EPS_CONVERGED_ITERATING;
      FLEXDYN_PETSC(EPSGetConvergedReason(eps, &reason));
      b.converged = reason > 0;
      PetscInt its = 0, solves = 0, nconv = 0;
      FLEXDYN_PETSC(EPSGetIterationNumber(eps, &its));
      FLEXDYN_PETSC(KSPGetTotalIterations(ksp, &solves)); // preonly: one per solve
      b.iterations = static_cast<int>(its);
      b.solves = static_cast<int>(solves);
      EPSWhich which = EPS_ALL;
      FLEXDYN_PETSC(EPSGetWhichEigenpairs(eps, &which));
      b.factorizations = 1;
      if (which == EPS_ALL) {
        PetscInt ns = 0, *inertias = nullptr;
        PetscReal* shifts = nullptr;
        FLEXDYN_PETSC(EPSKrylovSchurGetInertias(eps, &ns, &shifts, &inertias));
        b.shifts.assign(shifts, shifts + ns);
        b.inertias.assign(inertias, inertias + ns);
        PetscFree(shifts);
        PetscFree(inertias);
        b.factorizations = static_cast<int>(ns);
      }

      FLEXDYN_PETSC(EPSGetConverged(eps, &nconv));
      FLEXDYN_PETSC(MatCreateVecs(K_, &x, nullptr));
      FLEXDYN_PETSC(VecScatterCreateToAll(x, &gather, &all));
      b.lambda.resize(static_cast<std::size_t>(nconv));
      b.vectors.resize(static_cast<std::size_t>(nconv * n_));
      for (PetscInt i = 0; i < nconv; ++i) {
        PetscScalar lambda = 0;
        FLEXDYN_PETSC(EPSGetEigenpair(eps, i, &lambda, nullptr, x, nullptr));
        b.lambda[static_cast<std::size_t>(i)] = PetscRealPart(lambda);
        FLEXDYN_PETSC(VecScatterBegin(gather, x, all, INSERT_VALUES, SCATTER_FORWARD));
        FLEXDYN_PETSC(VecScatterEnd(gather, x, all, INSERT_VALUES, SCATTER_FORWARD));
        const PetscScalar* values = nullptr;
        FLEXDYN_PETSC(VecGetArrayRead(all, &values));
        std::copy(values, values + n_, b.vectors.begin() + i * n_);
        FLEXDYN_PETSC(VecRestoreArrayRead(all, &values));
      }
      release();
      return b;
    } catch (...) {
      release();
      throw;
    }
  }

  void destroyPencil() {
    if (K_) MatDestroy(&K_);
    if (M_) MatDestroy(&M_);
  }

  Mat K_ = nullptr, M_ = nullptr;
  std::int64_t n_ = 0;
  int rank_ = 0, size_ = 1;
  bool ownsInitialization_ = false;
};

} // namespace

} // namespace flexdyn::mpi::detail

extern "C" __attribute__((visibility("default"))) flexdyn::mpi::detail::SlepcBackend*
flexdyn_create_slepc_backend() {
  return new flexdyn::mpi::detail::PetscSlepcBackend();
}
