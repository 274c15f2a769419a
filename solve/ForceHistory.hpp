#pragma once
// Force histories f(t): steps, the report's symmetric triangular docking pulse, half-sines,
// tabulated CSV, and sums of these. Built once (parse or constructors), then evaluated at any t
// without allocation (the integrators call operator() inside their time loops).
//
// Spec grammar (CLI --load, scenario files), whitespace around tokens ignored:
//
//   spec   := term ( '+' term )*
//   term   := kind ':' args [ '@' T0 ]          T0: start time, default 0
//   step:F                 f = F                              for t >= T0
//   triangle:P:D           f = P (1 - |2 (t - T0)/D - 1|)     for T0 <= t <= T0 + D (peak P at
//                                                             T0 + D/2), 0 otherwise
//   half-sine:F:D          f = F sin(pi (t - T0)/D)           for T0 <= t <= T0 + D, 0 otherwise
//   csv:PATH               rows "time,value" (a header line of non-numbers is allowed, '#'
//                          comments and blank lines are skipped), linear interpolation, time
//                          strictly increasing; shifted by T0; holds the first value before the
//                          first time and the last value after the last time
//
// '+' separates terms only where a kind name and ':' follow it, so `step:1e+3` is one term.
// A relative CSV path is resolved against `baseDir` (the CLI passes the working directory).
// Examples: `step:10`, `step:1@0.2`, `triangle:10:1.0`, `half-sine:5:0.5@1`,
// `csv:thrust.csv`, `step:10 + triangle:-5:0.2@1`.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace flexdyn::solve {

/// Bad force-history input: a malformed spec or CSV (the message names file:line for CSV rows).
class ForceHistoryError : public std::invalid_argument {
public:
  explicit ForceHistoryError(const std::string& what) : std::invalid_argument(what) {}
};

/// f = magnitude for t >= start, 0 before.
struct StepForce {
  double magnitude = 0;
  double start = 0;
};

/// Symmetric triangle from 0 at `start` to `peak` at start + duration/2 and back to 0.
struct TrianglePulse {
  double peak = 0;
  double duration = 0;
  double start = 0;
};

/// magnitude * sin(pi (t - start)/duration) on [start, start + duration], 0 elsewhere.
struct HalfSinePulse {
  double magnitude = 0;
  double duration = 0;
  double start = 0;
};

/// Tabulated f(t), linear between points, constant outside the table. Times strictly increase.
struct TabulatedForce {
  std::vector<double> time, value;
  double start = 0;   // shift: f(t) = table(t - start)
  std::string source; // file it came from (for descriptions)
};

using ForceTerm = std::variant<StepForce, TrianglePulse, HalfSinePulse, TabulatedForce>;

/// Value of one term at t.
double evaluate(const ForceTerm& term, double t);

/// A sum of terms; the empty history is f = 0.
class ForceHistory {
public:
  ForceHistory() = default;
  /// Throws ForceHistoryError for non-finite values, durations <= 0, or a bad table.
  explicit ForceHistory(ForceTerm term);

  /// Parses the grammar above. Throws ForceHistoryError naming the offending term.
  static ForceHistory parse(std::string_view spec, const std::filesystem::path& baseDir = {});

  /// Reads a two-column CSV table (see the grammar). Throws ForceHistoryError "file:line: ...".
  static TabulatedForce readCsv(const std::filesystem::path& path);
  /// `spec` with every relative csv: path made absolute against baseDir (the same history read
  /// from another folder); the other terms as they were. Parses nothing else.
  static std::string withAbsolutePaths(std::string_view spec, const std::filesystem::path& baseDir);

  ForceHistory& operator+=(const ForceHistory& other);
  friend ForceHistory operator+(ForceHistory a, const ForceHistory& b) { return a += b; }

  /// Sum of the terms at t; no allocation.
  double operator()(double t) const;
  /// Times at which the value jumps (the steps' start times), sorted, without repeats. Every
  /// other term is continuous.
  std::vector<double> jumps() const;
  /// Times at which the value or the slope is discontinuous, sorted, without repeats: the jumps,
  /// a pulse's start and end (and a triangle's peak), a table's knots where the slope changes.
  /// Between them the history is smooth.
  std::vector<double> breakpoints() const;

  const std::vector<ForceTerm>& terms() const { return terms_; }
  /// The history written back in the spec grammar (CSV tables by path).
  std::string describe() const;

private:
  std::vector<ForceTerm> terms_;
};

} // namespace flexdyn::solve
