#include "solve/OutputLock.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/file.h>
#include <unistd.h>

namespace flexdyn::solve {

OutputLock::OutputLock(const std::filesystem::path& target) {
  const std::filesystem::path dir =
      target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  if (!std::filesystem::is_directory(dir)) return; // the write itself fails, and says why
  const std::filesystem::path lock = dir / ("." + target.filename().string() + ".lock");
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(target.string() + ": cannot make the lock file " + lock.string() +
                             ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  std::fprintf(stderr, "flexdyn: waiting for another flexdyn process writing %s (%s)\n",
               target.c_str(), lock.c_str());
  while (::flock(fd_, LOCK_EX) != 0)
    if (errno != EINTR) {
      const int e = errno;
      ::close(fd_);
      throw std::runtime_error(target.string() + ": cannot lock " + lock.string() + ": " +
                               std::strerror(e));
    }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_); // releases the lock
}

} // namespace flexdyn::solve
