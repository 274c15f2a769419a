// flexdyn report of a sweep table: a table written here by the layout of docs/schema.md "Sweep
// table" (three cases of one input, the second failed; one appendage "beam"; one more tabulated
// dataset), so that every number the page shows is known: the cases table, the envelope with
// the case of each, a banner naming the failed case, one figure per appendage and parameter and
// one of the other peaks; the page rendered by headless Chromium, every image loaded; one-line
// errors for a table that breaks the layout.
#include "tests/tools/ReportPage.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;

void stringAttribute(hid_t obj, const std::string& name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

void intAttribute(hid_t obj, const std::string& name, std::int64_t value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &value);
  H5Aclose(a);
  H5Sclose(space);
}

/// A dataset at `path` (its groups made), float64 or int64, of shape `dims`.
hid_t dataset(hid_t file, const std::string& path, hid_t type, const void* data,
              std::vector<hsize_t> dims) {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t d =
      H5Dcreate2(file, path.c_str(), type == H5T_NATIVE_DOUBLE ? H5T_IEEE_F64LE : H5T_STD_I64LE,
                 space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Sclose(space);
  H5Pclose(lcpl);
  return d;
}

void doubles(hid_t file, const std::string& path, const std::vector<double>& v,
             std::vector<hsize_t> dims, const std::string& columns = "",
             const std::string& units = "") {
  const hid_t d = dataset(file, path, H5T_NATIVE_DOUBLE, v.data(), dims);
  if (!columns.empty()) stringAttribute(d, "columns", columns);
  if (!units.empty()) stringAttribute(d, "units", units);
  H5Dclose(d);
}

void ints(hid_t file, const std::string& path, const std::vector<std::int64_t>& v) {
  H5Dclose(dataset(file, path, H5T_NATIVE_INT64, v.data(), {v.size()}));
}

void strings(hid_t file, const std::string& path, const std::vector<std::string>& v) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  std::vector<const char*> p;
  for (const std::string& s : v) p.push_back(s.c_str());
  const hsize_t n = v.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t d =
      H5Dcreate2(file, path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
  H5Dclose(d);
  H5Sclose(space);
  H5Tclose(type);
}

const double nan = std::nan("");

/// The peaks of P over the three cases (case 2 failed: NaN) and their envelope, each column's
/// case c's peak 10 c + column + base (so case 3 has every envelope).
void peaks(hid_t f, const std::string& P, double base, const std::string& units) {
  std::vector<double> peak, sign, time;
  for (int c : {1, 2, 3})
    for (int k = 0; k < 3; ++k) {
      const bool ok = c != 2;
      peak.push_back(ok ? 10 * c + k + base : nan);
      sign.push_back(ok ? -(10 * c + k + base) : nan);
      time.push_back(ok ? 0.5 * c + 0.1 * k : nan);
    }
  doubles(f, "/peaks" + P + "/peak", peak, {3, 3}, "x y z", units);
  doubles(f, "/peaks" + P + "/signed", sign, {3, 3}, "x y z", units);
  doubles(f, "/peaks" + P + "/time", time, {3, 3}, "x y z", "s");
  doubles(f, "/envelope" + P + "/peak", {30 + base, 31 + base, 32 + base}, {3}, "x y z", units);
  doubles(f, "/envelope" + P + "/signed", {-30 - base, -31 - base, -32 - base}, {3}, "x y z",
          units);
  doubles(f, "/envelope" + P + "/time", {1.5, 1.6, 1.7}, {3}, "x y z", "s");
  const hid_t d = dataset(f, "/envelope" + P + "/case", H5T_NATIVE_INT64,
                          std::vector<std::int64_t>{3, 3, 3}.data(), {3});
  stringAttribute(d, "columns", "x y z");
  H5Dclose(d);
}

const std::vector<std::string> kLoads = {
    "/loads/beam/modal_acceleration/force", "/loads/beam/modal_acceleration/moment",
    "/loads/beam/modal_displacement/force", "/loads/beam/modal_displacement/moment"};

/// The table; `breakIt` leaves /cases/message a row short.
void writeTable(const fs::path& file, bool breakIt) {
  const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"format", "flexdyn-sweep"},
           {"kind", "sweep"},
           {"tool_version", "flexdyn 0.1.0"},
           {"command", "flexdyn sweep pulses.toml --out pulses"},
           {"sweep_file", "/work/pulses.toml"},
           {"sweep", "scenario = \"t3.toml\"\n[[parameter]]\nkey = \"load.magnitude\"\n"},
           {"scenario_file", "/work/t3.toml"},
           {"scenario", "..."},
           {"units_length", "ft"},
           {"units_mass", "slug"},
           {"units_time", "s"},
           {"units_force", "lbf"},
           {"status", "complete"}})
    stringAttribute(f, k, v);
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::int64_t>>{{"schema_version", 1},
                                                                              {"cases", 3},
                                                                              {"ok", 2},
                                                                              {"failed", 1},
                                                                              {"interrupted", 0},
                                                                              {"not_run", 0}})
    intAttribute(f, k, v);
  ints(f, "/cases/index", {1, 2, 3});
  strings(f, "/cases/status", {"ok", "failed", "ok"});
  strings(f, "/cases/message",
          breakIt ? std::vector<std::string>{"", "x"}
                  : std::vector<std::string>{"", "t3.toml: integrator failure at t = 0.5", ""});
  const hid_t in = dataset(f, "/inputs/magnitude", H5T_NATIVE_DOUBLE,
                           std::vector<double>{20.0, 5.0, 10.0}.data(), {3});
  stringAttribute(in, "key", "load.magnitude");
  stringAttribute(in, "kind", "values");
  stringAttribute(in, "units", "lbf");
  H5Dclose(in);
  std::string list;
  for (std::size_t k = 0; k < kLoads.size(); ++k) {
    peaks(f, kLoads[k], 100 * k, k % 2 ? "lbf*ft" : "lbf");
    list += kLoads[k] + "\n";
  }
  peaks(f, "/control/cmg/torque", 7, "lbf*ft");
  list += "/control/cmg/torque";
  const hid_t g = H5Gopen2(f, "/peaks", H5P_DEFAULT);
  stringAttribute(g, "datasets", list);
  H5Gclose(g);
  doubles(f, "/attitude_error/peak", {0.01, nan, 0.03}, {3}, "", "rad");
  const hid_t a = H5Dopen2(f, "/attitude_error/peak", H5P_DEFAULT);
  stringAttribute(a, "source", "control");
  H5Dclose(a);
  doubles(f, "/attitude_error/time", {1.0, nan, 2.0}, {3}, "", "s");
  doubles(f, "/envelope/attitude_error/peak", {0.03}, {1}, "", "rad");
  doubles(f, "/envelope/attitude_error/time", {2.0}, {1}, "", "s");
  ints(f, "/envelope/attitude_error/case", {3});
  H5Fclose(f);
}

class SweepReport : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-sweep-report");
    fs::create_directories(dir_ / "pulses");
    writeTable(dir_ / "pulses/sweep.h5", false);
    const flexdyn::test::RunResult r = runFlexdyn("report pulses/sweep.h5", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    html_ = slurp(dir_ / "pulses/sweep.html");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static std::string html_;
};

fs::path SweepReport::dir_;
std::string SweepReport::html_;

} // namespace

TEST_F(SweepReport, CasesTableHoldsInputsStatusAndErrors) {
  const auto rows = flexdyn::test::tableValues(html_, "cases");
  ASSERT_EQ(rows.size(), 3u);
  // case, status (text), message (text), magnitude [lbf], attitude error; NaN shown as "-".
  EXPECT_EQ(rows[0], (std::vector<std::string>{"1", "", "", "20", "0.01"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"2", "", "", "5", ""}));
  EXPECT_EQ(rows[2], (std::vector<std::string>{"3", "", "", "10", "0.03"}));
  for (const char* want : {"<th>magnitude [lbf]</th>", "<td>failed</td>",
                           "<td>t3.toml: integrator failure at t = 0.5</td>",
                           "<div class=\"banner error\">1 of 3 cases failed (2: t3.toml: "
                           "integrator failure at t = 0.5)",
                           "Sweep report: sweep.h5", "flexdyn report pulses/sweep.h5",
                           "flexdyn sweep pulses.toml --out pulses", "key = &quot;load.magnitude"})
    EXPECT_NE(html_.find(want), std::string::npos) << want;
  EXPECT_EQ(html_.find("banner warning"), std::string::npos); // the sweep is complete
}

TEST_F(SweepReport, EnvelopeByBothMethodsWithTheCaseOfEach) {
  const auto rows = flexdyn::test::tableValues(html_, "envelope-beam");
  ASSERT_EQ(rows.size(), 6u);
  // Row k: F x y z, M x y z; MA from the dataset written with base 0 (force) or 100 (moment),
  // MD with 200 or 300: signed -(30 + column + base) at 1.5 + 0.1 column, case 3.
  for (std::size_t k = 0; k < 6; ++k) {
    const double c = static_cast<double>(k % 3), ma = k < 3 ? 0 : 100, md = k < 3 ? 200 : 300;
    ASSERT_EQ(rows[k].size(), 8u);
    EXPECT_EQ(std::stod(rows[k][2]), -(30 + c + ma)) << k;
    EXPECT_DOUBLE_EQ(std::stod(rows[k][3]), 1.5 + 0.1 * c) << k;
    EXPECT_EQ(rows[k][4], "3");
    EXPECT_EQ(std::stod(rows[k][5]), -(30 + c + md)) << k;
    EXPECT_EQ(rows[k][7], "3");
  }
  const auto other = flexdyn::test::tableValues(html_, "envelope-other");
  ASSERT_EQ(other.size(), 4u); // the attitude error, the torque's three columns
  EXPECT_EQ(other[0][3], "0.03");
  EXPECT_EQ(other[0][5], "3");
  EXPECT_EQ(std::stod(other[3][3]), -39.0);
  EXPECT_NE(html_.find("<td>/control/cmg/torque</td>"), std::string::npos);
}

TEST_F(SweepReport, PeaksAgainstEachParameterRenderInChromium) {
  // One figure for the appendage and one of the attitude error and the torque.
  EXPECT_NE(html_.find("alt=\"beam: peak interface loads against magnitude\""), std::string::npos);
  EXPECT_NE(html_.find("alt=\"attitude error and other peaks against magnitude\""),
            std::string::npos);
  flexdyn::test::expectRenderedWithImages(dir_, dir_ / "pulses/sweep.html", 2);
}

TEST_F(SweepReport, BrokenTableIsAOneLineError) {
  writeTable(dir_ / "broken.h5", true);
  const flexdyn::test::RunResult r = runFlexdyn("report broken.h5", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("broken.h5: /cases/message: does not have 3 rows"), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "broken.html"));
  const flexdyn::test::RunResult times =
      runFlexdyn("report pulses/sweep.h5 --out t.html --listing-times 1", dir_);
  EXPECT_EQ(times.status, 2);
  EXPECT_NE(times.err.find("a sweep table has no listing"), std::string::npos) << times.err;
  flexdyn::test::expectNoTemporaries(dir_);
}
