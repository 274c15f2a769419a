#include "mpi/comm/MpiRanks.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace flexdyn::mpi {

namespace {

constexpr const char* kModuleName = "libflexdyn_mpi_ranks.so";

std::filesystem::path modulePath() {
  if (const char* path = std::getenv("FLEXDYN_MPI_MODULE"); path && *path) return path;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = self.parent_path().parent_path() / "lib" / kModuleName;
    if (std::filesystem::exists(beside, ec)) return beside;
  }
  return FLEXDYN_MPI_RANKS_MODULE; // "" when the build found no MPI
}

} // namespace

int launchedRanks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name); v && *v) {
      char* end = nullptr;
      const long n = std::strtol(v, &end, 10);
      if (*end == '\0' && n >= 1 && n < 1000000) return static_cast<int>(n);
    }
  return 1;
}

MpiRanks::MpiRanks() {
  const std::filesystem::path path = modulePath();
  if (path.empty())
    throw MpiUnavailable("this flexdyn was built without MPI (install libopenmpi-dev, "
                         "reconfigure and rebuild; not in a FLEXDYN_SANITIZE build)");
  // Never dlclose'd: MPI and its plugins stay mapped until the process exits. RTLD_DEEPBIND:
  // the module's MPI calls reach Open MPI, not the libmpiseq stubs the program links.
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
  if (!module) {
    const char* why = dlerror();
    throw MpiUnavailable("cannot load the MPI module " + path.string() + ": " +
                         (why ? why : "unknown dlopen error"));
  }
  // Open MPI reads its OMPI_* variables through libc's environ: the program must not hold a
  // copy of its own (code built without -fPIC that names environ).
  if (const void* libcEnviron = dlsym(module, "environ"); libcEnviron && libcEnviron != &environ)
    throw MpiUnavailable("cannot start MPI: this program keeps a copy of environ (build the "
                         "code that names environ with -fPIC)");
  auto create = reinterpret_cast<detail::CreateRanks>(dlsym(module, detail::kCreateRanksSymbol));
  if (!create)
    throw MpiUnavailable(path.string() + " has no " + detail::kCreateRanksSymbol +
                         " (not the flexdyn MPI module)");
  backend_.reset(create());
  try {
    backend_->initialize();
  } catch (const std::exception& e) {
    throw MpiUnavailable(std::string("MPI: cannot initialise: ") + e.what());
  }
}

MpiRanks::~MpiRanks() {
  if (std::uncaught_exceptions() > 0 && backend_->size() > 1) return;
  try {
    backend_->finalize();
  } catch (const std::exception&) { // nothing to report to at exit
  }
}

} // namespace flexdyn::mpi
