#include "mpi/MpiSession.hpp"

#include "mpi/SlepcEngineError.hpp"
#include "mpi/detail/BackendLoader.hpp"

#include <exception>
#include <string>

namespace flexdyn::mpi {

MpiSession::MpiSession() : backend_(detail::loadSlepcBackend()) {
  try {
    backend_->initialize();
  } catch (const std::exception& e) {
    throw SlepcEngineError(std::string("SLEPc engine: cannot initialise: ") + e.what());
  }
}

MpiSession::~MpiSession() {
  if (std::uncaught_exceptions() > 0 && backend_->size() > 1) return;
  try {
    backend_->finalize();
  } catch (const std::exception&) { // nothing to report to at exit
  }
}

} // namespace flexdyn::mpi
