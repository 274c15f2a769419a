#pragma once
// Serialises flexdyn processes that write the same file (a modal database in `modes` and
// `select`, the results of `simulate`, a scenario's component cache): an exclusive advisory lock
// (flock) on ".<name>.lock" beside it, held while alive. A second writer waits for the first,
// and says so on stderr, instead of racing it: two `modes` runs adding components to one
// database would otherwise each write the database as they read it, and the last rename would
// drop the other's component. The lock file stays (removing it would let a waiting writer lock a
// file that a new one no longer sees).

#include <filesystem>

namespace flexdyn::solve {

class OutputLock {
public:
  /// Waits for and takes the lock of `target`; std::runtime_error if the lock file cannot be
  /// made (a read-only directory). No lock when the directory is missing: the write fails.
  explicit OutputLock(const std::filesystem::path& target);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

private:
  int fd_ = -1;
};

} // namespace flexdyn::solve
