#pragma once
// The results file of `flexdyn simulate` (DESIGN.md "Results", docs/schema.md): /time,
// /states/..., /accelerations/..., /loads/<J>/modal_acceleration/{force,moment} [nt, 3] and
// /loads/<J>/modal_displacement/... in station axes at the interface, section and internal
// loads, the invariants (energy, momenta), and attributes with the scenario text, databases,
// tool version and units. Every dataset has `units` and `columns` attributes. Streamed to disk
// as the run goes (SimulationResultsFile: extendible datasets, memory flat), the root's `status`
// "running" until it ends "complete", "interrupted" or "failed"; the caller writes a temporary
// and renames it into place.

#include "solve/Scenario.hpp"
#include "solve/Simulation.hpp"
#include "solve/SimulationSetup.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// One named time series table: columns of values at each output time.
struct SeriesTable {
  std::string path; // e.g. "/loads/right/modal_acceleration/force"
  std::vector<std::string> columns;
  std::string units;
  Eigen::MatrixXd values; // nt x columns
};

/// One series as a function of one output: its row at (y, snapshot). The row functions refer
/// to the set-up, which must outlive them, and are evaluated in order for each output.
struct SeriesDefinition {
  std::string path;
  std::vector<std::string> columns;
  std::string units;
  std::function<void(const Eigen::VectorXd& y, const Snapshot& s, double* row)> row;
};

/// The series of a set-up's runs, in the order of the results file.
std::vector<SeriesDefinition> simulationSeriesDefinitions(const SimulationSetup& setup);

/// Every series of a run held in memory (tests, CSV); std::invalid_argument if a value is not
/// finite.
std::vector<SeriesTable> simulationSeries(const SimulationSetup& setup, const SimulationResult& r);

struct SimulateRunInfo {
  std::string toolVersion, command;
};

/// The results file of one run, written as it runs: the attributes and the series' datasets at
/// creation (root `status` "running"), a row of every series at each output (buffered, and
/// written every kFlushRows outputs), and at finish the statistics, the events and the status.
/// The set-up and the scenario must outlive it. synth::DatabaseError on HDF5 failure.
class SimulationResultsFile {
public:
  static constexpr std::size_t kFlushRows = 256;
  SimulationResultsFile(const std::filesystem::path& file, const Scenario& scenario,
                        const SimulationSetup& setup, const SimulateRunInfo& info);
  /// Continues the results file `file` (a copy of an interrupted run's) from checkpoint `from`:
  /// its series cut to the outputs up to the checkpoint, `status` "running" again.
  SimulationResultsFile(const std::filesystem::path& file, const SimulationSetup& setup,
                        const Checkpoint& from);
  ~SimulationResultsFile();
  SimulationResultsFile(const SimulationResultsFile&) = delete;
  SimulationResultsFile& operator=(const SimulationResultsFile&) = delete;

  /// Keeps the output at t; "" or why it cannot (a non-finite value: its series, column and
  /// time), and then nothing of this output is kept.
  std::string append(double t, const Eigen::VectorXd& y, const Snapshot& s);
  /// Outputs kept.
  std::size_t rows() const;
  /// Writes the rows so far and `c` into /checkpoint (replacing the last one), so that the file
  /// on disk can be resumed from there.
  void checkpoint(const Checkpoint& c);
  /// Writes the buffered rows, the run's statistics and events, `status` ("complete",
  /// "interrupted" or "failed", with `status_message` and `failure_time`), and closes the file.
  void finish(const SimulationResult& r);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The last checkpoint in a results file; ResultsReadError if it has none.
Checkpoint readCheckpoint(const std::filesystem::path& file);

/// The complete file of a run held in memory (any status).
void writeSimulationResults(const std::filesystem::path& file, const Scenario& scenario,
                            const SimulationSetup& setup, const SimulationResult& r,
                            const SimulateRunInfo& info);

/// One CSV per series in `dir` (created): "<path with / -> _>.csv", a time column first.
void writeSimulationCsv(const std::filesystem::path& dir, const std::vector<double>& time,
                        const std::vector<SeriesTable>& series);

} // namespace flexdyn::solve
