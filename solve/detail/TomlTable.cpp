#include "solve/detail/TomlTable.hpp"

#include <cmath>

namespace flexdyn::solve::detail {

namespace {

const char* typeName(const toml::node& n) {
  switch (n.type()) {
  case toml::node_type::table:
    return "a table";
  case toml::node_type::array:
    return "an array";
  case toml::node_type::string:
    return "a string";
  case toml::node_type::integer:
    return "an integer";
  case toml::node_type::floating_point:
    return "a number";
  case toml::node_type::boolean:
    return "a boolean";
  case toml::node_type::date:
  case toml::node_type::time:
  case toml::node_type::date_time:
    return "a date/time";
  default:
    return "nothing";
  }
}

[[noreturn]] void failNode(const toml::node& n, const std::string& key, const std::string& file,
                           const std::string& message) {
  throw ScenarioError(positionOf(n.source(), file), key, message);
}

} // namespace

SourcePosition positionOf(const toml::source_region& region, const std::string& file) {
  return {file, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

std::string joinKey(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return std::string(path) + "." + std::string(key);
}

double asNumber(const toml::node& n, const std::string& key, const std::string& file) {
  double v = 0;
  if (const auto* i = n.as_integer())
    v = static_cast<double>(i->get());
  else if (const auto* f = n.as_floating_point())
    v = f->get();
  else
    failNode(n, key, file, std::string("expected a number, found ") + typeName(n));
  if (!std::isfinite(v)) failNode(n, key, file, "expected a finite number");
  return v;
}

std::int64_t asInteger(const toml::node& n, const std::string& key, const std::string& file) {
  if (const auto* i = n.as_integer()) return i->get();
  failNode(n, key, file, std::string("expected an integer, found ") + typeName(n));
}

std::string asString(const toml::node& n, const std::string& key, const std::string& file) {
  if (const auto* s = n.as_string()) return s->get();
  failNode(n, key, file, std::string("expected a string, found ") + typeName(n));
}

Eigen::Vector3d asVector3(const toml::node& n, const std::string& key, const std::string& file) {
  const auto* a = n.as_array();
  if (!a || a->size() != 3)
    failNode(n, key, file,
             std::string("expected an array of 3 numbers, found ") +
                 (a ? "an array of " + std::to_string(a->size()) : std::string(typeName(n))));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = asNumber(*a->get(static_cast<std::size_t>(i)), key + "[" + std::to_string(i + 1) + "]",
                    file);
  return v;
}

Eigen::Matrix3d asMatrix3(const toml::node& n, const std::string& key, const std::string& file) {
  const auto* a = n.as_array();
  if (!a || a->size() != 3)
    failNode(n, key, file, "expected 3 rows of 3 numbers ([[a, b, c], [d, e, f], [g, h, i]])");
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    m.row(i) = asVector3(*a->get(static_cast<std::size_t>(i)),
                         key + "[" + std::to_string(i + 1) + "]", file)
                   .transpose();
  return m;
}

TableReader::TableReader(const toml::table& table, std::string path, std::string file)
    : table_(table), path_(std::move(path)), file_(std::move(file)) {}

SourcePosition TableReader::at() const {
  SourcePosition p = positionOf(table_.source(), file_);
  if (p.line == 0 && !table_.empty()) p = positionOf(table_.cbegin()->first.source(), file_);
  return p;
}

SourcePosition TableReader::at(std::string_view k) const {
  if (const toml::node* n = table_.get(k)) return positionOf(n->source(), file_);
  return at();
}

const toml::node* TableReader::find(std::string_view k) {
  known_.emplace(k);
  return table_.get(k);
}

void TableReader::fail(std::string_view k, const std::string& message) const {
  throw ScenarioError(at(k), key(k), message);
}

std::string TableReader::string(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) fail(k, "missing (a string is required)");
  return asString(*n, key(k), file_);
}

std::optional<std::string> TableReader::optionalString(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  return asString(*n, key(k), file_);
}

double TableReader::number(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) fail(k, "missing (a number is required)");
  return asNumber(*n, key(k), file_);
}

std::optional<double> TableReader::optionalNumber(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  return asNumber(*n, key(k), file_);
}

std::optional<std::int64_t> TableReader::optionalInteger(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  return asInteger(*n, key(k), file_);
}

std::optional<bool> TableReader::optionalBoolean(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  if (const auto* b = n->as_boolean()) return b->get();
  failNode(*n, key(k), file_, std::string("expected true or false, found ") + typeName(*n));
}

std::optional<Eigen::Vector3d> TableReader::optionalVector3(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  return asVector3(*n, key(k), file_);
}

std::optional<Eigen::Matrix3d> TableReader::optionalMatrix3(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  return asMatrix3(*n, key(k), file_);
}

std::optional<TableReader> TableReader::optionalTable(std::string_view k) {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  const auto* t = n->as_table();
  if (!t) failNode(*n, key(k), file_, std::string("expected a table, found ") + typeName(*n));
  return TableReader(*t, key(k), file_);
}

void TableReader::finish() const {
  for (auto&& [k, v] : table_) {
    (void)v;
    if (!known_.count(k.str()))
      throw ScenarioError(positionOf(k.source(), file_), key(k.str()), "unknown key");
  }
}

std::vector<double> numbers(TableReader& t, std::string_view k, bool scalarOk) {
  const toml::node* n = t.find(k);
  if (!n) return {};
  if (scalarOk && (n->is_integer() || n->is_floating_point()))
    return {asNumber(*n, t.key(k), t.file())};
  const auto* a = n->as_array();
  if (!a)
    t.fail(k, scalarOk ? "expected a number or a list of numbers" : "expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i)
    out.push_back(asNumber(*a->get(i), t.key(k) + "[" + std::to_string(i + 1) + "]", t.file()));
  return out;
}

double positive(TableReader& t, std::string_view k, double fallback, bool zeroOk) {
  const auto v = t.optionalNumber(k);
  if (!v) return fallback;
  if (!(*v > 0) && !(zeroOk && *v == 0)) t.fail(k, zeroOk ? "must be >= 0" : "must be > 0");
  return *v;
}

std::optional<Eigen::Vector4d> optionalUnitQuaternion(TableReader& t, std::string_view k) {
  if (!t.has(k)) return std::nullopt;
  const std::vector<double> q = numbers(t, k);
  if (q.size() != 4) t.fail(k, "expected a quaternion [w, x, y, z]");
  const Eigen::Vector4d v(q[0], q[1], q[2], q[3]);
  if (std::abs(v.norm() - 1.0) > 1e-6)
    t.fail(k, "not a unit quaternion (|q| = " + std::to_string(v.norm()) + ")");
  return v.normalized();
}

std::vector<TableReader> tables(TableReader& t, std::string_view k) {
  std::vector<TableReader> out;
  const toml::node* n = t.find(k);
  if (!n) return out;
  const auto* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables())
    throw ScenarioError(positionOf(n->source(), t.file()), t.key(k),
                        "expected [[" + t.key(k) + "]] tables");
  for (std::size_t i = 0; i < arr->size(); ++i)
    out.emplace_back(*arr->get(i)->as_table(), t.key(k) + "[" + std::to_string(i + 1) + "]",
                     t.file());
  return out;
}

} // namespace flexdyn::solve::detail
