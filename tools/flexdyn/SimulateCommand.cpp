// flexdyn simulate SCENARIO.toml --out RESULTS.h5: the coupled rigid + flexible time-domain
// solve (solve/Simulation.hpp) with interaction loads, progress on stderr, atomic output; with
// [spin] in the scenario the spinning station (artificial G, solve/ArtificialGravitySystem.hpp);
// with [control] (or [orbit], [attitude_reference]) the structure in its control loop.
#include "AtomicOutput.hpp"
#include "Options.hpp"

#include "solve/Scenario.hpp"
#include "solve/SimulationResults.hpp"
#include "solve/SimulationSetup.hpp"
#include "solve/SummaryListing.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace flexdyn::cli {

int runSimulate(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("scenario", po::value<std::string>()->required(), "scenario file (TOML)")(
      "out", po::value<std::string>()->required(), "results file (HDF5) to write")(
      "csv", po::value<std::string>(), "also write every series as CSV into this folder")(
      "listing", po::value<std::string>(),
      "write the summary listing ([simulation] summary_interval) to this file instead of stdout")(
      "quiet,q", po::bool_switch(), "no progress on stderr");
  po::positional_options_description pos;
  pos.add("scenario", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn simulate SCENARIO.toml --out RESULTS.h5 [--csv DIR] [--listing FILE]",
                    desc, pos, args, vm))
    return 0;
  const bool quiet = vm["quiet"].as<bool>();

  const solve::Scenario scenario = solve::readScenario(vm["scenario"].as<std::string>());
  solve::SimulationSetup setup = solve::buildSimulation(scenario);
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  if (!quiet)
    setup.options.progress = [&](double t, double fraction) {
      const auto now = std::chrono::steady_clock::now();
      if (fraction < 1.0 && std::chrono::duration<double>(now - last).count() < 0.5) return;
      last = now;
      std::fprintf(stderr, "flexdyn simulate: %3.0f%%  t = %g %s  (%.1f s wall)\n",
                   100.0 * fraction, t, setup.units.time.c_str(),
                   std::chrono::duration<double>(now - start).count());
    };
  const solve::SimulationResult res = solve::simulate(setup);
  if (res.status != solve::SimulationStatus::Success)
    throw std::runtime_error(scenario.file.string() + ": " + res.message);

  std::string command = "flexdyn simulate";
  for (const std::string& s : args) command += " " + s;
  const std::string out = vm["out"].as<std::string>();
  writeAtomically(out, [&](const std::filesystem::path& tmp) {
    solve::writeSimulationResults(tmp, scenario, setup, res, {"flexdyn " FLEXDYN_VERSION, command});
  });
  if (vm.count("csv"))
    solve::writeSimulationCsv(vm["csv"].as<std::string>(), res,
                              solve::simulationSeries(setup, res));
  if (setup.summaryInterval > 0) {
    if (vm.count("listing")) {
      const std::string path = vm["listing"].as<std::string>();
      writeAtomically(path, [&](const std::filesystem::path& tmp) {
        std::ofstream f(tmp);
        solve::writeSummaryListing(f, setup, res, setup.summaryInterval);
        if (!f) throw std::runtime_error(path + ": cannot write the listing");
      });
    } else {
      solve::writeSummaryListing(std::cout, setup, res, setup.summaryInterval);
    }
  }
  if (!quiet)
    std::fprintf(stderr,
                 "flexdyn simulate: %g %s simulated in %.3f s wall (%.0fx real time), %ld steps, "
                 "%ld restarts, %ld evaluations (%s); wrote %s\n",
                 setup.options.duration, setup.units.time.c_str(), res.wallSeconds,
                 setup.options.duration / std::max(res.wallSeconds, 1e-9), res.steps, res.restarts,
                 res.rhsEvaluations, solve::toString(setup.options.integrator), out.c_str());
  return 0;
}

} // namespace flexdyn::cli
