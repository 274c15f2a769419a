#include "SweepFolder.hpp"

#include "AtomicOutput.hpp"

#include "solve/ContentHash.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace flexdyn::cli {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The value of `key = value` in a manifest's text ("" when absent).
std::string field(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + " = ", 0) == 0) return line.substr(key.size() + 3);
  return "";
}

} // namespace

fs::path SweepFolder::caseFolder(std::size_t index) const {
  char b[32];
  std::snprintf(b, sizeof b, "%04zu", index);
  return dir_ / "cases" / b;
}

void SweepFolder::claim(const solve::SweepDefinition& d, std::size_t cases, bool resume) const {
  fs::create_directories(dir_ / "cases");
  const fs::path manifest = dir_ / "manifest.txt";
  const std::string text =
      "# flexdyn sweep: what --resume compares\nsweep_file = " + d.file.string() +
      "\nsweep_hash = " + solve::fnv1a64(d.text) + "\nscenario_file = " + d.scenario.string() +
      "\nscenario_hash = " + solve::fnv1a64(d.scenarioText) + "\ncases = " + std::to_string(cases) +
      "\n";
  if (fs::exists(manifest)) {
    const std::string old = slurp(manifest);
    if (!resume)
      throw std::runtime_error(dir_.string() + " holds a sweep (" + manifest.string() +
                               "): --resume continues it; or give another --out");
    for (const char* k : {"sweep_hash", "scenario_hash", "cases"})
      if (field(old, k) != field(text, k))
        throw std::runtime_error(dir_.string() + ": cannot resume: the " +
                                 (std::string(k) == "sweep_hash" ? "sweep file " + d.file.string()
                                  : std::string(k) == "scenario_hash"
                                      ? "base scenario " + d.scenario.string()
                                      : std::string("number of cases")) +
                                 " changed since the sweep began (" + field(old, k) + ", now " +
                                 field(text, k) + "); run it into another --out");
    return;
  }
  writeTextAtomically(manifest, text);
}

std::optional<SweepFolder::Outcome> SweepFolder::outcome(std::size_t index,
                                                         const std::string& scenarioText) const {
  const fs::path folder = caseFolder(index);
  if (!fs::exists(folder / "outcome.txt") || slurp(folder / "scenario.toml") != scenarioText)
    return std::nullopt;
  std::istringstream in(slurp(folder / "outcome.txt"));
  std::string status, message;
  std::getline(in, status);
  std::getline(in, message);
  const auto s = solve::caseStatusFromString(status);
  if (!s || (*s != solve::CaseStatus::Ok && *s != solve::CaseStatus::Failed)) return std::nullopt;
  if (*s == solve::CaseStatus::Ok && !fs::exists(folder / "results.h5")) return std::nullopt;
  return Outcome{*s, message};
}

void SweepFolder::record(std::size_t index, const Outcome& o) const {
  std::string message = o.message;
  for (char& c : message)
    if (c == '\n') c = ' ';
  writeTextAtomically(caseFolder(index) / "outcome.txt",
                      std::string(solve::toString(o.status)) + "\n" + message + "\n");
}

std::string SweepFolder::inputs(std::size_t index) const {
  const fs::path file = caseFolder(index) / "inputs.txt";
  std::string text = fs::exists(file) ? slurp(file) : "";
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

void SweepFolder::writeScenario(std::size_t index, const std::string& text,
                                const std::string& inputs) const {
  const fs::path folder = caseFolder(index);
  fs::create_directories(folder);
  fs::remove(folder / "outcome.txt");
  writeTextAtomically(folder / "scenario.toml", text);
  writeTextAtomically(folder / "inputs.txt", inputs + "\n");
}

} // namespace flexdyn::cli
