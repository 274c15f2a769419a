#pragma once
// A results file (HDF5, docs/schema.md "Results"): datasets and attributes at slash paths,
// either built in memory and written in one piece (save), or streamed to a file on disk with
// datasets that grow row by row (chunked, extendible: a long run's memory stays flat), valid
// after every flush(). Either way the caller writes to a temporary name and renames it
// (tools/flexdyn/AtomicOutput.hpp). Shared by `flexdyn transient` and the coupled solver. HDF5
// failures throw synth::DatabaseError with HDF5's error stack.

#include "fem/Model.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// Writing the results file failed (I/O).
class ResultsFileError : public std::runtime_error {
public:
  explicit ResultsFileError(const std::string& what) : std::runtime_error(what) {}
};

/// Unit strings derived from the deck's declared units ("" when not declared).
struct ResultUnits {
  explicit ResultUnits(const fem::Units& u) : units(u) {}
  fem::Units units;
  bool declared() const { return !units.length.empty() || !units.time.empty(); }
  std::string time() const { return units.time; }
  /// Grid motion of order d/dt^k (0 displacement, 1 velocity, 2 acceleration): components
  /// 1-3 length/time^k, 4-6 rad/time^k.
  std::string motion(int k) const;
  /// Force (components 1-3) and moment (4-6) units.
  std::string forceAndMoment() const;
  std::string energy() const;
};

class ResultsWriter {
public:
  /// In memory; `label` names the file in messages (the final path).
  explicit ResultsWriter(const std::string& label);
  /// Streaming into `file` on disk: created (or truncated), or with `append` the existing file
  /// opened for writing; `label` names it in messages.
  ResultsWriter(const std::string& label, const std::filesystem::path& file, bool append = false);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// Row-major dataset at `path` (e.g. "/grids/displacement"); parent groups are created.
  void dataset(const std::string& path, const std::vector<double>& data,
               const std::vector<std::uint64_t>& dims, const std::string& units = "");
  void dataset(const std::string& path, const std::vector<std::int64_t>& data,
               const std::vector<std::uint64_t>& dims, const std::string& units = "");
  /// A one-dimensional dataset of variable-length UTF-8 strings.
  void dataset(const std::string& path, const std::vector<std::string>& data);
  /// A float64 dataset of `columns` columns (0: one-dimensional) and no rows yet, extended by
  /// appendRows, in chunks of `chunkRows` rows. Returns its handle for appendRows.
  std::size_t growingDataset(const std::string& path, std::size_t columns, std::size_t chunkRows,
                             const std::string& units = "");
  /// The same with rows of any shape: `rowShape` {n, 6} makes an [nt, n, 6] dataset (at most
  /// two dimensions after the rows).
  std::size_t growingDataset(const std::string& path, const std::vector<std::uint64_t>& rowShape,
                             std::size_t chunkRows, const std::string& units = "");
  /// An existing growing dataset (append mode), cut to its first `rows` rows; its handle.
  std::size_t reopenGrowing(const std::string& path, std::size_t rows);
  /// Appends `n` rows (row-major, n x columns values, or n x the row shape's) to a growing
  /// dataset.
  void appendRows(std::size_t dataset, const double* rows, std::size_t n);
  /// Rows in a growing dataset.
  std::size_t rowCount(std::size_t dataset) const;

  /// A float64 dataset overwritten in place when it exists with these dims (no space is left
  /// behind), else created (replacing one of other dims).
  void overwrite(const std::string& path, const std::vector<double>& data,
                 const std::vector<std::uint64_t>& dims);
  /// Removes the dataset or group at `path`, if there is one.
  void remove(const std::string& path);
  /// Removes the attribute `name` of the root group, if it has one.
  void removeRootAttribute(const std::string& name);

  /// Scalar attribute on the group or dataset at `path` ("/" for the root); replaces one of the
  /// same name.
  void attribute(const std::string& path, const std::string& name, const std::string& value);
  void attribute(const std::string& path, const std::string& name, double value);
  void attribute(const std::string& path, const std::string& name, std::int64_t value);

  /// In memory: writes the complete file to `file` (use a temporary and rename for atomicity).
  void save(const std::filesystem::path& file);
  /// On disk: writes everything out, so that the file is valid as it stands.
  void flush();
  /// On disk: flushes and closes the file (the writer is then done).
  void close();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace flexdyn::solve
