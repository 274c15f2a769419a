#pragma once
// Scratch directories and runs of the flexdyn binary (or any shell command) for the end-to-end
// tests: exit status, stdout and stderr, captured in files in the test's directory.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace flexdyn::test {

struct RunResult {
  int status = -1; // exit status, -1 if the command did not exit normally
  std::string out, err;
};

/// The whole file, bytes as they are ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A new, empty directory under the system's temporary one: NAME-PID, or NAME-PID-TEST with the
/// running test's name (per-test directories).
inline std::filesystem::path emptyDirectory(const std::string& name, bool perTest = false) {
  std::string leaf = name + "-" + std::to_string(::getpid());
  if (perTest)
    leaf += std::string("-") + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::filesystem::path d = std::filesystem::temp_directory_path() / leaf;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// A failed run leaves no temporary output (`.name.tmp-*`) in `dir`.
inline void expectNoTemporaries(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

/// Runs the shell command line from `dir` (relative paths are under it).
inline RunResult runCommand(const std::string& commandLine, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && " + commandLine + " >'" + out.string() +
                          "' 2>'" + err.string() + "'";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

/// `flexdyn ARGS`, run from `dir`.
inline RunResult runFlexdyn(const std::string& args, const std::filesystem::path& dir) {
  return runCommand(std::string(FLEXDYN_BINARY) + " " + args, dir);
}

/// `flexdyn ARGS` for each ARGS in turn, from `dir`; the first failure is a fatal test failure
/// naming the command (call it inside ASSERT_NO_FATAL_FAILURE).
inline void runFlexdynAll(const std::vector<std::string>& commands,
                          const std::filesystem::path& dir) {
  for (const std::string& args : commands) {
    const RunResult r = runFlexdyn(args, dir);
    ASSERT_EQ(r.status, 0) << "flexdyn " << args << "\n" << r.err;
  }
}

/// The generated station's decks and modal database (`station.h5`: core 50 modes, wing 17,
/// module 2), as data/scenarios/station_docking.toml's header makes them, followed by `more`.
inline std::vector<std::string> stationDatabaseCommands(const std::vector<std::string>& more) {
  std::vector<std::string> c{
      "mesh station --out decks",
      "modes decks/core.bdf --out station.h5 --component core --nmodes 50 -q",
      "modes decks/array.bdf --out station.h5 --component array --nmodes 17 --interface 1000 -q",
      "modes decks/module.bdf --out station.h5 --component module --nmodes 2 --interface 2000 "
      "-q"};
  c.insert(c.end(), more.begin(), more.end());
  return c;
}

} // namespace flexdyn::test
