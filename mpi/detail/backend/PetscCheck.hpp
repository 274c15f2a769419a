// Every PETSc/SLEPc return code checked: FLEXDYN_PETSC(call) throws std::runtime_error naming
// the call and carrying PETSc's own first message (recorded by recordingErrorHandler).
#pragma once

#include <petscsys.h>

#include <stdexcept>
#include <string>

namespace flexdyn::mpi::detail {

/// PETSc error handler that prints nothing and keeps the first message of the error's trace.
PetscErrorCode recordingErrorHandler(MPI_Comm comm, int line, const char* function,
                                     const char* file, PetscErrorCode code, PetscErrorType type,
                                     const char* message, void* context);

/// The message recordingErrorHandler kept for the last error (and forgets it).
std::string takeRecordedPetscError();

inline void checkPetsc(PetscErrorCode code, const char* call) {
  if (code == 0) return;
  std::string text = takeRecordedPetscError();
  if (text.empty()) {
    const char* generic = nullptr;
    PetscErrorMessage(code, &generic, nullptr);
    text = generic ? generic : "unknown PETSc error";
  }
  throw std::runtime_error(std::string(call) + ": " + text + " (PETSc error " +
                           std::to_string(static_cast<int>(code)) + ")");
}

} // namespace flexdyn::mpi::detail

#define FLEXDYN_PETSC(call) ::flexdyn::mpi::detail::checkPetsc((call), #call)
