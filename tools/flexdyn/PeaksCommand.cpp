// flexdyn peaks RESULTS.h5 [--path P]... [--from T0] [--to T1] [--csv FILE]: the largest
// |value| of every column of a results file's time histories, its sign, time and units.
#include "AtomicOutput.hpp"
#include "Options.hpp"
#include "PeakFinder.hpp"

#include "solve/ResultsReader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

namespace flexdyn::cli {

namespace {

constexpr const char* kUsage =
    "flexdyn peaks RESULTS.h5 [--path P]... [--from T0] [--to T1] [--csv FILE]\n\n"
    "The largest |value| of each column of each time history (a float dataset with one row per\n"
    "/time sample) of a `flexdyn simulate` or `flexdyn transient` results file: the peak, its\n"
    "signed value, the time of its first occurrence and the dataset's units, as a table on\n"
    "stdout and, with --csv, as CSV (path,column,peak,signed,time,units). Columns are named by\n"
    "the dataset's `columns` attribute (else 0, 1, ..); a [nt, n, m] dataset's by i:j (0-based,\n"
    "j by name when `columns` names the last dimension), a [nt] dataset's by its name.\n"
    "Without --path: every time history (not /time or /control/events). A NaN or infinite\n"
    "value in the window is an error.";

/// A CSV field, quoted when it holds a comma, quote or line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// "/a/b" for "a/b/", "/a/b" or "/a//b"; "/" for the root.
std::string normalized(const std::string& path) {
  std::string out;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '/');)
    if (!part.empty()) out += "/" + part;
  return out.empty() ? "/" : out;
}

std::string csvText(const std::vector<Peak>& peaks) {
  std::string csv = "path,column,peak,signed,time,units\n";
  for (const Peak& p : peaks)
    csv += csvField(p.path) + "," + csvField(p.column) + "," + exact(p.peak) + "," +
           exact(p.value) + "," + exact(p.time) + "," + csvField(p.units) + "\n";
  return csv;
}

void printTable(std::ostream& out, const std::vector<Peak>& peaks, const std::string& timeUnits) {
  std::vector<std::vector<std::string>> rows{
      {"path", "column", "peak", "signed",
       "time" + (timeUnits.empty() ? "" : " [" + timeUnits + "]"), "units"}};
  for (const Peak& p : peaks)
    rows.push_back({p.path, p.column, brief(p.peak), brief(p.value), brief(p.time),
                    p.units.empty() ? "-" : p.units});
  std::vector<size_t> width(rows[0].size(), 0);
  for (const auto& row : rows)
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : rows) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - row[c].size(), ' ');
      const bool number = c >= 2 && c <= 4; // right-aligned
      line += (c ? "  " : "") + (number ? pad + row[c] : row[c] + (c + 1 < row.size() ? pad : ""));
    }
    out << line << '\n';
  }
}

} // namespace

int runPeaks(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("results", po::value<std::string>()->required(), "results file (HDF5)")(
      "path", po::value<std::vector<std::string>>(),
      "a dataset, or a group for every time history under it (repeatable; default: all)")(
      "from", po::value<double>(), "window start T0 (inclusive; default: the first sample)")(
      "to", po::value<double>(), "window end T1 (inclusive; default: the last sample)")(
      "csv", po::value<std::string>(), "also write the peaks as CSV to FILE");
  po::positional_options_description pos;
  pos.add("results", 1);
  po::variables_map vm;
  if (!parseOptions(kUsage, desc, pos, args, vm)) return 0;

  const double inf = std::numeric_limits<double>::infinity();
  const double from = vm.count("from") ? vm["from"].as<double>() : -inf,
               to = vm.count("to") ? vm["to"].as<double>() : inf;
  for (const char* o : {"from", "to"})
    if (vm.count(o) && !std::isfinite(vm[o].as<double>()))
      throw UsageError{std::string("--") + o + " must be a finite time"};
  if (from > to) throw UsageError{"--from " + brief(from) + " is after --to " + brief(to)};

  const solve::ResultsReader reader(vm["results"].as<std::string>());
  if (const std::string w = reader.incompleteWarning(); !w.empty())
    std::cerr << "warning: " << w << "\n";
  PeakFinder finder(reader, from, to);
  const std::vector<std::string> paths =
      vm.count("path") ? vm["path"].as<std::vector<std::string>>() : std::vector<std::string>{"/"};
  for (const std::string& p : paths) finder.add(normalized(p));

  if (vm.count("csv")) {
    const std::string out = vm["csv"].as<std::string>();
    const std::string text = csvText(finder.peaks);
    writeTextAtomically(out, text);
    std::cerr << "flexdyn peaks: wrote " << out << '\n';
  }
  const std::vector<double>& t = reader.time();
  std::cout << reader.file().string() << ": peaks over t = " << brief(t[finder.first()]) << " .. "
            << brief(t[finder.last() - 1])
            << (reader.timeUnits().empty() ? "" : " " + reader.timeUnits()) << " ("
            << finder.last() - finder.first()
            << (finder.last() - finder.first() == 1 ? " sample)\n" : " samples)\n");
  printTable(std::cout, finder.peaks, reader.timeUnits());
  return 0;
}

} // namespace flexdyn::cli
