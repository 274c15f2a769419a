// Section loads at a cut with a consistent mass matrix: the free-free beam of Figures 13-14 made
// of two coupled-mass cantilevers (10 CBARs each, every stored mode) against the direct transient
// of the 20-element coupled-mass free beam, an independent computation. With a consistent mass
// the inertial wrench outboard of the cut is M(outboard, :) a, which includes the mass coupling
// of the element that spans the cut (solve/AppendageInvariants.hpp, partInvariants); by the
// equilibrium of the outboard grids it equals the stiffness force at the cut end of that element,
// the CBAR end forces of `flexdyn transient`. Each cantilever keeps every one of its 30 modes
// (`--nmodes 30`: the rank of its a-set mass), so the comparison is tight.
#include "solve/ResultsReader.hpp"
#include "tests/tools/ResultsColumn.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using flexdyn::solve::ResultsReader;
using flexdyn::test::runFlexdyn;
using Result = flexdyn::test::RunResult;
using flexdyn::test::column;

namespace {

const char* kScenario = R"([units]
length = "ft"
mass = "slug"
time = "s"
force = "lbf"

[station]
name = "centre"
mass = 0.0
planar = "xy"

[[appendage]]
name = "right"
database = "half.h5"
component = "half"
attach_point = [0.0, 0.0, 0.0]
modes = "all"

[[appendage]]
name = "left"   # along -x: half grid j at the full beam's x = 10 - (j - 1) ft
database = "half.h5"
component = "half"
attach_point = [0.0, 0.0, 0.0]
orientation = { axis = [0.0, 0.0, 1.0], angle_deg = 180.0 }
modes = "all"

[[appendage.cut]]   # x = 5 ft: the B end of full-beam element 5 (x = 4 .. 5 ft)
name = "quarter_span"
grid = 6
outboard = [7, 8, 9, 10, 11]

[[force]]
point = [0.0, 0.0, 0.0]
force = [0.0, 1.0, 0.0]
history = "half-sine:1:0.1"

[simulation]
duration = 0.3
output_interval = 0.001
summary_interval = 0.1
integrator = "adams"
rtol = 1e-8
atol = 1e-11
)";

} // namespace

TEST(SectionLoad, ConsistentMassCutMatchesTheElementForce) {
  const fs::path dir = flexdyn::test::emptyDirectory("flexdyn-section");
  std::ofstream(dir / "cut.toml") << kScenario;
  ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
      {"mesh beam --elements 10 --length 10 --mass 5 --f1 2 --planar --out half.bdf",
       "mesh beam --elements 20 --length 20 --mass 10 --f1 0.5 --free --planar --out full.bdf",
       "modes half.bdf --out half.h5 --component half --nmodes 30 --interface 1 -q",
       "simulate cut.toml --out sim.h5 --listing cut.txt",
       "transient full.bdf --load 11,2,half-sine:1:0.1 --dt 0.00002 --duration 0.3 "
       "--output-interval 0.001 --elements 5 --out fe.h5"},
      dir));
  const ResultsReader sim(dir / "sim.h5"), fe(dir / "fe.h5");
  ASSERT_EQ(sim.time().size(), fe.time().size());
  // The part x < 5 ft in the left appendage's axes (y_A = -y_S) against element 5's end B.
  const std::vector<double> v = column(sim, "/loads/left/sections/quarter_span/force", 1);
  const std::vector<double> m = column(sim, "/loads/left/sections/quarter_span/moment", 2);
  const std::vector<double> vFe = column(fe, "/elements/forces", 7);  // shear1_b
  const std::vector<double> mFe = column(fe, "/elements/forces", 10); // moment1_b
  const double vPeak = flexdyn::test::peak(vFe), mPeak = flexdyn::test::peak(mFe);
  ASSERT_GT(vPeak, 0.1);
  ASSERT_GT(mPeak, 0.5);
  // Measured 0.15 % and 0.02 %; leaving out M(outboard, inboard) gives 4.1 % and 0.8 %.
  EXPECT_LT(flexdyn::test::maxDifference(v, vFe), 5e-3 * vPeak);
  EXPECT_LT(flexdyn::test::maxDifference(m, mFe), 5e-3 * mPeak);
  // By modal displacement (sum_k w_k^2 xi_k L_k^cut, the same rows of M): with every mode kept
  // the two methods are the same load (measured 0.15 % and 0.02 % from the transient).
  const std::vector<double> vd =
      column(sim, "/loads/left/sections/quarter_span/modal_displacement/force", 1);
  const std::vector<double> md =
      column(sim, "/loads/left/sections/quarter_span/modal_displacement/moment", 2);
  EXPECT_LT(flexdyn::test::maxDifference(vd, vFe), 5e-3 * vPeak);
  EXPECT_LT(flexdyn::test::maxDifference(md, mFe), 5e-3 * mPeak);
  std::printf(
      "section loads against the transient, max difference / peak: shear %.2e, moment "
      "%.2e (modal acceleration), %.2e, %.2e (modal displacement)\n",
      flexdyn::test::maxDifference(v, vFe) / vPeak, flexdyn::test::maxDifference(m, mFe) / mPeak,
      flexdyn::test::maxDifference(vd, vFe) / vPeak, flexdyn::test::maxDifference(md, mFe) / mPeak);
  // The Figure 6 style listing carries the section loads by both methods.
  const std::string listing = flexdyn::test::slurp(dir / "cut.txt");
  for (const char* rowName : {"SECTION LOADS (APPENDAGE AXES, ABOUT THE CUT)",
                              "left/quarter_span FORCE (MA)", "left/quarter_span TORQUE (MD)"})
    EXPECT_NE(listing.find(rowName), std::string::npos) << rowName;
  fs::remove_all(dir);
}
