#include "solve/ScenarioInputs.hpp"

#include "solve/ContentHash.hpp"
#include "solve/ForceHistory.hpp"

#include "fem/DeckError.hpp"
#include "fem/DeckReader.hpp"

#include <algorithm>
#include <sstream>
#include <variant>

namespace flexdyn::solve {

namespace fs = std::filesystem;

namespace {

void addComponent(const std::optional<ComponentRef>& r, std::vector<fs::path>& files) {
  if (!r) return;
  if (!r->deck) {
    files.push_back(r->database);
    return;
  }
  try {
    for (const std::string& f : fem::deckFiles(r->deck->deck.string())) files.emplace_back(f);
  } catch (const fem::DeckError&) {
    files.push_back(r->deck->deck);
  }
}

void addHistory(const std::string& spec, const fs::path& dir, std::vector<fs::path>& files) {
  if (spec.find("csv:") == std::string::npos) return;
  try {
    const ForceHistory h = ForceHistory::parse(spec, dir);
    for (const ForceTerm& t : h.terms())
      if (const auto* table = std::get_if<TabulatedForce>(&t)) files.emplace_back(table->source);
  } catch (const ForceHistoryError&) {
    // unreadable: the run names it; the scenario text still tells the case apart
  }
}

} // namespace

std::vector<fs::path> scenarioInputFiles(const Scenario& s) {
  std::vector<fs::path> files;
  const fs::path dir = s.file.parent_path();
  addComponent(s.station.flexible, files);
  for (const AppendageSpec& a : s.appendages) {
    addComponent(a.ref, files);
    for (const std::string& spec : a.solver.hingeTorque) addHistory(spec, dir, files);
  }
  for (const ForceSpec& f : s.forces) addHistory(f.history, dir, files);
  for (const ArrayDriveSpec& d : s.control.arrayDrives) addHistory(d.command, dir, files);
  for (const InternalLoadsSpec& l : s.internalLoads)
    for (const fs::path& f : l.files)
      if (!f.empty()) files.push_back(f);
  for (fs::path& f : files) f = fs::absolute(f).lexically_normal();
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

std::string ScenarioInputDigest::listing(const Scenario& s) {
  std::string lines;
  for (const fs::path& f : scenarioInputFiles(s)) {
    auto [at, added] = files_.try_emplace(f);
    if (added) at->second = fnv1a64File(f).value_or("missing");
    lines += at->second + ' ' + f.string() + '\n';
  }
  return lines;
}

std::string ScenarioInputDigest::operator()(const Scenario& s) {
  return fnv1a64(listing(s));
}

namespace {

/// path -> digest ("missing") of a listing's lines.
std::map<std::string, std::string> entries(const std::string& listing) {
  std::map<std::string, std::string> m;
  std::istringstream in(listing);
  for (std::string line; std::getline(in, line);)
    if (const std::size_t at = line.find(' '); at != std::string::npos)
      m[line.substr(at + 1)] = line.substr(0, at);
  return m;
}

} // namespace

std::vector<std::string> changedInputs(const std::string& before, const std::string& now) {
  const auto b = entries(before), n = entries(now);
  std::map<std::string, std::string> changed;
  for (const auto& [path, digest] : b) {
    const auto it = n.find(path);
    if (it == n.end())
      changed[path] = "not read now";
    else if (it->second != digest)
      changed[path] = it->second == "missing" ? "missing" : "changed";
  }
  for (const auto& [path, digest] : n)
    if (!b.count(path)) changed[path] = "not read before";
  std::vector<std::string> out;
  for (const auto& [path, what] : changed) out.push_back(path + " (" + what + ")");
  return out;
}

} // namespace flexdyn::solve
