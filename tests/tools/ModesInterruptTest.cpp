// `flexdyn modes` stopped by a signal (issue 16, "no lost work"): the sweep stops at its next
// Krylov–Schur restart, and the modes of the slices its Sturm counts verified are written,
// marked status = "interrupted", the same modes an uninterrupted run finds; stopped before any
// slice is verified, the database is left as it was. Either way the exit status is 128 + N.
#include "synth/ModalDatabase.hpp"
#include "tests/tools/RunFlexdyn.hpp"
#include "tests/tools/SignalRun.hpp"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

using flexdyn::synth::ComponentModes;
using flexdyn::synth::ModalDatabase;
using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;

class ModesInterrupt : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-modes-interrupt");
    // A clamped lattice, 2 000 DOF: 400 modes take three slices of the sweep.
    auto r = runFlexdyn("mesh lattice --nx 6 --ny 6 --nz 6 --clamp-base --out lattice.bdf", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    r = runFlexdyn("modes lattice.bdf --out whole.h5 --component lattice --nmodes 400 -q", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// Starts `flexdyn modes lattice.bdf --out OUT ...` (progress on stderr into OUT.err), sends
  /// `signal` once stderr holds `line`, and returns the wait status.
  static int signalWhenLogged(const std::string& out, const std::string& line, int signal) {
    const std::string err = out + ".err";
    const pid_t pid = flexdyn::test::spawnFlexdyn(
        dir_, {"modes", "lattice.bdf", "--out", out, "--component", "lattice", "--nmodes", "400"},
        err);
    const auto logged = [&] { return slurp(dir_ / err).find(line) != std::string::npos; };
    return flexdyn::test::signalWhen(pid, logged, signal, std::chrono::microseconds(0),
                                     std::chrono::seconds(120));
  }

  static fs::path dir_;
};

fs::path ModesInterrupt::dir_;

TEST_F(ModesInterrupt, SigintKeepsTheVerifiedModesMarkedInterrupted) {
  const int status = signalWhenLogged("cut.h5", "all found", SIGINT);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT) << slurp(dir_ / "cut.h5.err");
  EXPECT_NE(slurp(dir_ / "cut.h5.err").find("status = interrupted"), std::string::npos);

  const ComponentModes whole = ModalDatabase::open(dir_ / "whole.h5").readComponent("lattice");
  const ComponentModes cut = ModalDatabase::open(dir_ / "cut.h5").readComponent("lattice");
  EXPECT_FALSE(whole.interrupted());
  ASSERT_TRUE(cut.interrupted());
  EXPECT_NE(cut.statusMessage.find("asked for the lowest 400"), std::string::npos)
      << cut.statusMessage;
  const Eigen::Index k = cut.frequencyHz.size();
  ASSERT_GT(k, 0);
  ASSERT_LT(k, whole.frequencyHz.size());
  ASSERT_TRUE(cut.sturmCount.has_value());
  EXPECT_EQ(*cut.sturmCount, k); // every mode below the last verified count, none above
  // The lowest k modes of the uninterrupted run.
  for (Eigen::Index j = 0; j < k; ++j) {
    EXPECT_NEAR(cut.frequencyHz[j], whole.frequencyHz[j], 1e-9 * whole.frequencyHz[j]) << j;
    const double mac = std::abs(cut.shapes.col(j).dot(cut.mass * whole.shapes.col(j)));
    EXPECT_GT(mac, 1 - 1e-8) << j; // mass-normalised: |phi_cut^T M phi_whole| = 1
  }
  // A valid database: the checks pass, and the status is shown and warned of.
  auto r = runFlexdyn("inspect cut.h5 --verify", dir_);
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  r = runFlexdyn("inspect cut.h5", dir_);
  EXPECT_NE(r.out.find("status interrupted"), std::string::npos) << r.out;
  r = runFlexdyn("select cut.h5 --component lattice --nmodes 20 --interface 1", dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("interrupted extraction"), std::string::npos) << r.err;
  flexdyn::test::expectNoTemporaries(dir_);
}

TEST_F(ModesInterrupt, SigtermBeforeAnySliceIsVerifiedLeavesTheDatabaseAsItWas) {
  fs::copy_file(dir_ / "whole.h5", dir_ / "kept.h5", fs::copy_options::overwrite_existing);
  const std::string before = slurp(dir_ / "kept.h5");
  const int status = signalWhenLogged("kept.h5", "factor K - sigma M", SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const std::string err = slurp(dir_ / "kept.h5.err");
  EXPECT_NE(err.find("nothing to keep"), std::string::npos) << err;
  EXPECT_NE(err.find("kept.h5 is unchanged"), std::string::npos) << err;
  EXPECT_EQ(slurp(dir_ / "kept.h5"), before);
  flexdyn::test::expectNoTemporaries(dir_);
}

} // namespace
