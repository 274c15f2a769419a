#pragma once
// The cases of a sweep run as child processes of this program (docs/sweep.md "Parallel"): each
// is `flexdyn simulate F/scenario.toml --out F/results.h5 --listing F/listing.txt -q` from the
// sweep's DIR, F its folder there (so that messages name cases/NNNN/scenario.toml), by
// /proc/self/exe (the same executable), its stdout and stderr into F/log.txt, at most
// `jobs` at once. A case's crash, even by a signal, ends only its process: it is that case's
// failure. Each child is in a process group of its own (a terminal's Ctrl-C reaches the sweep,
// which passes one signal on) and gets SIGTERM if the sweep dies.

#include "solve/SweepTableWriter.hpp"

#include <csignal>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace flexdyn::cli {

struct CaseJob {
  std::size_t index = 0;        // 1-based
  std::filesystem::path dir;    // the sweep's DIR: the process's working directory
  std::filesystem::path folder; // relative to dir ("cases/0007"): holds scenario.toml
};

/// How a case's process ended: Ok (exit 0: results.h5 is complete), Failed (with simulate's
/// error line, or the signal that killed it) or Interrupted (it got the sweep's signal).
struct CaseExit {
  std::size_t index = 0;
  solve::CaseStatus status = solve::CaseStatus::Failed;
  std::string message;
  std::size_t running = 0; // cases still running as this one ended
};

/// Runs `cases` in order, `jobs` at a time; `done` gets each as it ends. Once `*interrupt` is
/// non-zero (InterruptSignals) no case starts, the running ones get that signal and are waited
/// for, and the cases not started are not reported. std::runtime_error if a process cannot be
/// started.
void runCases(const std::vector<CaseJob>& cases, std::size_t jobs,
              const volatile std::sig_atomic_t* interrupt,
              const std::function<void(const CaseExit&)>& done);

/// The cores this process may use (sched_getaffinity), at least 1.
std::size_t availableCores();

} // namespace flexdyn::cli
