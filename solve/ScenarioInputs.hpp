#pragma once
// The files a scenario reads, and a digest of their contents: what tells a resumed sweep
// (docs/sweep.md "Interruption and resume") that a case's inputs changed since it ran, though
// its scenario text did not.

#include "solve/Scenario.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// The files `s` reads: each component's database, or for a deck-based component its deck and
/// every file the deck INCLUDEs (its cache database is derived from them), the LA..LE matrices
/// of [[internal_loads]], and the csv: tables of the force histories, hinge torques and array
/// drive commands. Sorted, without repeats. A deck or history that cannot be read names its
/// own file only: the run reports it.
std::vector<std::filesystem::path> scenarioInputFiles(const Scenario& s);

/// Digests of scenarios' inputs, each file read once however many scenarios name it (the files
/// are taken not to change while the object lives).
class ScenarioInputDigest {
public:
  /// One line per file of scenarioInputFiles(s): "<its content's fnv1a64> <path>", or
  /// "missing <path>" for a file that cannot be read.
  std::string listing(const Scenario& s);
  /// "fnv1a64:<16 hex digits>" of listing(s).
  std::string operator()(const Scenario& s);

private:
  std::map<std::filesystem::path, std::string> files_;
};

/// The files whose lines differ between two listings, each with what happened ("wing.h5
/// (changed)", "(missing)", "(not read before)", "(not read now)"), in path order.
std::vector<std::string> changedInputs(const std::string& before, const std::string& now);

} // namespace flexdyn::solve
