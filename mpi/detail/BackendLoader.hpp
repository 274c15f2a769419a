// Loads the PETSc/SLEPc module (libflexdyn_slepc_backend.so) into its own symbol scope.
//
// flexdyn_eigen links Debian's sequential MUMPS, whose libmpiseq stubs define MPI_Init,
// mpi_*_ and ScaLAPACK names; PETSc links the parallel MUMPS under the same unversioned names
// (dmumps_c, ...), the real MPI and ScaLAPACK. Linked into one program, one set would serve
// both. dlopen(RTLD_LOCAL | RTLD_DEEPBIND) makes the module and the libraries it brings resolve
// within themselves first, so that the default engine keeps its MUMPS and PETSc gets its own.
#pragma once

#include "mpi/detail/SlepcBackend.hpp"

#include <memory>
#include <string>

namespace flexdyn::mpi::detail {

/// The module's path: $FLEXDYN_SLEPC_BACKEND, else lib/ beside the program's bin/, else the
/// build tree's. Throws SlepcEngineError when it cannot be loaded.
std::unique_ptr<SlepcBackend> loadSlepcBackend();

} // namespace flexdyn::mpi::detail
