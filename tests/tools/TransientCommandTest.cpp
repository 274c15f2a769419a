// flexdyn transient end to end: a run writes the documented HDF5 layout (read back with the C
// API), matches the SDOF closed form, and bad decks, loads or options give a non-zero exit, a
// one-line error and no output file.
#include "synth/detail/Hdf5.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
namespace h5 = flexdyn::synth::detail;

namespace {

using flexdyn::test::RunResult;

class TransientCli : public ::testing::Test {
protected:
  void SetUp() override { dir_ = flexdyn::test::emptyDirectory("flexdyn-transient", true); }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult flexdyn(const std::string& args) const { return flexdyn::test::runFlexdyn(args, dir_); }

  /// No file named like the output (o.h5, or a temporary .o.h5.tmp-*) was written or left; the
  /// output lock's .o.h5.lock stays (tools/flexdyn/OutputLock.hpp).
  bool noOutput(const std::string& out = "o.h5") const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.find(out) != std::string::npos && name != "." + out + ".lock") return false;
    }
    return true;
  }

  void expectOneLineError(const RunResult& r, const std::string& fragment) const {
    EXPECT_NE(r.status, 0);
    const std::string first = r.err.substr(0, r.err.find('\n'));
    EXPECT_EQ(first.rfind("flexdyn", 0), 0u) << r.err;
    EXPECT_NE(first.find("error"), std::string::npos) << r.err;
    EXPECT_NE(first.find(fragment), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(noOutput());
  }

  fs::path dir_;
  const std::string sdof_ = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/sdof_spring_mass.bdf";
  const std::string fig14_ = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/fig14_free_beam.bdf";
};

} // namespace

TEST_F(TransientCli, HelpListsTheOptions) {
  const RunResult r = flexdyn("transient --help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt :
       {"--load", "--dt", "--duration", "--method", "--alpha", "--rayleigh", "--spc", "--grids",
        "--output-interval", "--out", "--quiet", "--resume", "--checkpoint-interval"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  EXPECT_NE(flexdyn("--help").out.find("transient"), std::string::npos);
}

TEST_F(TransientCli, ProgressOnStderrUnlessQuiet) {
  // 4000 steps: progress lines and the closing summary on stderr; -q leaves stderr empty.
  const std::string run =
      "transient " + sdof_ + " --load 1,1,step:10 --dt 0.001 --duration 4 --out o.h5";
  const RunResult loud = flexdyn(run);
  ASSERT_EQ(loud.status, 0) << loud.err;
  EXPECT_NE(loud.err.find("flexdyn transient: 100%"), std::string::npos) << loud.err;
  EXPECT_NE(loud.err.find("wrote o.h5"), std::string::npos) << loud.err;
  const RunResult quiet = flexdyn(run + " -q");
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_TRUE(fs::exists(dir_ / "o.h5"));
}

TEST_F(TransientCli, SdofStepRunWritesTheLayout) {
  const RunResult r = flexdyn("transient " + sdof_ +
                              " --load 1,1,step:10 --dt 0.001 --duration 1 --output-interval 0.01 "
                              "--out sdof.h5");
  ASSERT_EQ(r.status, 0) << r.err;
  h5::Object f = h5::openReadOnly((dir_ / "sdof.h5").string());
  EXPECT_EQ(h5::readStringAttribute(f, "format"), "flexdyn-results");
  EXPECT_EQ(h5::readStringAttribute(f, "kind"), "direct-transient");
  EXPECT_EQ(h5::readStringAttribute(f, "method"), "newmark");
  EXPECT_EQ(h5::readStringAttribute(f, "units_force"), "lbf");
  EXPECT_NE(h5::readStringAttribute(f, "tool_version").find("flexdyn"), std::string::npos);
  EXPECT_NE(h5::readStringAttribute(f, "deck").find("sdof_spring_mass.bdf"), std::string::npos);
  EXPECT_DOUBLE_EQ(h5::readDoubleAttribute(f, "dt"), 0.001);
  const auto t = h5::readDoubles(f, "time");
  ASSERT_EQ(t.dims, (std::vector<hsize_t>{101}));
  const h5::Object grids = h5::openChild(f, "grids");
  const auto d = h5::readDoubles(grids, "displacement");
  ASSERT_EQ(d.dims, (std::vector<hsize_t>{101, 1, 6}));
  for (size_t k = 0; k < t.values.size(); ++k) // x = F/k (1 - cos ωt), Δt = 1e-3: error ~1e-6
    EXPECT_NEAR(d.values[6 * k], 10.0 / 400.0 * (1 - std::cos(20.0 * t.values[k])), 2e-5);
  // Five constrained DOFs: T2 carries no load, so its SPC force is zero.
  const h5::Object spc = h5::openChild(f, "spc_forces");
  EXPECT_EQ(h5::readInts(spc, "dofs").dims, (std::vector<hsize_t>{5, 2}));
  EXPECT_EQ(h5::readDoubles(spc, "values").dims, (std::vector<hsize_t>{101, 5}));
  EXPECT_FALSE(h5::hasLink(f, "elements")); // no bars in this deck
}

TEST_F(TransientCli, Figure14DeckGivesQuarterSpanShear) {
  const RunResult r =
      flexdyn("transient " + fig14_ +
              " --load 21,2,step:1 --dt 0.0005 --duration 1 --output-interval 0.001 "
              "--elements 10,11 --grids 11,21 --method hht --alpha -0.05 --out f14.h5");
  ASSERT_EQ(r.status, 0) << r.err;
  h5::Object f = h5::openReadOnly((dir_ / "f14.h5").string());
  const h5::Object els = h5::openChild(f, "elements");
  EXPECT_EQ(h5::readInts(els, "id").values, (std::vector<std::int64_t>{10, 11}));
  const auto forces = h5::readDoubles(els, "forces");
  ASSERT_EQ(forces.dims, (std::vector<hsize_t>{1001, 2, 12}));
  double mean = 0;
  for (size_t k = 0; k < 1001; ++k)
    mean += forces.values[(k * 2 + 0) * 12 + 7] / 1001.0; // element 10, end B, shear 1
  EXPECT_NEAR(mean, 0.2375, 0.02); // rigid-body share: 2.375 slug (grids 1..10) of 10 under 1 lbf
  EXPECT_EQ(h5::readStringAttribute(f, "method"), "hht");
  EXPECT_DOUBLE_EQ(h5::readDoubleAttribute(f, "hht_alpha"), -0.05);
}

TEST_F(TransientCli, BadInputGivesOneLineErrorAndNoFile) {
  std::ofstream(dir_ / "bad.bdf") << "BEGIN BULK\nGRID,1,,0.,0.,x\nENDDATA\n";
  std::ofstream(dir_ / "table.csv") << "0,0\n1,1\n0.5,2\n";
  const std::string run = " --dt 0.01 --duration 1 --out o.h5";
  struct Case {
    std::string args, fragment;
  };
  const Case cases[] = {
      {"bad.bdf --load 1,1,step:1" + run, "bad.bdf:2"},
      {sdof_ + " --load 1,1,ramp:1" + run, "unknown kind 'ramp'"},
      {sdof_ + " --load 1,1" + run, "GRID,COMPONENT,SPEC"},
      {sdof_ + " --load 7,1,step:1" + run, "sdof_spring_mass.bdf: load on grid 7"},
      {sdof_ + " --load 1,1,step:1 --grids 8" + run, "sdof_spring_mass.bdf: output grid 8"},
      {sdof_ + " --load 1,9,step:1" + run, "component must be 1..6"},
      {sdof_ + " --load 1,1,csv:table.csv" + run, "table.csv:3:"},
      {sdof_ + " --load 1,1,step:1 --output-interval 0.015" + run, "whole number"},
      {sdof_ + " --load 1,1,step:1 --method hht --alpha -1" + run, "alpha"},
      // Runs that could not finish or would not fit: named, before any work.
      {sdof_ + " --load 1,1,step:1 --dt 1e-300 --duration 1 --out o.h5", "more than 10^12 steps"},
      {sdof_ + " --load 1,1,step:1 --dt 1e-8 --duration 1 --out o.h5",
       "give a longer output interval"},
      {"missing.bdf --load 1,1,step:1" + run, "missing.bdf"},
  };
  for (const Case& c : cases) expectOneLineError(flexdyn("transient " + c.args), c.fragment);
  // Usage errors (missing --out) exit non-zero and write nothing.
  const RunResult u = flexdyn("transient " + sdof_ + " --load 1,1,step:1 --dt 0.01 --duration 1");
  EXPECT_NE(u.status, 0);
  EXPECT_TRUE(noOutput());
}

TEST_F(TransientCli, ARunThatFailsBeforeItsFirstOutputKeepsAnExistingResult) {
  // A spring between two massless grids: K_eff does not factorise, so there is nothing to keep
  // (a run that fails later keeps its outputs, marked failed: InterruptedTransientTest.cpp).
  std::ofstream(dir_ / "mechanism.bdf") << "BEGIN BULK\nPARAM,AUTOSPC,NO\n"
                                           "GRID,1,,0.,0.,0.,,23456\nGRID,2,,1.,0.,0.,,23456\n"
                                           "CELAS2,1,400.,1,1,2,1\nENDDATA\n";
  std::ofstream(dir_ / "keep.h5") << "previous";
  const RunResult r = flexdyn("transient mechanism.bdf --dt 0.01 --duration 1 --out keep.h5");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("CHOLMOD factorisation of the effective stiffness"), std::string::npos)
      << r.err;
  std::ifstream in(dir_ / "keep.h5");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "previous");
  flexdyn::test::expectNoTemporaries(dir_);
}
