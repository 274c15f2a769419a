// flexdyn simulate SCENARIO.toml --out RESULTS.h5: the coupled rigid + flexible time-domain
// solve (solve/Simulation.hpp) with interaction loads, progress on stderr, atomic output; with
// [spin] in the scenario the spinning station (artificial G, solve/ArtificialGravitySystem.hpp);
// with [control] (or [orbit], [attitude_reference]) the structure in its control loop.
#include "Options.hpp"
#include "SimulationRun.hpp"

#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"
#include "solve/ScenarioInputs.hpp"
#include "solve/SimulationResults.hpp"

#include <cmath>
#include <optional>

namespace flexdyn::cli {

int runSimulate(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("scenario", po::value<std::string>(), "scenario file (TOML)")(
      "out", po::value<std::string>(),
      "results file (HDF5) to write (with --resume: instead of "
      "replacing RESULTS.h5)")(
      "resume", po::value<std::string>(),
      "continue an interrupted run from the last checkpoint in its results file, RESULTS.h5 "
      "(its scenario and databases as they were)")(
      "checkpoint-interval", po::value<double>()->default_value(0.0),
      "keep a checkpoint of the full state in the results file every this much simulated time "
      "(also one when interrupted), for --resume")(
      "csv", po::value<std::string>(), "also write every series as CSV into this folder")(
      "listing", po::value<std::string>(),
      "write the summary listing ([simulation] summary_interval) to this file instead of stdout")(
      "quiet,q", po::bool_switch(), "no progress on stderr");
  po::positional_options_description pos;
  pos.add("scenario", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn simulate SCENARIO.toml --out RESULTS.h5 [--csv DIR] [--listing FILE] "
                    "[--checkpoint-interval T]\n       flexdyn simulate --resume RESULTS.h5 "
                    "[--out OTHER.h5] [--csv DIR] [--listing FILE]",
                    desc, pos, args, vm))
    return 0;
  const bool quiet = vm["quiet"].as<bool>();
  const bool resume = vm.count("resume") > 0;
  if (resume == (vm.count("scenario") > 0))
    throw UsageError{"give a scenario (and --out), or --resume RESULTS.h5"};
  if (!resume && !vm.count("out")) throw UsageError{"the option '--out' is required"};
  const double every = vm["checkpoint-interval"].as<double>();
  if (!(every >= 0) || !std::isfinite(every))
    throw UsageError{"--checkpoint-interval must be a time >= 0"};

  // A resumed run: the scenario kept in the results, the last checkpoint there.
  std::optional<solve::Checkpoint> from;
  std::filesystem::path resumed;
  std::optional<std::string> inputsBefore; // the files the run read, as it began
  if (resume) {
    resumed = vm["resume"].as<std::string>();
    const solve::ResultsReader r(resumed);
    if (r.status() == "complete")
      throw std::runtime_error(resumed.string() + ": the run is complete: nothing to resume");
    inputsBefore = r.rootAttribute("input_files");
    from = solve::readCheckpoint(resumed);
  }
  const solve::Scenario scenario = [&] {
    if (!resume) return solve::readScenario(vm["scenario"].as<std::string>());
    const solve::ResultsReader r(resumed);
    const auto text = r.rootAttribute("scenario"), file = r.rootAttribute("scenario_file");
    if (!text || !file) throw std::runtime_error(resumed.string() + ": no scenario to resume");
    return solve::parseScenario(*text, *file);
  }();
  if (inputsBefore) { // the files the run read hold what they held when it began
    const std::vector<std::string> changed =
        solve::changedInputs(*inputsBefore, solve::ScenarioInputDigest{}.listing(scenario));
    if (!changed.empty()) {
      std::string list;
      for (const std::string& c : changed) list += (list.empty() ? "" : ", ") + c;
      throw std::runtime_error(resumed.string() + ": cannot resume: " + list +
                               " since the run began; run the scenario again from the start");
    }
  }
  solve::SimulationSetup setup = setUpSimulation(scenario, "simulate");
  if (resume) { // the control systems' discrete state must be this scenario's
    const std::size_t need = setup.loop ? setup.loop->discreteSize() : 0;
    if (from->control.size() != need)
      throw std::runtime_error(resumed.string() + ": /checkpoint/control holds " +
                               std::to_string(from->control.size()) +
                               " values, the scenario's control systems " + std::to_string(need) +
                               ": not a checkpoint of this scenario");
  }
  SimulationRequest request;
  request.results = vm.count("out") ? vm["out"].as<std::string>() : resumed.string();
  if (vm.count("csv")) request.csv = vm["csv"].as<std::string>();
  if (vm.count("listing")) request.listing = vm["listing"].as<std::string>();
  request.checkpointInterval = every;
  request.resume = from;
  request.resumed = resumed;
  request.command = "flexdyn simulate";
  for (const std::string& s : args) request.command += " " + s;
  request.quiet = quiet;
  const SimulationOutcome run = runSimulation(scenario, setup, request);
  if (run.result.status == solve::SimulationStatus::Interrupted) return run.interruptExit;
  if (run.result.status != solve::SimulationStatus::Success)
    throw std::runtime_error(scenario.file.string() + ": " + run.result.message +
                             "; the results up to then are in " + request.results.string() +
                             " (status = failed)");
  return 0;
}

} // namespace flexdyn::cli
