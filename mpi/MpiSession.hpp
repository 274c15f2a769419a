// One MPI/SLEPc session of the SLEPc engine: loads the engine's module, SlepcInitialize on
// construction (MPI_Init when not yet initialised), SlepcFinalize on destruction. Only the
// SLEPc engine creates one: the default engine never touches MPI.
#pragma once

#include "mpi/detail/SlepcBackend.hpp"

#include <memory>

namespace flexdyn::mpi {

class MpiSession {
public:
  /// Throws SlepcEngineError when the engine cannot be loaded or started.
  MpiSession();
  /// Finalises, except while an exception unwinds on several ranks: the others may wait in a
  /// collective, and the non-zero exit lets mpirun stop them.
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return backend_->rank(); }
  int size() const { return backend_->size(); }
  bool isRoot() const { return rank() == 0; }
  detail::SlepcBackend& backend() { return *backend_; }

private:
  std::unique_ptr<detail::SlepcBackend> backend_;
};

} // namespace flexdyn::mpi
