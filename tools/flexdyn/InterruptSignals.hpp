#pragma once
// SIGINT and SIGTERM during a long command: the first sets a flag that the run polls (it stops
// at its next output and keeps what it has, marked "interrupted"); a second one ends the
// process at once, as without the guard.

#include <csignal>

namespace flexdyn::cli {

class InterruptSignals {
public:
  /// Installs the handlers; the destructor restores the previous ones.
  InterruptSignals();
  ~InterruptSignals();
  InterruptSignals(const InterruptSignals&) = delete;
  InterruptSignals& operator=(const InterruptSignals&) = delete;

  /// The number of the signal received, 0 while none: for SimulationOptions::interrupt.
  const volatile std::sig_atomic_t* flag() const;
  /// The exit code of a command stopped by the signal: 128 + its number.
  int exitCode() const;

private:
  struct sigaction previousInt_ {
  }, previousTerm_{};
};

} // namespace flexdyn::cli
