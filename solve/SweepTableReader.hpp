#pragma once
// Read-only access to a sweep table (`flexdyn sweep`'s sweep.h5, docs/schema.md "Sweep table"):
// its cases, inputs, the peaks of each tabulated results dataset and their envelope, for
// flexdyn report. Errors are ResultsReadError with one line, "FILE: OBJECT: what".

#include "solve/ResultsReader.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// One varied parameter: the value each case gave it.
struct SweepInput {
  std::string name, key, kind, units;
  std::vector<double> values; // [cases]
};

/// The peaks of one tabulated dataset P over the cases, and their envelope over the ok ones.
struct SweepPeaks {
  std::string path; // P, e.g. "/loads/array_1/modal_acceleration/force"
  std::vector<std::string> columns;
  std::string units;
  std::vector<double> peak, signedValue, time;                    // [cases, columns], row-major
  std::vector<double> envelopePeak, envelopeSigned, envelopeTime; // [columns]
  std::vector<std::int64_t> envelopeCase;                         // [columns], 1-based, 0: none
};

struct SweepTable {
  std::filesystem::path file;
  std::map<std::string, std::string> attributes; // the root's string attributes
  std::map<std::string, std::int64_t> counts;    // cases, ok, failed, interrupted, not_run
  std::vector<std::int64_t> index;               // [cases], 1-based
  std::vector<std::string> status, message;      // [cases]
  std::vector<SweepInput> inputs;                // in the sweep file's order
  std::vector<SweepPeaks> peaks;                 // in /peaks' `datasets` order
  std::vector<double> attitudeErrorPeak, attitudeErrorTime; // [cases]
  std::string attitudeErrorSource;
  double envelopeAttitudeError = 0, envelopeAttitudeErrorTime = 0;
  std::int64_t envelopeAttitudeErrorCase = 0;

  std::string attribute(const std::string& name) const;
};

/// Whether `file` is an HDF5 file whose root `kind` is "sweep" (false for anything else,
/// including a missing or unreadable file).
bool isSweepTable(const std::filesystem::path& file);

/// Reads the whole table; ResultsReadError for a missing dataset or a shape that does not
/// match the number of cases.
SweepTable readSweepTable(const std::filesystem::path& file);

} // namespace flexdyn::solve
