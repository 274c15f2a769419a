// Two flexdyn processes writing one file are serialised (tools/flexdyn/OutputLock.hpp): a second
// writer waits for the lock, says so, and then reads what the first wrote, so two `modes` runs
// adding components to one database keep both (without the lock each writes the database as it
// read it, and the last rename drops the other's component).
#include "synth/ModalDatabase.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <chrono>
#include <fcntl.h>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <sys/file.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;

const std::string kDeck =
    std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/table1_table3_cantilever.bdf";

/// `flexdyn modes` of the Table 1 cantilever into db.h5 as `component`, started in the
/// background from `dir` with its stderr in `component`.err; returns its pid.
pid_t startModes(const fs::path& dir, const std::string& component) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    const int fd = open((component + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    execl(FLEXDYN_BINARY, FLEXDYN_BINARY, "modes", kDeck.c_str(), "--out", "db.h5", "--component",
          component.c_str(), "--nmodes", "5", "--interface", "1", "-q",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int waitFor(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

TEST(OutputLock, ASecondWriterWaitsForTheFirstAndKeepsItsWork) {
  const fs::path dir = flexdyn::test::emptyDirectory("flexdyn-lock", true);
  ASSERT_EQ(waitFor(startModes(dir, "first")), 0);
  // This test holds the lock, as a writer in the middle of its work would.
  const int fd = open((dir / ".db.h5.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX), 0);
  const std::string before = slurp(dir / "db.h5");
  const pid_t second = startModes(dir, "second");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < until &&
         slurp(dir / "second.err").find("waiting for another flexdyn process writing db.h5") ==
             std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_NE(slurp(dir / "second.err").find("waiting for another flexdyn process"),
            std::string::npos);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(slurp(dir / "db.h5"), before); // it waits: nothing written under the lock
  close(fd);                               // releases it
  EXPECT_EQ(waitFor(second), 0) << slurp(dir / "second.err");
  const auto db = flexdyn::synth::ModalDatabase::open(dir / "db.h5");
  EXPECT_EQ(db.listComponents(), (std::vector<std::string>{"first", "second"}));
  fs::remove_all(dir);
}

TEST(OutputLock, ConcurrentModesRunsIntoOneDatabaseKeepEveryComponent) {
  const fs::path dir = flexdyn::test::emptyDirectory("flexdyn-lock", true);
  for (int round = 0; round < 5; ++round) {
    fs::remove(dir / "db.h5");
    std::vector<pid_t> pids;
    for (const char* c : {"a", "b", "c"}) pids.push_back(startModes(dir, c));
    for (pid_t p : pids) EXPECT_EQ(waitFor(p), 0);
    const auto db = flexdyn::synth::ModalDatabase::open(dir / "db.h5");
    EXPECT_EQ(db.listComponents(), (std::vector<std::string>{"a", "b", "c"})) << "round " << round;
  }
  flexdyn::test::expectNoTemporaries(dir);
  fs::remove_all(dir);
}
