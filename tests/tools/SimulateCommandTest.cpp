// flexdyn simulate end to end on the shipped Table 3 scenario (CSV export checked against the
// report's time-zero values and the eq. 37 identity), the summary listing, and the error
// contract: one-line file:line:column message naming the key, non-zero exit, nothing written.
#include "synth/detail/Hdf5.hpp"
#include "tests/tools/ResultsColumn.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
namespace h5 = flexdyn::synth::detail;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;

/// Second line (first data row) of a CSV, as numbers.
std::vector<double> firstRow(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::vector<double> v;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
  return v;
}

class SimulateCommand : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-simulate");
    const fs::path src(FLEXDYN_SOURCE_DIR);
    fs::copy_file(src / "data/scenarios/table3_simulate.toml", dir_ / "t3.toml");
    const Result r =
        runFlexdyn("modes " + (src / "data/decks/table1_table3_cantilever.bdf").string() +
                       " --out table1_table3_cantilever.h5 --component cantilever "
                       "--nmodes 10 --interface 1 --normalize grid:41,2 -q",
                   dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// Writes t3.toml with `from` replaced by `to` (or appended when `from` is empty).
  fs::path variant(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = slurp(dir_ / "t3.toml");
    if (from.empty())
      text += to;
    else
      text.replace(text.find(from), from.size(), to);
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

  /// The Table 3 scenario by CVODE Adams and by `integrator` (with `extra` [simulation] lines) at
  /// steps of 0.1 and 0.05 ms: max |dF| / peak of the modal-displacement interface force.
  std::vector<double> fixedStepErrors(const std::string& integrator, const std::string& extra) {
    Result r = runFlexdyn("simulate t3.toml --out t3_adams.h5 -q", dir_);
    EXPECT_EQ(r.status, 0) << r.err;
    const std::string path = "/loads/beam/modal_displacement/force";
    const std::vector<double> ref =
        flexdyn::test::column(flexdyn::solve::ResultsReader(dir_ / "t3_adams.h5"), path, 1);
    std::vector<double> err;
    for (const char* h : {"0.0001", "0.00005"}) {
      const std::string name = "t3_" + integrator + "_" + h;
      variant(name + ".toml", "integrator = \"adams\"",
              "integrator = \"" + integrator + "\"\n" + extra + "step = " + h);
      r = runFlexdyn("simulate " + name + ".toml --out " + name + ".h5", dir_);
      EXPECT_EQ(r.status, 0) << r.err;
      EXPECT_NE(r.err.find("(" + integrator + ")"), std::string::npos) << r.err;
      const std::vector<double> v =
          flexdyn::test::column(flexdyn::solve::ResultsReader(dir_ / (name + ".h5")), path, 1);
      EXPECT_EQ(v.size(), ref.size());
      err.push_back(flexdyn::test::maxDifference(v, ref) / flexdyn::test::peak(ref));
    }
    return err;
  }

  void expectFailure(const std::string& scenario, const std::string& pattern) {
    const Result r = runFlexdyn("simulate " + scenario + " --out bad.h5 --csv badcsv", dir_);
    EXPECT_NE(r.status, 0) << r.out;
    EXPECT_TRUE(std::regex_search(r.err, std::regex("^flexdyn: error: " + pattern))) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad.h5"));
    EXPECT_FALSE(fs::exists(dir_ / "badcsv"));
    flexdyn::test::expectNoTemporaries(dir_);
  }

  static fs::path dir_;
};

fs::path SimulateCommand::dir_;

} // namespace

TEST_F(SimulateCommand, Help) {
  const Result r = runFlexdyn("simulate --help", dir_);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--out"), std::string::npos);
  EXPECT_NE(r.out.find("--csv"), std::string::npos);
  EXPECT_NE(runFlexdyn("--help", dir_).out.find("simulate"), std::string::npos);
}

TEST_F(SimulateCommand, Table3ResultsListingAndCsv) {
  const Result r = runFlexdyn("simulate t3.toml --out t3.h5 --csv csv --listing t3.txt", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "t3.h5"));
  EXPECT_NE(r.err.find("flexdyn simulate: 100%"), std::string::npos) << r.err; // progress
  // First output step = the report's Table 3 (5 modes): X'' = 1.85, F_FA = 0.736 on the
  // appendage (the load on the station is its negative), eq. 37: F = -(f_o - M_s X'').
  const std::vector<double> acc = firstRow(dir_ / "csv/accelerations_linear.csv");
  const std::vector<double> f = firstRow(dir_ / "csv/loads_beam_modal_acceleration_force.csv");
  ASSERT_EQ(acc.size(), 4u);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(acc[0], 0.0);
  EXPECT_NEAR(acc[2] / 1.85, 1.0, 0.02);
  EXPECT_NEAR(-f[2] / 0.736, 1.0, 0.02);
  EXPECT_NEAR(f[2], -(10.0 - 5.0 * acc[2]), 1e-9);
  const std::vector<double> xi = firstRow(dir_ / "csv/accelerations_beam_modes.csv");
  EXPECT_NEAR(xi[1] / -2.90, 1.0, 0.02);
  for (const char* s : {"states_position.csv", "states_attitude.csv", "states_beam_modes.csv",
                        "loads_beam_modal_displacement_moment.csv", "invariants_energy.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "csv" / s)) << s;
  const std::string listing = slurp(dir_ / "t3.txt");
  EXPECT_NE(listing.find("TIME = 0.0000 s"), std::string::npos);
  EXPECT_NE(listing.find("TIME = 1.0000 s"), std::string::npos);
  EXPECT_NE(listing.find("INTERACTION FORCES/TORQUES"), std::string::npos);
  EXPECT_NE(listing.find("MODAL RESPONSE"), std::string::npos);
}

TEST_F(SimulateCommand, NewmarkRunFollowsTheAdamsRun) {
  // integrator = "newmark" end to end: the same scenario by CVODE Adams (rtol 1e-10) and by
  // the fixed-step trapezoidal rule. The undamped beam rings in all five modes (to 170 Hz) for
  // the 2 s; the rule's phase error t omega^3 h^2 / 12 is small, and second order, only for
  // h << 1e-4 s (at 0.5 ms the 170 Hz mode is out of phase by the end: 12 % of the peak).
  const std::vector<double> err = fixedStepErrors("newmark", "");
  std::printf("Newmark against Adams, max |dF| / peak: %.2e (h = 0.1 ms), %.2e (h = 0.05 ms)\n",
              err[0], err[1]);
  EXPECT_LT(err[1], 0.01);
  EXPECT_NEAR(err[0] / err[1], 4.0, 0.6);
}

TEST_F(SimulateCommand, GeneralizedAlphaRunConvergesToTheAdamsRunAndRecordsRhoInfinity) {
  // integrator = "generalized-alpha" end to end on the same scenario: second order against
  // CVODE Adams, rho_infinity recorded with the results, and rho_infinity = 1 the trapezoidal
  // rule of integrator = "newmark" to the last bit.
  const std::vector<double> err = fixedStepErrors("generalized-alpha", "rho_infinity = 0.9\n");
  std::printf("generalized-alpha (rho_inf 0.9) against Adams, max |dF| / peak: %.2e (h = 0.1 ms), "
              "%.2e (h = 0.05 ms)\n",
              err[0], err[1]);
  EXPECT_LT(err[1], 0.02);
  EXPECT_NEAR(err[0] / err[1], 4.0, 0.6);
  const std::string last = (dir_ / "t3_generalized-alpha_0.00005.h5").string();
  EXPECT_EQ(h5::readStringAttribute(h5::openReadOnly(last), "integrator"), "generalized-alpha");
  EXPECT_EQ(h5::readDoubleAttribute(h5::openReadOnly(last), "rho_infinity"), 0.9);

  variant("t3_alpha_1.toml", "integrator = \"adams\"",
          "integrator = \"generalized-alpha\"\nrho_infinity = 1.0\nstep = 0.0001");
  variant("t3_newmark.toml", "integrator = \"adams\"", "integrator = \"newmark\"\nstep = 0.0001");
  ASSERT_EQ(runFlexdyn("simulate t3_alpha_1.toml --out a1.h5 -q", dir_).status, 0);
  ASSERT_EQ(runFlexdyn("simulate t3_newmark.toml --out nm.h5 -q", dir_).status, 0);
  const std::string path = "/loads/beam/modal_displacement/force";
  EXPECT_EQ(flexdyn::test::column(flexdyn::solve::ResultsReader(dir_ / "a1.h5"), path, 1),
            flexdyn::test::column(flexdyn::solve::ResultsReader(dir_ / "nm.h5"), path, 1));
}

// A load that drives the response to overflow: CVODE stops at its smallest step (it crawled for
// minutes at steps of 1e-157 s before), the failure time and the cause named in one line; the
// results up to then are kept, marked status = "failed" with the message and the time.
TEST_F(SimulateCommand, ARunThatFailsKeepsWhatItHasMarkedFailed) {
  const fs::path scenario = variant("huge.toml", "",
                                    "\n[[force]]\npoint = [0.0, 0.0, 0.0]\n"
                                    "force = [0.0, 1e300, 0.0]\n");
  const Result r = runFlexdyn("simulate " + scenario.string() + " --out huge.h5", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(std::regex_search(
      r.err, std::regex("^flexdyn: error: .*huge.toml: simulation failed at t = .*the smallest "
                        "step allowed.*the results up to then are in huge.h5 \\(status = "
                        "failed\\)")))
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const flexdyn::solve::ResultsReader kept(dir_ / "huge.h5");
  EXPECT_EQ(kept.status(), "failed");
  EXPECT_NE(kept.incompleteWarning().find("simulation failed at t = "), std::string::npos);
  EXPECT_LT(kept.time().back(), 2.0);
  EXPECT_EQ(kept.read("/states/position").dims[0], kept.time().size());
  const Result peaks = runFlexdyn("peaks huge.h5", dir_); // readable, with a warning
  EXPECT_EQ(peaks.status, 0) << peaks.err;
  EXPECT_NE(peaks.err.find("warning: huge.h5: status failed"), std::string::npos) << peaks.err;
  flexdyn::test::expectNoTemporaries(dir_);
}

// A fixed step that does not resolve the highest mode kept (the beam's 5th, 113.69 Hz, Table 1)
// runs, with a warning naming the mode, the steps per period and the step that would.
TEST_F(SimulateCommand, AFixedStepTooCoarseForAKeptModeIsNamed) {
  const fs::path coarse =
      variant("coarse.toml", "integrator = \"adams\"", "integrator = \"newmark\"\nstep = 0.002");
  const Result r = runFlexdyn("simulate " + coarse.string() + " --out coarse.h5 -q", dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + coarse.string() +
                       ": simulation.step 0.002 s gives 4.4 steps "
                       "per period of the highest mode kept "
                       "(beam mode 5, 113.686 Hz)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("step <= 0.00088 s would resolve it"), std::string::npos) << r.err;
  const fs::path fine =
      variant("fine.toml", "integrator = \"adams\"", "integrator = \"newmark\"\nstep = 0.0008");
  EXPECT_EQ(runFlexdyn("simulate " + fine.string() + " --out fine.h5 -q", dir_).err, "");
}

TEST_F(SimulateCommand, BadScenariosNameLineAndKeyAndWriteNothing) {
  expectFailure(variant("nodb.toml", "\"table1_table3_cantilever.h5\"", "\"missing.h5\"").string(),
                ".*nodb.toml:2[0-9]:[0-9]+: appendage\\[1\\]\\.database: no such database");
  expectFailure(
      variant("grid.toml", "", "\n[[force]]\ngrid = 99\nforce = [1.0, 0.0, 0.0]\n").string(),
      ".*grid.toml:[34][0-9]:[0-9]+: force\\[1\\]\\.grid: the station is rigid and has no grids");
  expectFailure(
      variant("axis.toml", "modes = [1, 2, 3, 4, 5]",
              "modes = [1, 2, 3, 4, 5]\nhinge_axes = [[0.0, 0.0, 0.0]]")
          .string(),
      ".*axis.toml:2[0-9]:[0-9]+: appendage\\[1\\]\\.hinge_axes\\[1\\]: zero-length hinge axis");
  expectFailure(variant("key.toml", "rtol = 1e-10", "rtoll = 1e-10").string(),
                ".*key.toml:[0-9]+:[0-9]+: simulation\\.rtoll: unknown key");
  expectFailure(variant("hist.toml", "",
                        "\n[[force]]\npoint = [0.0, 0.0, 0.0]\nforce = [1.0, 0.0, 0.0]\nhistory = "
                        "\"triangle:10\"\n")
                    .string(),
                ".*hist.toml:[0-9]+:[0-9]+: force\\[1\\]\\.history: ");
  expectFailure(
      variant("newmark.toml", "integrator = \"adams\"", "integrator = \"newmark\"").string(),
      ".*newmark.toml:[0-9]+:[0-9]+: simulation\\.integrator: \"newmark\" needs step");
  expectFailure(variant("step.toml", "rtol = 1e-10", "rtol = 1e-10\nstep = 0.01").string(),
                ".*step.toml:[0-9]+:[0-9]+: simulation\\.step: the fixed step of integrator");
  expectFailure(
      variant("alpha.toml", "integrator = \"adams\"", "integrator = \"generalized-alpha\"")
          .string(),
      ".*alpha.toml:[0-9]+:[0-9]+: simulation\\.integrator: \"generalized-alpha\" "
      "needs step");
  expectFailure(
      variant("outputs.toml", "output_interval = 0.01", "output_interval = 1e-9").string(),
      ".*outputs.toml:[0-9]+:[0-9]+: simulation\\.output_interval: more than 10\\^7 "
      "outputs");
  expectFailure(variant("tiny.toml", "integrator = \"adams\"",
                        "integrator = \"generalized-alpha\"\nstep = 1e-300")
                    .string(),
                ".*tiny.toml:[0-9]+:[0-9]+: simulation\\.step: more than 10\\^12 steps");
  expectFailure(
      variant("rho.toml", "rtol = 1e-10", "rtol = 1e-10\nrho_infinity = 0.5").string(),
      ".*rho.toml:[0-9]+:[0-9]+: simulation\\.rho_infinity: the numerical damping of integrator");
  expectFailure(variant("rho2.toml", "integrator = \"adams\"",
                        "integrator = \"generalized-alpha\"\nstep = 0.001\nrho_infinity = 1.5")
                    .string(),
                ".*rho2.toml:[0-9]+:[0-9]+: simulation\\.rho_infinity: must be in \\[0, 1\\]");
  expectFailure(
      variant("ic.toml", "", "\n[initial]\nrate = [0.0, 0.0, 0.1]\n").string(),
      ".*ic.toml:[0-9]+:[0-9]+: initial\\.rate: the station's rigid coordinate rz is not retained");
  // Finite values whose products overflow: the mass matrix (m |r|^2), caught when the coupled
  // system builds M at rest (ARunThatFailsKeepsWhatItHasMarkedFailed: a run that overflows).
  expectFailure(
      variant("far.toml", "attach_point = [0.0, 0.0, 0.0]", "attach_point = [0.0, 0.0, -1e300]")
          .string(),
      ".*far.toml:[0-9]+:[0-9]+: station: the system mass matrix is not finite: an attach "
      "point");
}
