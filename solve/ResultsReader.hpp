#pragma once
// Read-only access to a results file (HDF5 with a /time dataset: `flexdyn simulate` and
// `flexdyn transient` outputs, docs/schema.md "Results"): the dataset tree, float datasets of
// any rank, their `units` and `columns` attributes and the root `units_*` attributes.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// The file cannot be opened as HDF5, has no /time, or a requested dataset is missing or not
/// a floating-point array. The message is one line: "FILE: OBJECT: what".
class ResultsReadError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// One dataset as read: row-major values, dims, and the attributes that label it.
struct ResultsSeries {
  std::string path;
  std::vector<std::uint64_t> dims;
  std::vector<double> values;
  std::string units;                // the dataset's `units` attribute ("" when absent)
  std::vector<std::string> columns; // the `columns` attribute split on blanks (may be empty)
};

class ResultsReader {
public:
  /// Opens `file` read-only and reads /time (a 1-D float dataset of at least one sample).
  /// ResultsReadError for a file whose run did not finish (root `status` "running": killed).
  explicit ResultsReader(const std::filesystem::path& file);
  ~ResultsReader();
  ResultsReader(const ResultsReader&) = delete;
  ResultsReader& operator=(const ResultsReader&) = delete;

  const std::filesystem::path& file() const { return file_; }
  const std::vector<double>& time() const { return time_; }
  /// Units of /time: its `units` attribute, else the root `units_time`; "" if neither.
  const std::string& timeUnits() const { return timeUnits_; }

  /// The root's `status`: "complete", "interrupted" or "failed" (the results end early);
  /// "complete" for a file without one (written before runs were streamed).
  const std::string& status() const { return status_; }
  /// For a file whose results end early: "FILE: status interrupted: ... (results end at t = T)";
  /// "" when complete.
  std::string incompleteWarning() const;

  /// Whether `path` (absolute, e.g. "/loads/array1/modal_acceleration/force") names a dataset.
  bool hasDataset(const std::string& path) const;
  /// Absolute paths of every dataset at or below the group `group`, sorted; empty if the group
  /// does not exist.
  std::vector<std::string> datasets(const std::string& group = "/") const;
  /// Names of the sub-groups of `group`, sorted; empty if it does not exist.
  std::vector<std::string> groups(const std::string& group) const;
  /// A string attribute of the root group (e.g. "units_force"), if present.
  std::optional<std::string> rootAttribute(const std::string& name) const;

  /// Reads a floating-point dataset; ResultsReadError if missing or of another type.
  ResultsSeries read(const std::string& path) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path file_;
  std::vector<double> time_;
  std::string timeUnits_;
  std::string status_ = "complete";
};

} // namespace flexdyn::solve
