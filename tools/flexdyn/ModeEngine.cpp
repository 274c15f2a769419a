#include "ModeEngine.hpp"

#include "Command.hpp"

#include <stdexcept>

#ifdef FLEXDYN_HAVE_SLEPC
#include "mpi/MpiSession.hpp"
#include "mpi/SlepcModeSolver.hpp"
#endif

namespace flexdyn::cli {

#ifdef FLEXDYN_HAVE_SLEPC
struct ModeEngine::Session {
  mpi::MpiSession mpi;
};
#else
struct ModeEngine::Session {};
#endif

ModeEngine::ModeEngine(const std::string& name) {
  if (name == "arpack") return;
  if (name != "slepc") throw UsageError{"--engine is arpack or slepc, not '" + name + "'"};
#ifdef FLEXDYN_HAVE_SLEPC
  session_ = std::make_unique<Session>();
#else
  throw std::runtime_error("the SLEPc engine is not in this build (built without "
                           "MPI/PETSc/SLEPc: install libslepc-real-dev and rebuild)");
#endif
}

ModeEngine::~ModeEngine() = default;

#ifdef FLEXDYN_HAVE_SLEPC
bool ModeEngine::isRoot() const {
  return !session_ || session_->mpi.isRoot();
}

int ModeEngine::ranks() const {
  return session_ ? session_->mpi.size() : 1;
}

void ModeEngine::install(synth::ModeExtractionOptions& options) {
  if (!session_) return;
  options.engine = [&session = session_->mpi](
                       const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                       const eig::ModeRequest& request, const eig::RealModeOptions& ro) {
    mpi::SlepcModeSolver solver(session, K, M, ro);
    return solver.solve(request);
  };
}
#else
bool ModeEngine::isRoot() const {
  return true;
}

int ModeEngine::ranks() const {
  return 1;
}

void ModeEngine::install(synth::ModeExtractionOptions&) {}
#endif

} // namespace flexdyn::cli
