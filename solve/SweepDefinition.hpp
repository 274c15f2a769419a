#pragma once
// A sweep file (TOML, docs/sweep.md): a base scenario (a `flexdyn simulate` scenario,
// docs/scenario.md) and the parameters that vary over its keys.
//
//   scenario = "fig38_pulse_magnitude.toml"     # the base, relative to this file
//   peaks = ["/control/cmg"]                    # more results paths to tabulate (optional)
//   [fixed]                                     # the same override in every case (optional)
//   "simulation.duration" = 100.0
//   [[parameter]]
//   key = "force[1].history"                    # a key path of the base scenario, 1-based
//   format = "triangle:1.0:{}"                  # a string key: {} takes the value
//   values = [0.1, 0.2, 0.4]                    # or from/to/count, or a distribution
//   also = [{ key = "simulation.duration", offset = 30.0 }]
//   [monte_carlo]                               # with a distribution: draws and seed
//
// Everything is checked when read, against the base scenario's text, so that a bad sweep fails
// before any case runs: unknown keys, a key path that is not in the base, a value of the wrong
// type for its key (an integer key given 2.5), edits that overlap. Each error is a ScenarioError
// naming the sweep file, line, column and key ("s.toml:7:7: parameter[1].key: ...").

#include "solve/Scenario.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::solve {

/// One value of the base scenario that a sweep edits: where its text is and what it holds.
/// A string that names a file (`database`, `deck`, `la`..`le`) or a force history (whose csv:
/// terms name files) has a role: written into a case, it is made absolute against the base
/// scenario's folder, so that it names the same file from the case's folder.
struct BaseValue {
  enum class Kind { Integer, Float, String };
  enum class Role { None, Path, History };
  Kind kind = Kind::Float;
  Role role = Role::None;
  std::size_t begin = 0, end = 0; // byte range of the value's text in the base scenario
  double number = 0;              // Integer, Float
  std::string string;             // String
};

/// A key a parameter sets from its value v: scale·v + offset; with `ratio`, every number of
/// the base value times v / (the base value of the parameter's own key); written into `format`
/// (its "{}" replaced by the number) for a string key.
struct ParameterTarget {
  std::string key;      // "force[1].history"
  std::string sweepKey; // where the sweep file gives it: "parameter[1].also[2].key"
  SourcePosition at;
  double scale = 1, offset = 0;
  bool ratio = false;
  std::string format; // string keys only
  /// The value at the key; with `ratio` on an array, its numbers (nested arrays flattened).
  std::vector<BaseValue> base;
};

enum class ParameterKind { Values, Grid, Uniform, Normal };
const char* toString(ParameterKind k);

struct SweepParameter {
  std::string name; // the table's column: `name`, else the key
  std::string unit; // `unit`, else from the key and the base's [units] (may be "")
  ParameterKind kind = ParameterKind::Values;
  std::vector<double> values;           // Values, Grid
  double low = 0, high = 0;             // Uniform
  double mean = 0, sd = 0;              // Normal
  std::string zip;                      // the parameter whose values it follows, or ""
  std::vector<ParameterTarget> targets; // its key, then `also`
  std::string section;                  // "parameter[2]"
  SourcePosition at, zipAt;
  bool drawn() const { return kind == ParameterKind::Uniform || kind == ParameterKind::Normal; }
};

/// [fixed]: a base value replaced by the same TOML value in every case.
struct FixedValue {
  std::string key;
  SourcePosition at;
  BaseValue base;
  std::string text; // the new value as TOML (a string's path made absolute by its role)
};

struct SweepDefinition {
  std::filesystem::path file;     // the sweep file, absolute
  std::string text;               // as read
  std::filesystem::path scenario; // the base scenario, absolute
  std::string scenarioText;
  /// Every string of the base with a path role, for the cases (made absolute).
  std::vector<BaseValue> paths;
  synth::Units units;                  // the base's [units]
  std::vector<std::string> appendages; // the base's appendage names, in order
  std::vector<SweepParameter> parameters;
  std::vector<FixedValue> fixed;
  std::vector<std::string> peaks; // `peaks`: results paths, each from "/"
  std::int64_t draws = 0;         // [monte_carlo] cases (0 without draws)
  std::uint64_t seed = 0;         // [monte_carlo] seed
  SourcePosition monteCarloAt;
};

/// Reads the sweep file and its base scenario (parseScenario checks the base: its syntax,
/// types and keys; no database is opened). Throws ScenarioError.
SweepDefinition readSweep(const std::filesystem::path& file);
/// The same from text; `file` names it and anchors the base scenario's path.
SweepDefinition parseSweep(std::string_view text, const std::filesystem::path& file);

} // namespace flexdyn::solve
