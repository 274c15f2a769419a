// flexdyn modes --engine arpack|slepc: the real-mode engine of one run. arpack (the default)
// is eig::RealModeSolver and never touches MPI; slepc starts an MPI/SLEPc session
// (mpi/MpiSession.hpp) for the run and puts mpi::SlepcModeSolver in the extraction's hook.
#pragma once

#include "synth/ComponentModeBuilder.hpp"

#include <memory>
#include <string>

namespace flexdyn::cli {

class ModeEngine {
public:
  /// "arpack" or "slepc". Throws UsageError for another name, std::runtime_error when slepc is
  /// not in this build, mpi::SlepcEngineError when it cannot start.
  explicit ModeEngine(const std::string& name);
  ~ModeEngine();
  ModeEngine(const ModeEngine&) = delete;
  ModeEngine& operator=(const ModeEngine&) = delete;

  bool distributed() const { return session_ != nullptr; }
  /// Rank 0, or the only process: the one that prints and writes.
  bool isRoot() const;
  int ranks() const;
  /// Sets options.engine for slepc; leaves the default engine otherwise.
  void install(synth::ModeExtractionOptions& options);

private:
  struct Session;
  std::unique_ptr<Session> session_;
};

} // namespace flexdyn::cli
