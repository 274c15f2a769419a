#pragma once
// The direct-transient results layout (docs/schema.md, "Direct transient results"): /time,
// /grids, /elements, /spc_forces, /energy and root attributes, written through ResultsWriter.
// Streamed as the run goes (TransientResultsFile, a TransientSink: chunked datasets extended
// every few hundred outputs, memory flat), the root's `status` "running" until the run ends
// "complete", "interrupted" or "failed"; /checkpoint holds the state to resume from. The caller
// writes a temporary and renames it into place.

#include "fem/Model.hpp"
#include "solve/DirectTransient.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace flexdyn::solve {

struct TransientRunInfo {
  std::string toolVersion;    ///< e.g. "flexdyn 0.1.0"
  std::string loads;          ///< the loads as given, e.g. "21,2,step:1; 11,2,triangle:10:1"
  std::string command;        ///< the command line, for the record (may be empty)
  std::string arguments = {}; ///< the run's deck and options, one a line, to resume with
  std::string resumeKey = {}; ///< what a resume must match, "--name=value" lines
};

/// The results file of one run as it runs (TransientOptions::sink): the root attributes at
/// creation (`status` "running"), the datasets at start, each output buffered and written every
/// flushRows() outputs, checkpoints into /checkpoint, and at finish the status.
/// synth::DatabaseError on HDF5 failure.
class TransientResultsFile : public TransientSink {
public:
  static constexpr std::size_t kFlushRows = 256;
  /// Buffered rows are capped at this many bytes (large models flush more often).
  static constexpr std::size_t kBufferBytes = std::size_t{32} << 20;

  /// A new file for a run of `model` with `options`.
  TransientResultsFile(const std::filesystem::path& file, const fem::Model& model,
                       const TransientOptions& options, const TransientRunInfo& info);
  /// Continues `file` (a copy of an interrupted run's) from its checkpoint `from`: its datasets
  /// cut to the outputs up to it, `status` "running" again, `resumed_at` the checkpoint's time.
  TransientResultsFile(const std::filesystem::path& file, const TransientState& from);
  ~TransientResultsFile() override;
  TransientResultsFile(const TransientResultsFile&) = delete;
  TransientResultsFile& operator=(const TransientResultsFile&) = delete;

  void start(const TransientResult& run) override;
  void output(const TransientOutput& out) override;
  /// Writes the rows so far and `state` into /checkpoint (replacing the last one).
  void checkpoint(const TransientState& state) override;
  /// Outputs buffered before each write (at most kFlushRows); known after start.
  std::size_t flushRows() const;
  /// Writes the buffered rows, `steps`, `status` ("complete", "interrupted" or "failed", with
  /// `status_message` and `failure_time`) and closes the file. A complete run drops /checkpoint.
  void finish(const TransientResult& r);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The checkpoint of a transient results file; ResultsReadError if it is not a transient
/// results file, is complete or has none.
TransientState readTransientCheckpoint(const std::filesystem::path& file);

/// Writes `result` of a successful run held in memory to `file` (complete file; rename it for
/// atomicity). Throws std::invalid_argument for a failed result (never write partial or
/// non-finite data), synth::DatabaseError / ResultsFileError on HDF5 or I/O failure.
void writeTransientResults(const std::filesystem::path& file, const fem::Model& model,
                           const TransientOptions& options, const TransientResult& result,
                           const TransientRunInfo& info);

} // namespace flexdyn::solve
