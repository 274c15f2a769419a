// flexdyn plot end to end on results files written here with the HDF5 C API: PNG signature
// and size, SVG axis labels with units, both load methods on one plot, --datasets with
// selectors, and one-line errors with no files left for a missing dataset or a non-results file.
#include "tests/tools/RunFlexdyn.hpp"
#include <hdf5.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;
using flexdyn::test::runCommand;

/// A minimal results writer: groups on the way are created, optional units attribute.
class Writer {
public:
  explicit Writer(const fs::path& file)
      : f_(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)) {}
  ~Writer() { H5Fclose(f_); }

  void dataset(const std::string& path, const std::vector<double>& v,
               const std::vector<hsize_t>& dims, const std::string& units = "") {
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    hid_t d =
        H5Dcreate2(f_, path.c_str(), H5T_NATIVE_DOUBLE, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    if (!units.empty()) attribute(d, "units", units);
    H5Dclose(d);
    H5Sclose(space);
    H5Pclose(lcpl);
  }
  void rootAttribute(const std::string& name, const std::string& value) {
    attribute(f_, name, value);
  }

private:
  static void attribute(hid_t obj, const std::string& name, const std::string& value) {
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, value.c_str());
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  }
  hid_t f_;
};

class PlotCommand : public ::testing::Test {
protected:
  void SetUp() override { dir_ = flexdyn::test::emptyDirectory("flexdyn-plot", true); }
  void TearDown() override { fs::remove_all(dir_); }

  /// A coupled-solver-like results file: time, one appendage's loads by both methods, an
  /// attitude quaternion, hinge angles and modal coordinates (no units on the latter); with
  /// `control`, a wobble damper's gimbal angle, rate and torque, the loop's torque and events.
  fs::path writeResults(const std::string& name = "run.h5", bool control = false) {
    const fs::path file = dir_ / name;
    Writer w(file);
    w.rootAttribute("units_length", "ft");
    w.rootAttribute("units_force", "lbf");
    w.rootAttribute("units_time", "s");
    const int nt = 201;
    std::vector<double> t(nt), f(3 * nt), fd(3 * nt), q(4 * nt), h(nt), xi(6 * nt);
    for (int i = 0; i < nt; ++i) {
      t[i] = 0.01 * i;
      for (int c = 0; c < 3; ++c) {
        f[3 * i + c] = (c + 1) * (1 - std::cos(2 * M_PI * t[i]));
        fd[3 * i + c] = 0.95 * f[3 * i + c];
      }
      q[4 * i] = std::cos(0.1 * t[i]);
      q[4 * i + 3] = std::sin(0.1 * t[i]);
      h[i] = 0.2 * t[i];
      for (int k = 0; k < 6; ++k) xi[6 * i + k] = std::sin((k + 1) * t[i]);
    }
    w.dataset("/time", t, {hsize_t(nt)}, "s");
    w.dataset("/loads/array1/modal_acceleration/force", f, {hsize_t(nt), 3});
    w.dataset("/loads/array1/modal_displacement/force", fd, {hsize_t(nt), 3});
    w.dataset("/loads/array1/modal_acceleration/moment", f, {hsize_t(nt), 3}, "lbf*ft");
    w.dataset("/loads/array1/modal_displacement/moment", fd, {hsize_t(nt), 3}, "lbf*ft");
    w.dataset("/states/attitude_quaternion", q, {hsize_t(nt), 4});
    w.dataset("/states/hinge_angles/array1", h, {hsize_t(nt)}, "rad");
    w.dataset("/states/station_modes", xi, {hsize_t(nt), 6});
    std::vector<double> grid(nt * 2 * 6);
    for (size_t i = 0; i < grid.size(); ++i) grid[i] = 1e-3 * static_cast<double>(i);
    w.dataset("/grids/displacement", grid, {hsize_t(nt), 2, 6}, "ft");
    if (control) {
      w.dataset("/control/wobble_damper/gimbal_angle", h, {hsize_t(nt)}, "rad");
      w.dataset("/control/wobble_damper/gimbal_rate", h, {hsize_t(nt)}, "rad/s");
      w.dataset("/control/wobble_damper/torque", f, {hsize_t(nt), 3}, "lbf*ft");
      w.dataset("/control/torque", f, {hsize_t(nt), 3}, "lbf*ft");
      std::vector<double> events(3 * nt, 1.0); // as many rows as /time, still no history
      w.dataset("/control/events", events, {hsize_t(nt), 3}, "s");
    }
    return file;
  }

  fs::path dir_;
};

bool isPng(const fs::path& p) {
  const std::string s = slurp(p);
  return s.size() > 8 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

} // namespace

TEST_F(PlotCommand, AllWritesPngAndSvgWithUnits) {
  const fs::path file = writeResults();
  const fs::path out = dir_ / "plots";
  const Result r = runFlexdyn("plot " + file.string() + " --out " + out.string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  // 6 load plots (force/moment x, y, z), attitude, hinge, modes: 9 figures, 2 formats each.
  for (const std::string stem :
       {"loads_array1_force_x", "loads_array1_force_y", "loads_array1_force_z",
        "loads_array1_moment_x", "loads_array1_moment_y", "loads_array1_moment_z",
        "states_attitude_quaternion", "states_hinge_angles_array1", "states_station_modes"}) {
    const fs::path png = out / (stem + ".png"), svg = out / (stem + ".svg");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_TRUE(isPng(png)) << png;
    EXPECT_GT(fs::file_size(png), 5000u) << png; // a drawn 1000 x 600 plot, not a blank image
    EXPECT_LT(fs::file_size(png), 2000000u) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_NE(slurp(svg).find("time [s]"), std::string::npos) << svg;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 18);
  // Force units from the root attributes, moment units from the dataset, both methods.
  const std::string force = slurp(out / "loads_array1_force_y.svg");
  EXPECT_NE(force.find("force y [lbf]"), std::string::npos);
  EXPECT_NE(force.find("modal acceleration"), std::string::npos);
  EXPECT_NE(force.find("modal displacement"), std::string::npos);
  EXPECT_NE(force.find("run.h5"), std::string::npos); // the title names the file
  EXPECT_NE(slurp(out / "loads_array1_moment_z.svg").find("moment z [lbf*ft]"), std::string::npos);
  EXPECT_NE(slurp(out / "states_hinge_angles_array1.svg").find("array1 [rad]"), std::string::npos);
  // No units: labelled "-" and said so on stderr.
  EXPECT_NE(slurp(out / "states_station_modes.svg").find("station_modes [-]"), std::string::npos);
  EXPECT_NE(r.err.find("/states/station_modes has no units attribute"), std::string::npos) << r.err;
}

TEST_F(PlotCommand, SectionLoadsAreDrawnWithBothMethods) {
  const fs::path file = dir_ / "cut.h5";
  {
    Writer w(file);
    const size_t nt = 50;
    std::vector<double> t(nt), acc(nt * 3), dis(nt * 3);
    for (size_t k = 0; k < nt; ++k) {
      t[k] = 0.01 * static_cast<double>(k);
      for (size_t c = 0; c < 3; ++c) {
        acc[3 * k + c] = std::sin(10.0 * t[k] + static_cast<double>(c));
        dis[3 * k + c] = 0.9 * acc[3 * k + c];
      }
    }
    w.rootAttribute("units_force", "lbf");
    w.rootAttribute("units_length", "ft");
    w.dataset("/time", t, {nt}, "s");
    w.dataset("/loads/left/sections/quarter_span/force", acc, {nt, 3}, "lbf");
    w.dataset("/loads/left/sections/quarter_span/modal_displacement/force", dis, {nt, 3}, "lbf");
  }
  const fs::path out = dir_ / "cut";
  const Result r = runFlexdyn(
      "plot " + file.string() + " --what loads --format svg --out " + out.string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 3);
  const std::string svg = slurp(out / "loads_left_section_quarter_span_force_y.svg");
  EXPECT_NE(svg.find("left section quarter_span force y"), std::string::npos);
  EXPECT_NE(svg.find("force y [lbf]"), std::string::npos);
  EXPECT_NE(svg.find("modal acceleration"), std::string::npos);
  EXPECT_NE(svg.find("modal displacement"), std::string::npos);
}

TEST_F(PlotCommand, WhatSelectsOneGroupAndFormatOneType) {
  const fs::path file = writeResults();
  const fs::path out = dir_ / "hinges";
  const Result r = runFlexdyn(
      "plot " + file.string() + " --what hinges --format svg --out " + out.string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "states_hinge_angles_array1.svg"));
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
}

TEST_F(PlotCommand, ControlDrawsEveryControlSystemHistory) {
  const fs::path file = writeResults("control.h5", true);
  const fs::path out = dir_ / "control";
  Result r = runFlexdyn(
      "plot " + file.string() + " --what control --format svg --out " + out.string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  // One figure per system, a panel per unit (angle, rate, torque), and the loop's torque.
  EXPECT_TRUE(fs::exists(out / "control_wobble_damper.svg"));
  EXPECT_TRUE(fs::exists(out / "control_torque.svg"));
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 2);
  const std::string svg = slurp(out / "control_wobble_damper.svg");
  for (const char* label : {"[rad]", "[rad/s]", "[lbf*ft]", "gimbal_angle", "gimbal_rate"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  // A run without control systems says so, and writes nothing.
  r = runFlexdyn("plot " + writeResults().string() + " --what control --out none", dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no control-system histories under /control"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "none"));
}

TEST_F(PlotCommand, DatasetsWithSelectors) {
  const fs::path file = writeResults();
  const fs::path out = dir_ / "ds";
  const Result r = runFlexdyn("plot " + file.string() +
                                  " --datasets /states/station_modes[2],/grids/displacement[1,2]"
                                  " --format png --out " +
                                  out.string(),
                              dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(isPng(out / "states_station_modes_2.png"));
  EXPECT_TRUE(isPng(out / "grids_displacement_1_2.png"));
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 2);
}

TEST_F(PlotCommand, MissingDatasetIsOneLineErrorAndNoFiles) {
  const fs::path file = writeResults();
  const fs::path out = dir_ / "none";
  const Result r =
      runFlexdyn("plot " + file.string() + " --datasets /time,/nope/x --out " + out.string(), dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(std::regex_search(r.err, std::regex("^flexdyn: error: .*/nope/x: no such dataset")))
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PlotCommand, RankThreeWithoutSelectorIsAnError) {
  const fs::path file = writeResults();
  const fs::path out = dir_ / "rank";
  const Result r = runFlexdyn(
      "plot " + file.string() + " --datasets /grids/displacement --out " + out.string(), dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("/grids/displacement[i,j]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PlotCommand, NonResultsFilesAreRejected) {
  const fs::path out = dir_ / "none";
  // Not HDF5 at all.
  std::ofstream(dir_ / "deck.bdf") << "GRID,1,,0.,0.,0.\n";
  Result r = runFlexdyn("plot " + (dir_ / "deck.bdf").string() + " --out " + out.string(), dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(std::regex_search(r.err, std::regex("^flexdyn: error: .*deck.bdf: not an HDF5 file")))
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // HDF5 without /time (e.g. a modal database).
  {
    Writer w(dir_ / "db.h5");
    w.dataset("/components/a/modes/frequency_hz", {1.0, 2.0}, {2});
  }
  r = runFlexdyn("plot " + (dir_ / "db.h5").string() + " --out " + out.string(), dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("/time: is missing (not a results file)"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // Missing file.
  r = runFlexdyn("plot " + (dir_ / "absent.h5").string() + " --out " + out.string(), dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("absent.h5: no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PlotCommand, NothingToPlotNamesTheWayOut) {
  const fs::path file = dir_ / "bare.h5";
  {
    Writer w(file);
    w.dataset("/time", {0.0, 1.0}, {2}, "s");
    w.dataset("/energy/kinetic", {0.0, 1.0}, {2});
  }
  const fs::path out = dir_ / "none";
  Result r = runFlexdyn("plot " + file.string() + " --out " + out.string(), dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("nothing to plot"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = runFlexdyn("plot " + file.string() + " --what loads --out " + out.string(), dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no interaction loads"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PlotCommand, MissingGnuplotIsAClearError) {
  const fs::path file = writeResults();
  const fs::path out = dir_ / "none";
  const Result r = runCommand("PATH=/nonexistent " + std::string(FLEXDYN_BINARY) + " plot " +
                                  file.string() + " --out " + out.string(),
                              dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("gnuplot not found on PATH (install the Debian package gnuplot-nox)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PlotCommand, DirectTransientOutput) {
  // `flexdyn transient` on the shipped Figure 14 beam, then its grid motion and energy.
  const fs::path deck = fs::path(FLEXDYN_SOURCE_DIR) / "data/decks/free_beam_40.bdf";
  const fs::path fe = dir_ / "fe.h5";
  Result r = runFlexdyn("transient " + deck.string() +
                            " --load 21,2,step:1 --dt 0.002 --duration 0.2 --out " + fe.string(),
                        dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path out = dir_ / "fe";
  r = runFlexdyn("plot " + fe.string() +
                     " --datasets /grids/displacement[20,1],/energy/kinetic --out " + out.string(),
                 dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(isPng(out / "grids_displacement_20_1.png"));
  const std::string svg = slurp(out / "grids_displacement_20_1.svg");
  EXPECT_NE(svg.find("time [s]"), std::string::npos);
  EXPECT_NE(svg.find("displacement [ft (components 1-3), rad (components 4-6)]"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(out / "energy_kinetic.svg"));
}
