#pragma once
// A flexdyn run stopped by a signal (the interruption tests of `simulate` and `transient`): the
// signal goes a fixed time after the run starts streaming to its temporary output, so that it
// lands mid-run on a fast machine and on a loaded one alike; and runs stopped at random times.
#include "solve/ResultsReader.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <gtest/gtest.h>
#include <random>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace flexdyn::test {

/// Starts `flexdyn ARGS` in `dir`, its stderr into `errFile` there; returns its pid.
inline pid_t spawnFlexdyn(const std::filesystem::path& dir, const std::vector<std::string>& args,
                          const std::string& errFile) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    const int fd = open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(FLEXDYN_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(FLEXDYN_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits (up to `timeout`) until `ready()`, sends `signal` to `pid` after `delay` and returns
/// its wait status (or the status of a run that ended first).
template <class Ready>
int signalWhen(pid_t pid, Ready&& ready, int signal, std::chrono::microseconds delay,
               std::chrono::seconds timeout = std::chrono::seconds(60)) {
  int status = 0;
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until && !ready()) {
    if (waitpid(pid, &status, WNOHANG) == pid) return status; // ended first
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  std::this_thread::sleep_for(delay);
  kill(pid, signal);
  waitpid(pid, &status, 0);
  return status;
}

/// Starts `flexdyn ARGS` in `dir` (stderr into OUT.err there), waits until it streams to its
/// temporary `.OUT.tmp-*` (it is integrating), sends `signal` after `delay` and returns the wait
/// status (or the status of a run that ended first).
inline int signalAfterStreaming(const std::filesystem::path& dir,
                                const std::vector<std::string>& args, const std::string& out,
                                int signal, std::chrono::microseconds delay) {
  const pid_t pid = spawnFlexdyn(dir, args, out + ".err");
  const auto streaming = [&] {
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().filename().string().rfind("." + out + ".tmp-", 0) == 0) return true;
    return false;
  };
  return signalWhen(pid, streaming, signal, delay);
}

/// Every float series of `a` (not the checkpoint an interrupted run keeps, nor the ids) equals
/// `b`'s bit for bit; returns how many there are.
inline std::size_t expectSameSeries(const solve::ResultsReader& a, const solve::ResultsReader& b) {
  const auto series = [](const solve::ResultsReader& r) {
    std::vector<std::string> paths = r.datasets();
    std::erase_if(paths, [](const std::string& p) {
      return p.rfind("/checkpoint/", 0) == 0 || p.ends_with("/id") || p.ends_with("/dofs");
    });
    return paths;
  };
  const std::vector<std::string> paths = series(a);
  EXPECT_EQ(paths, series(b));
  for (const std::string& p : paths) {
    const auto x = a.read(p), y = b.read(p);
    EXPECT_EQ(x.dims, y.dims) << p;
    EXPECT_EQ(x.values, y.values) << p;
  }
  return paths.size();
}

/// A run that `signal` stopped (its wait status `status`) exited 128 + the signal's number, said
/// `said` and "wrote OUT (status = interrupted)" on stderr (OUT.err in `dir`), left no temporary
/// and a results file marked interrupted holding a part of the run, up to before `end`.
inline void expectInterrupted(int status, int signal, const std::filesystem::path& dir,
                              const std::string& out, const std::string& said, double end) {
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
  const std::string err = slurp(dir / (out + ".err"));
  EXPECT_NE(err.find(said), std::string::npos) << err;
  EXPECT_NE(err.find("wrote " + out + " (status = interrupted)"), std::string::npos) << err;
  expectNoTemporaries(dir);
  const solve::ResultsReader cut(dir / out);
  EXPECT_EQ(cut.status(), "interrupted");
  EXPECT_GT(cut.time().back(), 0.0);
  EXPECT_LT(cut.time().back(), end);
  EXPECT_NE(cut.incompleteWarning().find("results end at t = "), std::string::npos);
}

/// A run killed by SIGKILL (its wait status `status`) left `out` in `dir` as it was, `before`,
/// and the one temporary it was streaming to, which readers refuse by name; removes it.
inline void expectKilledRunLeftThePreviousFile(int status, const std::filesystem::path& dir,
                                               const std::string& out, const std::string& before) {
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(slurp(dir / out), before); // the previous results, untouched
  std::vector<std::filesystem::path> temporaries;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().rfind("." + out + ".tmp-", 0) == 0)
      temporaries.push_back(e.path());
  ASSERT_EQ(temporaries.size(), 1u);
  try {
    const solve::ResultsReader partial(temporaries[0]);
    ADD_FAILURE() << "a killed run's temporary was read as results";
  } catch (const solve::ResultsReadError& e) {
    // HDF5 may or may not open it; either way it is refused by name.
    EXPECT_NE(std::string(e.what()).find(temporaries[0].string()), std::string::npos) << e.what();
  }
  std::filesystem::remove(temporaries[0]);
}

/// Stops runs at random delays below `longest` until `wanted` were interrupted (in at most three
/// times as many tries): `stop(delay)` starts one streaming to `cut`, sends it SIGINT `delay`
/// after it streams and returns the wait status (signalAfterStreaming); `resumed(tStop)` follows
/// each interrupted one, with the time of its last output. A run that finished first shrinks
/// the delays. Returns the runs interrupted.
template <class Stop, class Resumed>
int interruptAtRandom(const std::filesystem::path& cut, int wanted,
                      std::chrono::microseconds longest, unsigned seed, Stop&& stop,
                      Resumed&& resumed) {
  std::mt19937 random(seed);
  auto most = static_cast<double>(longest.count());
  int interrupted = 0;
  for (int attempt = 0; attempt < 3 * wanted && interrupted < wanted; ++attempt) {
    const auto delay = std::chrono::microseconds(
        static_cast<long>(std::uniform_real_distribution<double>(0.0, most)(random)));
    std::filesystem::remove(cut);
    const int status = stop(delay);
    const bool done =
        std::filesystem::exists(cut) && solve::ResultsReader(cut).status() == "complete";
    // Finished first: exited, or took the signal on its way out (the guard gone).
    if (done && (WIFSIGNALED(status) || WEXITSTATUS(status) == 0)) {
      most *= 0.7;
      continue;
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 128 + SIGINT) {
      ADD_FAILURE() << "wait status " << status << ": " << slurp(cut.string() + ".err");
      return interrupted;
    }
    ++interrupted;
    resumed(solve::ResultsReader(cut).time().back());
  }
  return interrupted;
}

} // namespace flexdyn::test
