#include "CaseProcesses.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sched.h>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace flexdyn::cli {

namespace {

struct Running {
  CaseJob job;
  pid_t pid = 0;
  bool signalled = false; // the sweep passed its interrupt on
};

/// Starts the case's simulate; its pid.
pid_t start(const CaseJob& job) {
  const std::string dir = job.dir.string(), f = job.folder.string();
  const std::string scenario = f + "/scenario.toml", results = f + "/results.h5",
                    listing = f + "/listing.txt", log = f + "/log.txt";
  const char* argv[] = {"flexdyn",       "simulate",  scenario.c_str(), "--out",
                        results.c_str(), "--listing", listing.c_str(),  "-q",
                        nullptr};
  const pid_t pid = fork();
  if (pid < 0)
    throw std::runtime_error(std::string("cannot start a case: fork: ") + std::strerror(errno));
  if (pid > 0) return pid;
  // The child: only async-signal-safe calls until exec.
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigaction(SIGINT, &dfl, nullptr);
  sigaction(SIGTERM, &dfl, nullptr);
  if (chdir(dir.c_str()) != 0) _exit(126);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) _exit(126);
  dup2(fd, 1);
  dup2(fd, 2);
  const int null = open("/dev/null", O_RDONLY);
  if (null >= 0) dup2(null, 0);
  execv("/proc/self/exe", const_cast<char* const*>(argv));
  _exit(127);
}

/// simulate's error line from the case's log ("flexdyn: error: " taken off), else its last line.
std::string errorLine(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, error, last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    constexpr std::string_view kError = "flexdyn: error: ";
    if (line.rfind(kError, 0) == 0) error = line.substr(kError.size());
  }
  return error.empty() ? last : error;
}

CaseExit ended(const Running& r, int status) {
  CaseExit e{r.job.index, solve::CaseStatus::Failed, ""};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    e.status = solve::CaseStatus::Ok;
  } else if (r.signalled) {
    e.status = solve::CaseStatus::Interrupted;
    e.message = "interrupted by the sweep's signal";
  } else if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    e.message = "killed by signal " + std::to_string(s) + " (" + strsignal(s) + ")";
  } else {
    const int code = WEXITSTATUS(status);
    e.message = code == 127 ? "cannot run /proc/self/exe simulate"
                            : errorLine(r.job.dir / r.job.folder / "log.txt");
    if (e.message.empty())
      e.message = "flexdyn simulate exited with status " + std::to_string(code);
  }
  return e;
}

} // namespace

std::size_t availableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

void runCases(const std::vector<CaseJob>& cases, std::size_t jobs,
              const volatile std::sig_atomic_t* interrupt,
              const std::function<void(const CaseExit&)>& done) {
  std::vector<Running> running;
  std::size_t next = 0;
  while (next < cases.size() || !running.empty()) {
    const int signal = interrupt ? *interrupt : 0;
    if (signal != 0) {
      next = cases.size();
      for (Running& r : running)
        if (!r.signalled) {
          kill(r.pid, signal);
          r.signalled = true;
        }
    }
    while (next < cases.size() && running.size() < std::max<std::size_t>(jobs, 1)) {
      running.push_back({cases[next], start(cases[next]), false});
      ++next;
    }
    bool any = false;
    for (std::size_t i = 0; i < running.size();) {
      int status = 0;
      const pid_t p = waitpid(running[i].pid, &status, WNOHANG);
      if (p == running[i].pid) {
        const Running r = running[i];
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
        CaseExit e = ended(r, status);
        e.running = running.size();
        done(e);
        any = true;
      } else {
        ++i;
      }
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(20)); // a signal cuts it short
  }
}

} // namespace flexdyn::cli
