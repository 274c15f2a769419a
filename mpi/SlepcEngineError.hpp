// Typed exception of the SLEPc engine: the engine cannot be loaded or started, or a PETSc/SLEPc
// call failed (the message names the call and carries PETSc's text). Numerical outcomes (missing
// modes, a Sturm mismatch) are reported through eig::SolveStatus, never thrown.
#pragma once

#include <stdexcept>
#include <string>

namespace flexdyn::mpi {

class SlepcEngineError : public std::runtime_error {
public:
  explicit SlepcEngineError(const std::string& what) : std::runtime_error(what) {}
};

} // namespace flexdyn::mpi
