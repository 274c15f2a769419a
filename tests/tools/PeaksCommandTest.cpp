// flexdyn peaks end to end: on a direct transient and a coupled simulation run and on files
// written here, every peak, sign and time equals the one found in the datasets read back with
// solve::ResultsReader, the window is honoured (inclusive), the CSV reads back exactly, and bad
// input (empty window, missing path, not a results file, NaN) is refused by name with no CSV.
#include "solve/ResultsFile.hpp"
#include "solve/ResultsReader.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using flexdyn::solve::ResultsReader;
using flexdyn::test::RunResult;
using flexdyn::test::slurp;

struct Row {
  std::string path, column;
  double peak, value, time;
  std::string units;
};

/// One CSV record: fields split on commas outside double quotes, "" read as ".
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"')
      fields.back() += line[++i];
    else if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      fields.emplace_back();
    else
      fields.back() += c;
  }
  return fields;
}

/// The rows of `flexdyn peaks --csv` output; the header is checked.
std::vector<Row> readCsv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "path,column,peak,signed,time,units");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = csvFields(line);
    EXPECT_EQ(f.size(), 6u) << line;
    if (f.size() != 6) continue;
    rows.push_back({f[0], f[1], std::stod(f[2]), std::stod(f[3]), std::stod(f[4]), f[5]});
  }
  return rows;
}

/// Rows grouped by dataset, in file order within each.
std::map<std::string, std::vector<Row>> byPath(const std::vector<Row>& rows) {
  std::map<std::string, std::vector<Row>> m;
  for (const Row& r : rows) m[r.path].push_back(r);
  return m;
}

/// Every row of `path` equals the first largest |value| of the flattened column in the window.
void expectPeaksOf(const ResultsReader& r, const std::string& path, const std::vector<Row>& rows,
                   double from = -std::numeric_limits<double>::infinity(),
                   double to = std::numeric_limits<double>::infinity()) {
  const flexdyn::solve::ResultsSeries s = r.read(path);
  const size_t stride = s.values.size() / s.dims[0];
  ASSERT_EQ(rows.size(), stride) << path;
  for (size_t c = 0; c < stride; ++c) {
    double best = -1, value = 0, time = 0;
    for (size_t i = 0; i < r.time().size(); ++i) {
      const double v = s.values[i * stride + c];
      if (r.time()[i] < from || r.time()[i] > to || std::abs(v) <= best) continue;
      best = std::abs(v);
      value = v;
      time = r.time()[i];
    }
    EXPECT_EQ(rows[c].peak, best) << path << " " << rows[c].column;
    EXPECT_EQ(rows[c].value, value) << path << " " << rows[c].column;
    EXPECT_EQ(rows[c].time, time) << path << " " << rows[c].column;
    EXPECT_EQ(rows[c].units, s.units) << path;
  }
}

class PeaksCommand : public ::testing::Test {
protected:
  void SetUp() override { dir_ = flexdyn::test::emptyDirectory("flexdyn-peaks", true); }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult flexdyn(const std::string& args) const { return flexdyn::test::runFlexdyn(args, dir_); }

  /// t = i/100, i = 0..100 (s); /loads/a/force x = sin(2 pi t), y = -3t, z = 0.5;
  /// /control/cmg/gimbal = 1 - t; events, a [5] float table and an int64 index, which are no
  /// histories; `nanAt` >= 0 puts a NaN
  /// into /loads/a/force y at that sample.
  fs::path writeResults(const std::string& name = "run.h5", int nanAt = -1) const {
    const int nt = 101;
    std::vector<double> t(nt), force(3 * nt), gimbal(nt);
    for (int i = 0; i < nt; ++i) {
      t[i] = i / 100.0;
      force[3 * i] = std::sin(2 * M_PI * t[i]);
      force[3 * i + 1] = i == nanAt ? std::nan("") : -3 * t[i];
      force[3 * i + 2] = 0.5;
      gimbal[i] = 1 - t[i];
    }
    flexdyn::solve::ResultsWriter w(name);
    w.dataset("/time", t, {nt}, "s");
    w.dataset("/loads/a/force", force, {nt, 3}, "lbf");
    w.attribute("/loads/a/force", "columns", std::string("x y z"));
    w.dataset("/control/cmg/gimbal", gimbal, {nt}, "rad");
    w.dataset("/control/events", std::vector<double>(3 * nt, 9.0), {nt, 3}, "s");
    w.dataset("/meta/table", std::vector<double>{1, 2, 3, 4, 5}, {5});
    w.dataset("/meta/ids", std::vector<std::int64_t>{7, 8}, {2});
    w.save(dir_ / name);
    return dir_ / name;
  }

  /// A one-line flexdyn error holding every fragment; no CSV and no temporary left.
  void expectRefused(const RunResult& r, const std::vector<std::string>& fragments) const {
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(r.err.rfind("flexdyn", 0), 0u) << r.err;
    const std::string first = r.err.substr(0, r.err.find('\n'));
    for (const std::string& f : fragments) EXPECT_NE(first.find(f), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "p.csv"));
    flexdyn::test::expectNoTemporaries(dir_);
  }

  fs::path dir_;
};

} // namespace

TEST_F(PeaksCommand, HelpShowsUsageAndOptions) {
  const RunResult r = flexdyn("peaks --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("flexdyn peaks RESULTS.h5 [--path P]... [--from T0] [--to T1] [--csv FILE]"),
            std::string::npos)
      << r.out;
  for (const char* opt : {"--path", "--from", "--to", "--csv"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  EXPECT_NE(flexdyn("--help").out.find("peaks"), std::string::npos);
}

TEST_F(PeaksCommand, TransientRunEveryHistory) {
  const std::string deck = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/sdof_spring_mass.bdf";
  const RunResult run = flexdyn("transient " + deck +
                                " --load 1,1,step:10 --dt 0.001 --duration 1 "
                                "--output-interval 0.01 --out fe.h5 -q");
  ASSERT_EQ(run.status, 0) << run.err;
  const RunResult r = flexdyn("peaks fe.h5 --csv p.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = byPath(readCsv(dir_ / "p.csv"));
  // Every float history, not /time nor the int64 /grids/id and /spc_forces/dofs.
  std::set<std::string> paths;
  for (const auto& [p, _] : rows) paths.insert(p);
  EXPECT_EQ(paths, (std::set<std::string>{"/energy/kinetic", "/energy/strain",
                                          "/grids/acceleration", "/grids/displacement",
                                          "/grids/velocity", "/spc_forces/values"}));
  const ResultsReader reader(dir_ / "fe.h5");
  for (const auto& [p, rs] : rows) expectPeaksOf(reader, p, rs);
  // [nt, 1, 6] columns are grid:component; the step drives T1 to 2 F/k where cos 20t = -1.
  ASSERT_EQ(rows.at("/grids/displacement").size(), 6u);
  EXPECT_EQ(rows.at("/grids/displacement")[0].column, "0:0");
  EXPECT_EQ(rows.at("/grids/displacement")[5].column, "0:5");
  EXPECT_NEAR(rows.at("/grids/displacement")[0].value, 2 * 10.0 / 400.0, 1e-4);
  EXPECT_NEAR(std::cos(20 * rows.at("/grids/displacement")[0].time), -1, 0.01);
  EXPECT_EQ(rows.at("/energy/kinetic")[0].column, "kinetic");
  // The table names each dataset; units with commas are quoted in the CSV and read back whole.
  for (const std::string& p : paths) EXPECT_NE(r.out.find(p), std::string::npos) << p;
  EXPECT_NE(rows.at("/grids/displacement")[0].units.find(", rad"), std::string::npos);
}

TEST_F(PeaksCommand, SimulationRunGroupsAndDatasets) {
  const fs::path src(FLEXDYN_SOURCE_DIR);
  fs::copy_file(src / "data/scenarios/table3_simulate.toml", dir_ / "t3.toml");
  ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
      {"modes " + (src / "data/decks/table1_table3_cantilever.bdf").string() +
           " --out table1_table3_cantilever.h5 --component cantilever --nmodes 10 --interface 1 "
           "--normalize grid:41,2 -q",
       "simulate t3.toml --out sim.h5 -q"},
      dir_));
  const RunResult r =
      flexdyn("peaks sim.h5 --path /loads/beam/ --path states/velocity --path /loads/beam/"
              "modal_acceleration/force --csv p.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Row> all = readCsv(dir_ / "p.csv");
  const auto rows = byPath(all);
  const ResultsReader reader(dir_ / "sim.h5");
  std::vector<std::string> expected = reader.datasets("/loads/beam");
  expected.push_back("/states/velocity"); // the repeated force dataset is listed once
  std::vector<std::string> order;
  for (const Row& row : all)
    if (order.empty() || order.back() != row.path) order.push_back(row.path);
  EXPECT_EQ(order, expected);
  for (const auto& [p, rs] : rows) {
    expectPeaksOf(reader, p, rs);
    const auto columns = reader.read(p).columns;
    for (size_t c = 0; c < rs.size() && c < columns.size(); ++c)
      EXPECT_EQ(rs[c].column, columns[c]) << p;
  }
  EXPECT_EQ(rows.at("/loads/beam/modal_acceleration/force")[1].column, "y");
}

TEST_F(PeaksCommand, WindowIsInclusiveAndHonoured) {
  writeResults();
  const RunResult r = flexdyn("peaks run.h5 --from 0.25 --to 0.5 --csv p.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Row> all = readCsv(dir_ / "p.csv");
  const auto rows = byPath(all);
  ASSERT_EQ(all.size(), 4u); // x, y, z and the gimbal; not the events, table or ids
  const ResultsReader reader(dir_ / "run.h5");
  for (const auto& [p, rs] : rows) expectPeaksOf(reader, p, rs, 0.25, 0.5);
  const std::vector<Row>& f = rows.at("/loads/a/force");
  EXPECT_EQ(f[0].column, "x");
  EXPECT_DOUBLE_EQ(f[0].value, 1.0); // sin 2 pi t at t = 0.25, the window's first sample
  EXPECT_EQ(f[0].time, 0.25);
  EXPECT_EQ(f[1].value, -1.5); // -3t at the window's last sample, signed
  EXPECT_EQ(f[1].peak, 1.5);
  EXPECT_EQ(f[1].time, 0.5);
  EXPECT_EQ(f[2].time, 0.25); // a constant peaks first at the window's start
  EXPECT_EQ(rows.at("/control/cmg/gimbal")[0].value, 0.75);
  // Without a window the whole run counts; a single-instant window is one sample.
  ASSERT_EQ(flexdyn("peaks run.h5 --path /loads/a/force --csv p.csv").status, 0);
  EXPECT_EQ(readCsv(dir_ / "p.csv")[1].value, -3.0);
  const RunResult one = flexdyn("peaks run.h5 --path /control --from 0.3 --to 0.3 --csv p.csv");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(readCsv(dir_ / "p.csv").at(0).value, 0.7);
  EXPECT_NE(one.out.find("(1 sample)"), std::string::npos) << one.out;
}

TEST_F(PeaksCommand, TableIsAlignedWithUnits) {
  writeResults();
  const RunResult r = flexdyn("peaks run.h5 --path /loads");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> lines;
  std::stringstream ss(r.out);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 5u) << r.out; // span, header, x y z
  EXPECT_NE(lines[0].find("t = 0 .. 1 s (101 samples)"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("time [s]"), std::string::npos);
  const size_t units = lines[1].find("units");
  for (size_t k = 2; k < lines.size(); ++k) {
    EXPECT_EQ(lines[k].rfind("/loads/a/force", 0), 0u);
    EXPECT_EQ(lines[k].substr(units), "lbf") << r.out;
  }
  EXPECT_NE(lines[3].find(" -3 "), std::string::npos) << lines[3];
}

TEST_F(PeaksCommand, BadInputIsRefusedByName) {
  writeResults();
  writeResults("broken.h5", 40);
  std::ofstream(dir_ / "notes.txt") << "not hdf5\n";
  flexdyn::solve::ResultsWriter w("notime.h5");
  w.dataset("/loads/a/force", std::vector<double>{1, 2}, {2});
  w.save(dir_ / "notime.h5");

  expectRefused(flexdyn("peaks run.h5 --from 2 --to 3 --csv p.csv"), {"run.h5", "window"});
  expectRefused(flexdyn("peaks run.h5 --from 0.5 --to 0.2 --csv p.csv"), {"--from", "--to"});
  expectRefused(flexdyn("peaks run.h5 --path /loads/b --csv p.csv"), {"run.h5", "/loads/b"});
  expectRefused(flexdyn("peaks run.h5 --path /meta/table --csv p.csv"),
                {"run.h5", "/meta/table", "not a time history"});
  expectRefused(flexdyn("peaks run.h5 --path /meta/ids --csv p.csv"), {"run.h5", "/meta/ids"});
  expectRefused(flexdyn("peaks run.h5 --path /meta --csv p.csv"), {"run.h5", "/meta"});
  expectRefused(flexdyn("peaks run.h5 --path /time --csv p.csv"), {"run.h5", "/time"});
  expectRefused(flexdyn("peaks run.h5 --path /control/events --csv p.csv"),
                {"run.h5", "/control/events", "not a time history"});
  expectRefused(flexdyn("peaks notime.h5 --csv p.csv"), {"notime.h5", "not a results file"});
  expectRefused(flexdyn("peaks notes.txt --csv p.csv"), {"notes.txt", "not an HDF5 file"});
  expectRefused(flexdyn("peaks missing.h5 --csv p.csv"), {"missing.h5"});
  expectRefused(flexdyn("peaks broken.h5 --csv p.csv"),
                {"broken.h5", "/loads/a/force", "column y", "NaN", "t = 0.4"});
  // A NaN outside the window does not matter; a failed run keeps an earlier CSV as it was.
  ASSERT_EQ(flexdyn("peaks broken.h5 --to 0.39 --csv p.csv").status, 0);
  const std::string before = slurp(dir_ / "p.csv");
  EXPECT_NE(flexdyn("peaks broken.h5 --csv p.csv").status, 0);
  EXPECT_EQ(slurp(dir_ / "p.csv"), before);
  flexdyn::test::expectNoTemporaries(dir_);
}
