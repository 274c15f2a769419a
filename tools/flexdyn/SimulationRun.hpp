#pragma once
// One coupled simulation as flexdyn simulate (and flexdyn run) writes it: the scenario set up
// (its deck components built into the cache, said on stderr), then the solve streamed into
// the results file (atomically, under its lock), SIGINT/SIGTERM stopping it at its next output
// with everything up to then kept, then the CSV and the summary listing.

#include "solve/Scenario.hpp"
#include "solve/Simulation.hpp"
#include "solve/SimulationSetup.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace flexdyn::cli {

/// What to write of the run and how to say it.
struct SimulationRequest {
  std::filesystem::path results;
  std::optional<std::filesystem::path> csv;     // a folder for every series as CSV
  std::optional<std::filesystem::path> listing; // the summary listing; stdout without it
  double checkpointInterval = 0;
  std::optional<solve::Checkpoint> resume; // continue `resumed` from this checkpoint
  std::filesystem::path resumed;
  std::string command;           // recorded in the results
  std::string name = "simulate"; // the command, naming the lines on stderr
  bool quiet = false;            // no progress
};

struct SimulationOutcome {
  solve::SimulationResult result;
  int interruptExit = 0; // 128 + the signal of an interrupted run
};

/// The scenario's set-up (solve::buildSimulation), its cache entries and warnings said on
/// stderr as the command `name`'s ("flexdyn simulate: ...").
solve::SimulationSetup setUpSimulation(const solve::Scenario& scenario, const std::string& name);

/// Runs `setup` into the request's outputs. An interrupted run says so on stderr; a failed one
/// is returned (its results, status failed, written) for the caller to report.
SimulationOutcome runSimulation(const solve::Scenario& scenario, solve::SimulationSetup& setup,
                                const SimulationRequest& request);

} // namespace flexdyn::cli
