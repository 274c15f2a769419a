#pragma once
// A sweep's output folder DIR (docs/sweep.md "Outputs", "Interruption and resume"):
// DIR/manifest.txt names the sweep (its file and the hashes of its text and of the base
// scenario's), and each case's folder DIR/cases/NNNN holds its scenario.toml and, once it has
// run to an end, outcome.txt (its status, ok or failed, and message), and inputs.txt (the
// digest of the files its scenario reads, solve/ScenarioInputs). --resume skips exactly the
// cases whose outcome is there and whose scenario.toml and input files are the ones the sweep
// gives them now.

#include "solve/SweepDefinition.hpp"
#include "solve/SweepTableWriter.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace flexdyn::cli {

class SweepFolder {
public:
  explicit SweepFolder(std::filesystem::path dir) : dir_(std::move(dir)) {}

  const std::filesystem::path& path() const { return dir_; }
  /// DIR/cases/NNNN (4 digits or more).
  std::filesystem::path caseFolder(std::size_t index) const;

  /// Makes DIR and its manifest for a new sweep, or with `resume` checks that an existing
  /// manifest is this sweep's (a new one is made when there is none). std::runtime_error when
  /// DIR holds another sweep, or this one without `resume`.
  void claim(const solve::SweepDefinition& d, std::size_t cases, bool resume) const;

  struct Outcome {
    solve::CaseStatus status = solve::CaseStatus::Failed;
    std::string message;
  };
  /// The case's outcome, when it ran to an end with `scenarioText` as its scenario.
  std::optional<Outcome> outcome(std::size_t index, const std::string& scenarioText) const;
  /// Records the case's end (atomically).
  void record(std::size_t index, const Outcome& o) const;
  /// The digest of the case's input files when its scenario was written ("" when none).
  std::string inputs(std::size_t index) const;
  /// Writes the case's scenario and its inputs' digest (atomically) and forgets any outcome it
  /// had.
  void writeScenario(std::size_t index, const std::string& text, const std::string& inputs) const;

private:
  std::filesystem::path dir_;
};

} // namespace flexdyn::cli
