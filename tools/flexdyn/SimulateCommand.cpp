// flexdyn simulate SCENARIO.toml --out RESULTS.h5: the coupled rigid + flexible time-domain
// solve (solve/Simulation.hpp) with interaction loads, progress on stderr, atomic output; with
// [spin] in the scenario the spinning station (artificial G, solve/ArtificialGravitySystem.hpp);
// with [control] (or [orbit], [attitude_reference]) the structure in its control loop.
#include "AtomicOutput.hpp"
#include "InterruptSignals.hpp"
#include "Options.hpp"
#include "OutputLock.hpp"

#include "solve/ComponentCache.hpp"
#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"
#include "solve/SimulationResults.hpp"
#include "solve/SimulationSetup.hpp"
#include "solve/SummaryListing.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

namespace flexdyn::cli {

namespace {

/// Every series of the results file `h5` as CSV in `dir`, read back one at a time.
void writeCsv(const std::filesystem::path& dir, const std::filesystem::path& h5,
              const solve::SimulationSetup& setup) {
  const solve::ResultsReader reader(h5);
  std::vector<solve::SeriesTable> series;
  for (const solve::SeriesDefinition& d : solve::simulationSeriesDefinitions(setup)) {
    const solve::ResultsSeries r = reader.read(d.path);
    const auto cols = static_cast<Eigen::Index>(d.columns.size());
    series.push_back(
        {d.path, d.columns, d.units,
         Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
             r.values.data(), static_cast<Eigen::Index>(reader.time().size()), cols)});
    solve::writeSimulationCsv(dir, reader.time(), series);
    series.clear();
  }
}

} // namespace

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
  if (resume) {
    resumed = vm["resume"].as<std::string>();
    const solve::ResultsReader r(resumed);
    if (r.status() == "complete")
      throw std::runtime_error(resumed.string() + ": the run is complete: nothing to resume");
    from = solve::readCheckpoint(resumed);
  }
  const solve::Scenario scenario = [&] {
    if (!resume) return solve::readScenario(vm["scenario"].as<std::string>());
    const solve::ResultsReader r(resumed);
    const auto text = r.rootAttribute("scenario"), file = r.rootAttribute("scenario_file");
    if (!text || !file) throw std::runtime_error(resumed.string() + ": no scenario to resume");
    return solve::parseScenario(*text, *file);
  }();
  solve::SimulationSetup setup = solve::buildSimulation(scenario);
  for (const std::string& line : solve::describeCache(setup.cache, "simulate"))
    std::fprintf(stderr, "%s\n", line.c_str());
  for (const std::string& w : setup.warnings)
    std::fprintf(stderr, "flexdyn simulate: warning: %s: %s\n", scenario.file.string().c_str(),
                 w.c_str());
  if (resume) { // the control systems' discrete state must be this scenario's
    const std::size_t need = setup.loop ? setup.loop->discreteSize() : 0;
    if (from->control.size() != need)
      throw std::runtime_error(resumed.string() + ": /checkpoint/control holds " +
                               std::to_string(from->control.size()) +
                               " values, the scenario's control systems " + std::to_string(need) +
                               ": not a checkpoint of this scenario");
  }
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
  // Streamed to the temporary as the run goes; an interrupted or failed run keeps what it has.
  InterruptSignals signals;
  setup.options.interrupt = signals.flag();
  std::string command = "flexdyn simulate";
  for (const std::string& s : args) command += " " + s;
  const std::string out = vm.count("out") ? vm["out"].as<std::string>() : resumed.string();
  setup.options.resume = from;
  setup.options.checkpointInterval = every;
  solve::SimulationResult res, listed; // listed: the summary listing's outputs only
  const OutputLock lock(out); // a second run, or resume, into the same file waits for this one
  writeAtomically(out, [&](const std::filesystem::path& tmp) {
    std::optional<solve::SimulationResultsFile> made;
    if (resume) {
      std::filesystem::copy_file(resumed, tmp);
      made.emplace(tmp, setup, *from);
    } else {
      made.emplace(tmp, scenario, setup,
                   solve::SimulateRunInfo{"flexdyn " FLEXDYN_VERSION, command});
    }
    solve::SimulationResultsFile& file = *made;
    setup.options.checkpoint = [&](const solve::Checkpoint& c) { file.checkpoint(c); };
    setup.options.output = [&](double t, const Eigen::VectorXd& y, const solve::Snapshot& s) {
      std::string why = file.append(t, y, s);
      if (why.empty() && setup.summaryInterval > 0 &&
          solve::summaryListed(setup.options, t, setup.summaryInterval)) {
        listed.time.push_back(t);
        listed.states.push_back(y);
        listed.snapshots.push_back(s);
      }
      return why;
    };
    res = solve::simulate(setup);
    file.finish(res);
  });
  if (vm.count("csv")) writeCsv(vm["csv"].as<std::string>(), out, setup);
  if (setup.summaryInterval > 0) {
    if (vm.count("listing")) {
      const std::string path = vm["listing"].as<std::string>();
      writeAtomically(path, [&](const std::filesystem::path& tmp) {
        std::ofstream f(tmp);
        solve::writeSummaryListing(f, setup, listed, setup.summaryInterval);
        if (!f) throw std::runtime_error(path + ": cannot write the listing");
      });
    } else {
      solve::writeSummaryListing(std::cout, setup, listed, setup.summaryInterval);
    }
  }
  if (res.status == solve::SimulationStatus::Interrupted) {
    std::fprintf(stderr, "flexdyn simulate: %s; wrote %s (status = interrupted)\n",
                 res.message.c_str(), out.c_str());
    return signals.exitCode();
  }
  if (res.status != solve::SimulationStatus::Success)
    throw std::runtime_error(scenario.file.string() + ": " + res.message + "; the results up to " +
                             "then are in " + out + " (status = failed)");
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
