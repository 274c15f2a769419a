// flexdyn report end to end on the Table 3 scenario's results: a self-contained page (no file
// or network reference), its peak table equal to flexdyn peaks' CSV for the same file with the
// methods' differences right, the listing at chosen times, banners for interrupted and failed
// runs, one-line errors with nothing written; the page rendered by headless Chromium, every
// image loaded; plot --layout panels; a hinged, driven run's listing equal to simulate's.
#include "tests/tools/ReportPage.hpp"
#include "tests/tools/ResultsColumn.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using flexdyn::test::runCommand;
using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;

/// Sets the root's string attribute `name` (replacing it), as the results writer stores them.
void setRootAttribute(const fs::path& file, const std::string& name, const std::string& value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0) << file;
  if (H5Aexists(f, name.c_str()) > 0) H5Adelete(f, name.c_str());
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
}

/// flexdyn peaks' CSV: (path, column) -> {peak, signed, time}.
std::map<std::pair<std::string, std::string>, std::vector<double>> peaksCsv(const fs::path& p) {
  std::map<std::pair<std::string, std::string>, std::vector<double>> out;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() < 5) continue;
    out[{f[0], f[1]}] = {std::stod(f[2]), std::stod(f[3]), std::stod(f[4])};
  }
  return out;
}

class ReportCommand : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-report");
    const fs::path src(FLEXDYN_SOURCE_DIR);
    fs::copy_file(src / "data/scenarios/table3_simulate.toml", dir_ / "t3.toml");
    ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
        {"modes " + (src / "data/decks/table1_table3_cantilever.bdf").string() +
             " --out table1_table3_cantilever.h5 --component cantilever --nmodes 10 "
             "--interface 1 --normalize grid:41,2 -q",
         "select table1_table3_cantilever.h5 --component cantilever --interface 1 --nmodes 5",
         "simulate t3.toml --out t3.h5 -q --listing listing.txt", "report t3.h5",
         "peaks t3.h5 --path /loads/beam --csv peaks.csv"},
        dir_));
    html_ = slurp(dir_ / "t3.html");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path dir_;
  static std::string html_;
};

fs::path ReportCommand::dir_;
std::string ReportCommand::html_;

} // namespace

TEST_F(ReportCommand, PageIsSelfContained) {
  ASSERT_FALSE(html_.empty());
  EXPECT_EQ(html_.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html_.find("</html>"), std::string::npos);
  // Every src is a data: URI; no href, no CSS url(), no script, no external stylesheet.
  const std::regex src("src=\"([^\"]{0,22})");
  size_t images = 0;
  for (std::sregex_iterator m(html_.begin(), html_.end(), src), end; m != end; ++m, ++images)
    EXPECT_EQ((*m)[1].str(), "data:image/png;base64,");
  // One six-panel figure for the interface, one of the attitude.
  EXPECT_EQ(images, 2u);
  for (const char* bad : {"href=", "url(", "<script", "<link", "http://", "https://", "file:"})
    EXPECT_EQ(html_.find(bad), std::string::npos) << bad;
  // Provenance, units, the model and its database's participation.
  for (const char* want :
       {"flexdyn 0.1.0", "flexdyn simulate t3.toml --out t3.h5", "flexdyn report t3.h5",
        "length ft, mass slug, time s, force lbf", "lbf*ft", "t [s]", "table1_table3_cantilever.h5",
        "MPF ty", "5 modes kept", "SPACECRAFT EULER 321", "TIME = 0.0000 s", "TIME = 2.0000 s"})
    EXPECT_NE(html_.find(want), std::string::npos) << want;
  EXPECT_EQ(html_.find("class=\"banner"), std::string::npos); // a complete run
}

TEST_F(ReportCommand, PeakTableEqualsFlexdynPeaks) {
  const auto csv = peaksCsv(dir_ / "peaks.csv");
  const auto rows = flexdyn::test::tableValues(html_, "peaks-beam");
  ASSERT_EQ(rows.size(), 6u);
  const flexdyn::solve::ResultsReader r(dir_ / "t3.h5");
  for (size_t k = 0; k < 6; ++k) {
    const std::string q = k < 3 ? "force" : "moment", axis(1, static_cast<char>('x' + k % 3));
    const auto& v = rows[k];
    ASSERT_EQ(v.size(), 11u);
    const auto& ma = csv.at({"/loads/beam/modal_acceleration/" + q, axis});
    const auto& md = csv.at({"/loads/beam/modal_displacement/" + q, axis});
    // Exactly flexdyn peaks' signed values and times.
    EXPECT_EQ(std::stod(v[2]), ma[1]) << q << axis;
    EXPECT_EQ(std::stod(v[3]), ma[2]) << q << axis;
    EXPECT_EQ(std::stod(v[4]), md[1]) << q << axis;
    EXPECT_EQ(std::stod(v[5]), md[2]) << q << axis;
    // |MD| - |MA| and relative to |MA|.
    EXPECT_EQ(std::stod(v[6]), md[0] - ma[0]) << q << axis;
    if (ma[0] > 0) {
      EXPECT_DOUBLE_EQ(std::stod(v[7]), (md[0] - ma[0]) / ma[0]) << q << axis;
    } else {
      EXPECT_EQ(v[7], "") << q << axis; // "-": no relative difference of a zero peak
    }
    // The largest difference of the histories, from the file.
    const auto a = flexdyn::test::column(r, "/loads/beam/modal_acceleration/" + q, k % 3),
               d = flexdyn::test::column(r, "/loads/beam/modal_displacement/" + q, k % 3);
    double largest = 0;
    for (size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::abs(a[i] - d[i]));
    EXPECT_EQ(std::stod(v[8]), largest) << q << axis;
    if (ma[0] > 0) {
      EXPECT_DOUBLE_EQ(std::stod(v[10]), largest / ma[0]) << q << axis;
    }
  }
  // The Table 3 step loads the beam in y: a real force and moment there, and the methods agree
  // to well within the peak (docs/validation.md).
  EXPECT_GT(std::abs(std::stod(rows[1][2])), 0.5);
  EXPECT_LT(std::abs(std::stod(rows[1][7])), 0.05);
}

TEST_F(ReportCommand, ListingAtChosenTimesIsSimulatesListing) {
  const Result r = runFlexdyn("report t3.h5 --out chosen.html --listing-times 1,0.333", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string page = slurp(dir_ / "chosen.html");
  EXPECT_NE(page.find("TIME = 0.3300 s"), std::string::npos); // the nearest output, in order
  EXPECT_LT(page.find("TIME = 0.3300 s"), page.find("TIME = 1.0000 s"));
  EXPECT_EQ(page.find("TIME = 0.0000 s"), std::string::npos);
  // The block at t = 1 as flexdyn simulate listed it (summary_interval = 1), HTML-escaped.
  const std::string listing = slurp(dir_ / "listing.txt");
  const auto at = listing.find("TIME = 1.0000 s");
  ASSERT_NE(at, std::string::npos);
  std::string block = listing.substr(at, listing.find("=====", at) - at);
  block = block.substr(0, block.find_last_not_of("\n") + 1);
  EXPECT_NE(page.find(block), std::string::npos) << block;
}

TEST_F(ReportCommand, BannersForInterruptedAndFailedRuns) {
  for (const std::string status : {"interrupted", "failed"}) {
    const fs::path copy = dir_ / (status + ".h5");
    fs::copy_file(dir_ / "t3.h5", copy, fs::copy_options::overwrite_existing);
    ASSERT_NO_FATAL_FAILURE(setRootAttribute(copy, "status", status));
    ASSERT_NO_FATAL_FAILURE(setRootAttribute(copy, "status_message", "stopped at t = 2"));
    const Result r = runFlexdyn("report " + copy.string(), dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string page = slurp(dir_ / (status + ".html"));
    const std::string banner = status == "failed" ? "error" : "warning";
    EXPECT_NE(page.find("<div class=\"banner " + banner + "\">The run is " + status),
              std::string::npos)
        << status;
    EXPECT_NE(page.find("stopped at t = 2"), std::string::npos);
  }
}

TEST_F(ReportCommand, ErrorsAreOneLineAndWriteNothing) {
  const fs::path running = dir_ / "running.h5";
  fs::copy_file(dir_ / "t3.h5", running, fs::copy_options::overwrite_existing);
  ASSERT_NO_FATAL_FAILURE(setRootAttribute(running, "status", "running"));
  std::ofstream(dir_ / "notes.txt") << "not HDF5\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"report missing.h5 --out e.html", "missing.h5: no such file"},
      {"report notes.txt --out e.html", "notes.txt: not an HDF5 file"},
      {"report table1_table3_cantilever.h5 --out e.html", "/time: is missing"},
      {"report running.h5 --out e.html", "is incomplete"},
      {"report t3.h5 --out e.html --listing-times 1,x", "'x' is not a time"},
      {"report t3.h5 --out e.html --listing-times 5", "t = 5 is outside the results"},
      {"report t3.h5 --out nodir/e.html", "does not exist"}};
  for (const auto& [args, message] : cases) {
    const Result r = runFlexdyn(args, dir_);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), r.status == 2 ? 2 : 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "e.html")) << args;
  }
  // Without gnuplot on PATH: said so before anything is read or written.
  const Result r = runCommand(
      "PATH=/nonexistent " + std::string(FLEXDYN_BINARY) + " report t3.h5 --out e.html", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("gnuplot not found on PATH"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "e.html"));
  flexdyn::test::expectNoTemporaries(dir_);
  const Result help = runFlexdyn("report --help", dir_);
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--listing-times"), std::string::npos);
}

TEST_F(ReportCommand, HeadlessChromiumRendersEveryImage) {
  // The interface's six-panel figure and the attitude's.
  flexdyn::test::expectRenderedWithImages(dir_, dir_ / "t3.html", 2);
}

TEST_F(ReportCommand, PlotPanelsLayoutOneFigurePerInterface) {
  const Result r =
      runFlexdyn("plot t3.h5 --what loads --layout panels --format both --out panels", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir_ / "panels"))
    files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"loads_beam.png", "loads_beam.svg"}));
  const std::string svg = slurp(dir_ / "panels/loads_beam.svg");
  for (const char* label : {"force x [lbf]", "force z [lbf]", "moment x [lbf*ft]",
                            "moment z [lbf*ft]", "modal acceleration", "modal displacement"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  const Result bad = runFlexdyn("plot t3.h5 --layout grid --out p2", dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--layout must be separate or panels"), std::string::npos) << bad.err;
}

TEST(ReportCommandHinged, ListingEqualsSimulatesWithHingeAndDrive) {
  // Figure 47's hinged wing with its on-off drive, 10 s: hinge angles, rates and torques, the
  // control loop's torque; the whole listing read back from the file equals simulate's.
  const fs::path dir = flexdyn::test::emptyDirectory("flexdyn-report-hinged");
  std::string scenario =
      slurp(fs::path(FLEXDYN_SOURCE_DIR) / "data/scenarios/fig47_nonlinear_drive.toml");
  const std::string from = "duration = 100.0";
  ASSERT_NE(scenario.find(from), std::string::npos);
  scenario.replace(scenario.find(from), from.size(), "duration = 10.0\nsummary_interval = 5.0");
  std::ofstream(dir / "f47.toml") << scenario;
  ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
      {"mesh station --out decks",
       "modes decks/array.bdf --out station.h5 --component array --nmodes 17 --interface 1000 -q",
       "simulate f47.toml --out f47.h5 -q --listing listing.txt",
       "report f47.h5 --listing-times 10,5,0"},
      dir));
  const std::string page = slurp(dir / "f47.html");
  const auto begin = page.find("<pre>") + 5, end = page.find("</pre>");
  ASSERT_LT(begin, end);
  std::string listing = slurp(dir / "listing.txt");
  ASSERT_NE(listing.find("array_1 HINGE (DEG)"), std::string::npos);
  ASSERT_NE(listing.find("DRIVER CONTROL TORQUE"), std::string::npos);
  EXPECT_EQ(page.substr(begin, end - begin), listing); // nothing in it to escape
  EXPECT_NE(page.find("alt=\"f47.h5: array_1 hinges\""), std::string::npos);
  EXPECT_NE(page.find("holds no participation"), std::string::npos);
  fs::remove_all(dir);
}
