#pragma once
// Checked reading of one table of a scenario file: typed getters that report file:line:column
// and the key path on every error, and an unknown-key check. Each scenario section (the
// structural ones here, the solver's later) reads its table through one of these.

#include "solve/Scenario.hpp"

#include <Eigen/Dense>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

namespace flexdyn::solve::detail {

SourcePosition positionOf(const toml::source_region& region, const std::string& file);

/// "appendage[2]" + "name" -> "appendage[2].name" ("" + "units" -> "units").
std::string joinKey(std::string_view path, std::string_view key);

/// Typed conversions of a node; `key` is the full key path used in messages.
double asNumber(const toml::node& n, const std::string& key, const std::string& file);
std::int64_t asInteger(const toml::node& n, const std::string& key, const std::string& file);
std::string asString(const toml::node& n, const std::string& key, const std::string& file);
Eigen::Vector3d asVector3(const toml::node& n, const std::string& key, const std::string& file);
Eigen::Matrix3d asMatrix3(const toml::node& n, const std::string& key, const std::string& file);

class TableReader {
public:
  TableReader(const toml::table& table, std::string path, std::string file);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  std::string key(std::string_view k) const { return joinKey(path_, k); }
  /// The table's own position (its header, or its first key).
  SourcePosition at() const;
  /// The value's position, or the table's when the key is absent.
  SourcePosition at(std::string_view k) const;

  bool has(std::string_view k) const { return table_.contains(k); }
  /// The node under `k` (nullptr if absent); marks the key as known.
  const toml::node* find(std::string_view k);
  /// Throws ScenarioError at the key's value (or at the table when it is absent).
  [[noreturn]] void fail(std::string_view k, const std::string& message) const;

  std::string string(std::string_view k);
  std::optional<std::string> optionalString(std::string_view k);
  double number(std::string_view k);
  std::optional<double> optionalNumber(std::string_view k);
  std::optional<std::int64_t> optionalInteger(std::string_view k);
  std::optional<bool> optionalBoolean(std::string_view k);
  std::optional<Eigen::Vector3d> optionalVector3(std::string_view k);
  std::optional<Eigen::Matrix3d> optionalMatrix3(std::string_view k);
  /// A sub-table (inline or not); ScenarioError if `k` holds another type.
  std::optional<TableReader> optionalTable(std::string_view k);

  /// ScenarioError at the first key that no getter asked for.
  void finish() const;

private:
  const toml::table& table_;
  std::string path_, file_;
  std::set<std::string, std::less<>> known_;
};

/// A list of numbers (or one number when `scalarOk`); empty when `k` is absent.
std::vector<double> numbers(TableReader& t, std::string_view k, bool scalarOk = false);
/// An optional number that must be > 0 (or >= 0 with `zeroOk`); `fallback` when absent.
double positive(TableReader& t, std::string_view k, double fallback, bool zeroOk = false);
/// A unit quaternion [w, x, y, z] (|q| = 1 to 1e-6; normalised), if `k` is present.
std::optional<Eigen::Vector4d> optionalUnitQuaternion(TableReader& t, std::string_view k);
/// The [[k]] tables of `t`, named "<t>.k[i]"; none when `k` is absent.
std::vector<TableReader> tables(TableReader& t, std::string_view k);

} // namespace flexdyn::solve::detail
