// flexdyn run SCENARIO.toml [--out DIR]: the one-command job. The scenario's deck components
// built into its cache (modes and selection), the simulation, the plots (one multi-panel figure
// per interface and cut) and the HTML report, all into one folder, by the code of flexdyn
// simulate, plot and report in this process.
#include "Gnuplot.hpp"
#include "Options.hpp"
#include "ReportListing.hpp"
#include "SimulationRun.hpp"

#include "solve/Scenario.hpp"

#include <cmath>
#include <iostream>

namespace flexdyn::cli {

int runPlot(const std::vector<std::string>& args);
int runReport(const std::vector<std::string>& args);

namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "flexdyn run SCENARIO.toml [--out DIR] [--csv DIR] [--listing FILE] "
    "[--checkpoint-interval T] [--listing-times T1,T2,..] [--format png|svg|both] [-q]\n\n"
    "The whole job of one scenario: the modes and selection of the components it names by deck\n"
    "(into <stem>.cache.h5 beside it, rebuilt only when something changed), the simulation, the\n"
    "plots and the report, into DIR (default: <stem>.run/ beside the scenario):\n"
    "  DIR/<stem>.h5      the results (flexdyn simulate's)\n"
    "  DIR/listing.txt    the summary listing (when [simulation] summary_interval is set)\n"
    "  DIR/plots/         every history, loads as one six-panel figure per interface and cut\n"
    "                     (flexdyn plot --what all --layout panels; replaced on a new run)\n"
    "  DIR/<stem>.html    the loads report (flexdyn report)\n"
    "A bad scenario writes nothing. Ctrl-C or SIGTERM stops the solve at its next output: the\n"
    "results up to then, their plots and the report (marked interrupted) are still written, and\n"
    "flexdyn simulate --resume DIR/<stem>.h5 --listing DIR/listing.txt continues them (then\n"
    "flexdyn report DIR/<stem>.h5 writes their page again).";

/// Removes the run's folder again if this run created it and did not get as far as results.
struct FolderGuard {
  fs::path dir;
  bool armed = false;
  ~FolderGuard() {
    std::error_code ec;
    if (armed) fs::remove_all(dir, ec);
  }
};

} // namespace

int runRun(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("scenario", po::value<std::string>()->required(), "scenario file (TOML)")(
      "out", po::value<std::string>(), "the run's folder (default: <stem>.run/ beside SCENARIO)")(
      "csv", po::value<std::string>(), "also write every series as CSV into this folder")(
      "listing", po::value<std::string>(), "the summary listing's file (default: DIR/listing.txt)")(
      "checkpoint-interval", po::value<double>()->default_value(0.0),
      "keep a checkpoint every this much simulated time, for flexdyn simulate --resume")(
      "listing-times", po::value<std::string>(),
      "the report's listing at the outputs nearest these times (flexdyn report)")(
      "format", po::value<std::string>()->default_value("png"),
      "plots: png | svg | both")("quiet,q", po::bool_switch(), "no progress on stderr");
  po::positional_options_description pos;
  pos.add("scenario", 1);
  po::variables_map vm;
  if (!parseOptions(kUsage, desc, pos, args, vm)) return 0;
  const bool quiet = vm["quiet"].as<bool>();
  const double every = vm["checkpoint-interval"].as<double>();
  if (!(every >= 0) || !std::isfinite(every))
    throw UsageError{"--checkpoint-interval must be a time >= 0"};
  const std::string format = vm["format"].as<std::string>();
  if (format != "png" && format != "svg" && format != "both")
    throw UsageError{"--format must be png, svg or both, not '" + format + "'"};
  if (vm.count("listing-times")) parseListingTimes(vm["listing-times"].as<std::string>());
  findGnuplot(); // the plots and the report need it: said before anything is built

  const fs::path file = vm["scenario"].as<std::string>();
  const std::string stem = file.stem().string();
  const fs::path dir = vm.count("out") ? fs::path(vm["out"].as<std::string>())
                                       : file.parent_path() / (stem + ".run");
  auto stage = [&](const std::string& what) {
    if (!quiet) std::cerr << "flexdyn run: " << what << '\n';
  };
  stage("scenario " + file.string() + ": setting up (deck components into " +
        (file.parent_path() / (stem + ".cache.h5")).string() + " when it names any)");
  const solve::Scenario scenario = solve::readScenario(file);
  solve::SimulationSetup setup = setUpSimulation(scenario, "run");

  // The folder is made only once the scenario is set up, and removed if this run made it and
  // fails before its results are written.
  std::error_code ec;
  FolderGuard guard{dir, fs::create_directories(dir, ec)};
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the folder: " + ec.message());
  SimulationRequest request;
  request.results = dir / (stem + ".h5");
  request.listing =
      vm.count("listing") ? fs::path(vm["listing"].as<std::string>()) : dir / "listing.txt";
  if (vm.count("csv")) request.csv = vm["csv"].as<std::string>();
  request.checkpointInterval = every;
  request.command = "flexdyn run";
  for (const std::string& a : args) request.command += " " + a;
  request.name = "run";
  request.quiet = quiet;
  stage("simulating into " + request.results.string());
  const SimulationOutcome run = runSimulation(scenario, setup, request);
  guard.armed = false;

  // The plots and the report of whatever the results hold (a banner on an interrupted or failed
  // run's page); a failed run's own error comes first.
  const fs::path plots = dir / "plots", report = dir / (stem + ".html");
  const bool failed = run.result.status != solve::SimulationStatus::Success &&
                      run.result.status != solve::SimulationStatus::Interrupted;
  try {
    fs::remove_all(plots);
    stage("plotting into " + plots.string());
    runPlot({request.results.string(), "--what", "all", "--layout", "panels", "--format", format,
             "--out", plots.string()});
    stage("writing the report " + report.string());
    std::vector<std::string> reportArgs{request.results.string(), "--out", report.string()};
    if (vm.count("listing-times"))
      reportArgs.insert(reportArgs.end(),
                        {"--listing-times", vm["listing-times"].as<std::string>()});
    runReport(reportArgs);
  } catch (const std::exception& e) {
    if (!failed) throw;
    std::cerr << "flexdyn run: the failed run's plots or report: " << e.what() << '\n';
  }
  std::cout << "results  " << request.results.string() << '\n';
  if (setup.summaryInterval > 0) std::cout << "listing  " << request.listing->string() << '\n';
  if (request.csv) std::cout << "csv      " << request.csv->string() << '\n';
  std::cout << "plots    " << plots.string() << '\n' << "report   " << report.string() << '\n';
  if (run.result.status == solve::SimulationStatus::Interrupted) return run.interruptExit;
  if (failed)
    throw std::runtime_error(scenario.file.string() + ": " + run.result.message +
                             "; the results up to then, their plots and report are in " +
                             dir.string() + " (status = failed)");
  return 0;
}

} // namespace flexdyn::cli
