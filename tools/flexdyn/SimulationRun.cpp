#include "SimulationRun.hpp"

#include "AtomicOutput.hpp"
#include "InterruptSignals.hpp"
#include "OutputLock.hpp"

#include "solve/ComponentCache.hpp"
#include "solve/ResultsReader.hpp"
#include "solve/SimulationResults.hpp"
#include "solve/SummaryListing.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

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

solve::SimulationSetup setUpSimulation(const solve::Scenario& scenario, const std::string& name) {
  solve::SimulationSetup setup = solve::buildSimulation(scenario);
  for (const std::string& line : solve::describeCache(setup.cache, name))
    std::fprintf(stderr, "%s\n", line.c_str());
  for (const std::string& w : setup.warnings)
    std::fprintf(stderr, "flexdyn %s: warning: %s: %s\n", name.c_str(),
                 scenario.file.string().c_str(), w.c_str());
  return setup;
}

SimulationOutcome runSimulation(const solve::Scenario& scenario, solve::SimulationSetup& setup,
                                const SimulationRequest& request) {
  const std::string prefix = "flexdyn " + request.name;
  const char* tool = prefix.c_str();
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  if (!request.quiet)
    setup.options.progress = [&](double t, double fraction) {
      const auto now = std::chrono::steady_clock::now();
      if (fraction < 1.0 && std::chrono::duration<double>(now - last).count() < 0.5) return;
      last = now;
      std::fprintf(stderr, "%s: %3.0f%%  t = %g %s  (%.1f s wall)\n", tool, 100.0 * fraction, t,
                   setup.units.time.c_str(), std::chrono::duration<double>(now - start).count());
    };
  // Streamed to the temporary as the run goes; an interrupted or failed run keeps what it has.
  InterruptSignals signals;
  setup.options.interrupt = signals.flag();
  const std::filesystem::path& out = request.results;
  setup.options.resume = request.resume;
  setup.options.checkpointInterval = request.checkpointInterval;
  solve::SimulationResult res, listed; // listed: the summary listing's outputs only
  const OutputLock lock(out); // a second run, or resume, into the same file waits for this one
  writeAtomically(out, [&](const std::filesystem::path& tmp) {
    std::optional<solve::SimulationResultsFile> made;
    if (request.resume) {
      std::filesystem::copy_file(request.resumed, tmp);
      made.emplace(tmp, setup, *request.resume);
    } else {
      made.emplace(tmp, scenario, setup,
                   solve::SimulateRunInfo{"flexdyn " FLEXDYN_VERSION, request.command});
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
  if (request.csv) writeCsv(*request.csv, out, setup);
  if (setup.summaryInterval > 0) {
    if (request.listing) {
      const std::filesystem::path& path = *request.listing;
      writeAtomically(path, [&](const std::filesystem::path& tmp) {
        std::ofstream f(tmp);
        solve::writeSummaryListing(f, setup, listed, setup.summaryInterval);
        if (!f) throw std::runtime_error(path.string() + ": cannot write the listing");
      });
    } else {
      solve::writeSummaryListing(std::cout, setup, listed, setup.summaryInterval);
    }
  }
  if (res.status == solve::SimulationStatus::Interrupted) {
    std::fprintf(stderr, "%s: %s; wrote %s (status = interrupted)\n", tool, res.message.c_str(),
                 out.c_str());
    return {res, signals.exitCode()};
  }
  if (res.status == solve::SimulationStatus::Success && !request.quiet)
    std::fprintf(stderr,
                 "%s: %g %s simulated in %.3f s wall (%.0fx real time), %ld steps, "
                 "%ld restarts, %ld evaluations (%s); wrote %s\n",
                 tool, setup.options.duration, setup.units.time.c_str(), res.wallSeconds,
                 setup.options.duration / std::max(res.wallSeconds, 1e-9), res.steps, res.restarts,
                 res.rhsEvaluations, solve::toString(setup.options.integrator), out.c_str());
  return {res, 0};
}

} // namespace flexdyn::cli
