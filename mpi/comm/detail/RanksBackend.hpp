// The interface between flexdyn_comm (MpiRanks.hpp) and the MPI module
// (detail/module/OpenMpiRanks.cpp), which is loaded at run time with its own symbol scope, as
// the SLEPc engine's is (mpi/detail/BackendLoader.hpp): the program links sequential MUMPS's
// libmpiseq, whose MPI_Init and MPI_Comm_rank are stubs. Plain types only; every call but
// rank() and size() is collective over MPI_COMM_WORLD.
#pragma once

#include <string>
#include <vector>

namespace flexdyn::mpi::detail {

class RanksBackend {
public:
  virtual ~RanksBackend() = default;
  /// MPI_Init (when MPI is not initialised yet) / MPI_Finalize (when initialize did MPI_Init).
  virtual void initialize() = 0;
  virtual void finalize() = 0;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void barrier() = 0;
  /// Every rank's bytes on rank 0, in rank order (empty elsewhere).
  virtual std::vector<std::string> gather(const std::string& bytes) = 0;
  /// Rank 0's bytes on every rank.
  virtual std::string broadcast(const std::string& bytes) = 0;
};

/// The module's one exported symbol: `extern "C" RanksBackend* flexdyn_create_mpi_ranks()`.
inline constexpr const char* kCreateRanksSymbol = "flexdyn_create_mpi_ranks";
using CreateRanks = RanksBackend* (*)();

} // namespace flexdyn::mpi::detail
