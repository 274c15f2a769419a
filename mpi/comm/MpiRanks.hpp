// MPI ranks for `flexdyn sweep` under mpirun (docs/sweep.md "MPI"): only MPI (no PETSc), from
// a module loaded with its own symbol scope (detail/RanksBackend.hpp), built when CMake finds
// MPI and the build is not a sanitizer build (which cannot use RTLD_DEEPBIND). Without it a
// program started by mpirun on several ranks says so instead of running every case on each.
#pragma once

#include "mpi/comm/detail/RanksBackend.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::mpi {

/// The MPI module is missing or cannot start.
class MpiUnavailable : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The number of ranks mpirun started (Open MPI's OMPI_COMM_WORLD_SIZE, else PMI_SIZE); 1 for
/// a process not started by mpirun.
int launchedRanks();

class MpiRanks {
public:
  /// Loads the module ($FLEXDYN_MPI_MODULE, else lib/ beside the program's bin/, else the build
  /// tree's) and initialises MPI; MpiUnavailable when either fails or MPI was not built.
  MpiRanks();
  /// Finalises, except while an exception unwinds (the other ranks may wait in a collective:
  /// the non-zero exit lets mpirun stop them).
  ~MpiRanks();
  MpiRanks(const MpiRanks&) = delete;
  MpiRanks& operator=(const MpiRanks&) = delete;

  int rank() const { return backend_->rank(); }
  int size() const { return backend_->size(); }
  void barrier() { backend_->barrier(); }
  std::vector<std::string> gather(const std::string& bytes) { return backend_->gather(bytes); }
  std::string broadcast(const std::string& bytes) { return backend_->broadcast(bytes); }

private:
  std::unique_ptr<detail::RanksBackend> backend_;
};

} // namespace flexdyn::mpi
