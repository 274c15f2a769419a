#include "mpi/detail/BackendLoader.hpp"

#include "mpi/SlepcEngineError.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace flexdyn::mpi::detail {

namespace {

std::filesystem::path backendPath() {
  if (const char* path = std::getenv("FLEXDYN_SLEPC_BACKEND"); path && *path) return path;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = self.parent_path().parent_path() / "lib" / "libflexdyn_slepc_backend.so";
    if (std::filesystem::exists(beside, ec)) return beside;
  }
  return FLEXDYN_SLEPC_BACKEND;
}

} // namespace

std::unique_ptr<SlepcBackend> loadSlepcBackend() {
  const std::filesystem::path path = backendPath();
  // Never dlclose'd: MPI and its plugins must stay mapped until the process exits.
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
  if (!module) {
    const char* why = dlerror();
    throw SlepcEngineError("cannot load the SLEPc engine " + path.string() + ": " +
                           (why ? why : "unknown dlopen error"));
  }
  // The module sees libc's environ; a program with its own copy (a copy relocation of code
  // built without -fPIC that names environ) would hand Open MPI an environment that is not
  // the one getenv() reads.
  if (const void* libcEnviron = dlsym(module, "environ"); libcEnviron && libcEnviron != &environ)
    throw SlepcEngineError("cannot start the SLEPc engine: this program keeps a copy of environ "
                           "(build the code that names environ with -fPIC)");
  auto create = reinterpret_cast<CreateBackend>(dlsym(module, kCreateBackendSymbol));
  if (!create)
    throw SlepcEngineError(path.string() + " has no " + kCreateBackendSymbol +
                           " (not a flexdyn SLEPc engine)");
  return std::unique_ptr<SlepcBackend>(create());
}

} // namespace flexdyn::mpi::detail
