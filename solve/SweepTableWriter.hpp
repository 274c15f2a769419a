#pragma once
// Builds and writes the table of a sweep (docs/schema.md "Sweep table"): one row per case with its
// inputs, status, the peaks of the tabulated results datasets and the attitude error, and the
// envelope over the ok cases; as CSV (sweep.csv, envelope.csv: %.17g, so that equal tables are
// equal bytes) and HDF5 (sweep.h5).

#include "solve/SweepCases.hpp"
#include "solve/SweepDefinition.hpp"

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::solve {

enum class CaseStatus { Ok, Failed, Interrupted, NotRun };
/// "ok", "failed", "interrupted", "not_run".
const char* toString(CaseStatus s);
std::optional<CaseStatus> caseStatusFromString(std::string_view s);

/// One column's peak in a case's results: `flexdyn peaks`' numbers.
struct CasePeak {
  std::string path, column, units;
  double peak = 0, value = 0, time = 0; // max |value|, its signed value, when it first occurs
};

struct CaseRow {
  std::size_t index = 0; // 1-based
  CaseStatus status = CaseStatus::NotRun;
  std::string message;
  std::vector<CasePeak> peaks; // ok cases: every column of every tabulated dataset
  double attitudeError = std::numeric_limits<double>::quiet_NaN();
  double attitudeTime = std::numeric_limits<double>::quiet_NaN();
  std::string attitudeSource; // "control" or "attitude"
};

/// Rows as bytes and back (the gather of an MPI sweep): exact, for one build on one machine
/// type. decodeRows throws std::invalid_argument for bytes that are not encodeRows'.
std::string encodeRows(const std::vector<CaseRow>& rows);
std::vector<CaseRow> decodeRows(std::string_view bytes);

/// What the HDF5 root records besides the sweep itself.
struct SweepRunInfo {
  std::string toolVersion, command;
};

class SweepTableWriter {
public:
  /// `rows` in any order, one per case (a missing case is not_run).
  SweepTableWriter(const SweepDefinition& d, const std::vector<SweepCase>& cases,
                   std::vector<CaseRow> rows);

  const std::vector<CaseRow>& rows() const { return rows_; }
  std::size_t count(CaseStatus s) const;

  std::string csv() const;
  std::string envelopeCsv() const;
  /// Writes the HDF5 table to `file` (the caller renames a temporary).
  void writeHdf5(const std::filesystem::path& file, const SweepRunInfo& info) const;

private:
  /// A tabulated dataset: its path and columns (as in the results), in table order.
  struct Dataset {
    std::string path, units;
    std::vector<std::string> columns;
  };
  /// Over the ok cases: per dataset column, the row (index into rows()) of the largest peak;
  /// rows().size() when no case is ok. The first such row on a tie.
  std::vector<std::vector<std::size_t>> envelope() const;
  std::size_t attitudeEnvelope() const;
  /// Case `row`'s peak of dataset d's column k, if the case has it.
  const CasePeak* peak(std::size_t row, std::size_t d, std::size_t k) const;

  const SweepDefinition& d_;
  const std::vector<SweepCase>& cases_;
  std::vector<CaseRow> rows_;
  std::vector<Dataset> datasets_;
  std::vector<std::vector<std::vector<const CasePeak*>>> byColumn_; // [row][dataset][column]
};

} // namespace flexdyn::solve
