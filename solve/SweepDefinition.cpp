#include "solve/SweepDefinition.hpp"

#include "solve/CaseScenario.hpp"
#include "solve/detail/TomlTable.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

namespace flexdyn::solve {

using detail::TableReader;

const char* toString(ParameterKind k) {
  switch (k) {
  case ParameterKind::Values:
    return "values";
  case ParameterKind::Grid:
    return "grid";
  case ParameterKind::Uniform:
    return "uniform";
  case ParameterKind::Normal:
    return "normal";
  }
  return "?";
}

namespace {

/// Byte offsets of the base scenario's text from toml++'s (line, column) positions, whose
/// columns count code points.
class TextOffsets {
public:
  explicit TextOffsets(std::string_view text) : text_(text) {
    lines_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') lines_.push_back(i + 1);
  }
  std::size_t at(const toml::source_position& p) const {
    std::size_t i = lines_.at(p.line - 1);
    for (toml::source_index c = 1; c < p.column && i < text_.size(); ++c) {
      ++i; // past the code point's first byte, then its continuation bytes
      while (i < text_.size() && (static_cast<unsigned char>(text_[i]) & 0xC0) == 0x80) ++i;
    }
    return i;
  }

private:
  std::string_view text_;
  std::vector<std::size_t> lines_;
};

/// One step of a key path: a name, or a 1-based index.
struct KeyStep {
  std::string name;
  std::size_t index = 0; // > 0: an index
};

bool bareKeyChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

/// "force[1].history" -> force, [1], history; nothing for a malformed path.
std::optional<std::vector<KeyStep>> keySteps(std::string_view path) {
  std::vector<KeyStep> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    std::size_t j = i;
    while (j < path.size() && bareKeyChar(path[j])) ++j;
    if (j == i) return std::nullopt;
    steps.push_back({std::string(path.substr(i, j - i)), 0});
    while (j < path.size() && path[j] == '[') {
      const std::size_t close = path.find(']', j);
      if (close == std::string_view::npos || close == j + 1) return std::nullopt;
      std::size_t n = 0;
      for (std::size_t k = j + 1; k < close; ++k) {
        if (!std::isdigit(static_cast<unsigned char>(path[k])) || n > 1000000) return std::nullopt;
        n = 10 * n + static_cast<std::size_t>(path[k] - '0');
      }
      if (n == 0) return std::nullopt;
      steps.push_back({"", n});
      j = close + 1;
    }
    if (j == path.size()) break;
    if (path[j] != '.' || j + 1 == path.size()) return std::nullopt;
    i = j + 1;
  }
  if (steps.empty()) return std::nullopt;
  return steps;
}

std::string stepsText(const std::vector<KeyStep>& steps, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i)
    s += steps[i].index ? "[" + std::to_string(steps[i].index) + "]"
                        : (s.empty() ? "" : ".") + steps[i].name;
  return s;
}

/// What every sweep key resolves against: the base scenario's tree, text and path roles.
class Base {
public:
  Base(const std::filesystem::path& file, const std::string& text)
      : file_(file), text_(text), offsets_(text_) {
    try {
      root_ = toml::parse(text_, file_.string());
    } catch (const toml::parse_error& e) { // parseScenario reported it first
      throw ScenarioError(detail::positionOf(e.source(), file_.string()), "",
                          std::string(e.description()));
    }
    collectRoles();
  }

  /// The value at `path`; a ScenarioError at `at` in the sweep file for a malformed path or
  /// one the base does not have.
  const toml::node& find(const std::string& path, const SourcePosition& at,
                         const std::string& key) const {
    const auto steps = keySteps(path);
    if (!steps)
      throw ScenarioError(at, key,
                          "'" + path +
                              "' is not a key path (names and 1-based indices: force[1].history)");
    const toml::node* n = &root_;
    for (std::size_t i = 0; i < steps->size(); ++i) {
      const KeyStep& s = (*steps)[i];
      const std::string where = i == 0 ? "the top level" : stepsText(*steps, i);
      const toml::node* next = nullptr;
      if (s.index) {
        const toml::array* a = n->as_array();
        if (!a)
          throw ScenarioError(
              at, key, where + " of the base scenario " + file_.string() + " is not an array");
        if (s.index > a->size())
          throw ScenarioError(at, key,
                              where + " of the base scenario " + file_.string() + " has " +
                                  std::to_string(a->size()) + " entries, not " +
                                  std::to_string(s.index));
        next = a->get(s.index - 1);
      } else {
        const toml::table* t = n->as_table();
        if (t) next = t->get(s.name);
        if (!next)
          throw ScenarioError(
              at, key,
              "'" + path + "' is not in the base scenario " + file_.string() + " (no " + s.name +
                  " in " + where +
                  "); a sweep edits the keys the base gives: add the key there with its default");
      }
      n = next;
    }
    return *n;
  }

  /// The byte range of any value, and a string's path role.
  BaseValue range(const toml::node& n) const {
    BaseValue v;
    v.begin = offsets_.at(n.source().begin);
    v.end = offsets_.at(n.source().end);
    if (auto r = roles_.find(&n); r != roles_.end()) v.role = r->second;
    return v;
  }

  /// A string of the role as it reads from another folder: its file paths made absolute.
  std::string absolute(const std::string& s, BaseValue::Role role) const {
    return absolutePaths(s, role, file_.parent_path());
  }

  /// The scalar at `n`: Integer, Float or String; a ScenarioError for any other type.
  BaseValue scalar(const toml::node& n, const SourcePosition& at, const std::string& key,
                   const std::string& path) const {
    BaseValue v = range(n);
    if (const auto* i = n.as_integer()) {
      v.kind = BaseValue::Kind::Integer;
      v.number = static_cast<double>(i->get());
    } else if (const auto* f = n.as_floating_point()) {
      v.kind = BaseValue::Kind::Float;
      v.number = f->get();
    } else if (const auto* s = n.as_string()) {
      v.kind = BaseValue::Kind::String;
      v.string = s->get();
    } else {
      throw ScenarioError(at, key,
                          "'" + path + "' in the base scenario " + file_.string() + " is " +
                              (n.is_array() ? "an array: name one of its numbers (" + path +
                                                  "[1]), or scale them all with ratio = true"
                               : n.is_table()   ? std::string("a table: name one of its keys")
                               : n.is_boolean() ? std::string("a boolean: set it in [fixed]")
                                                : std::string("not a number or a string")));
    }
    return v;
  }

  /// Every number of the array (nested arrays too) at `n`.
  void numbers(const toml::node& n, const SourcePosition& at, const std::string& key,
               const std::string& path, std::vector<BaseValue>& out) const {
    if (const toml::array* a = n.as_array()) {
      for (const toml::node& e : *a) numbers(e, at, key, path, out);
      return;
    }
    if (!n.is_number())
      throw ScenarioError(at, key,
                          "ratio = true scales numbers; '" + path + "' holds something else");
    out.push_back(scalar(n, at, key, path));
  }

  /// The path-role strings of the base, for the cases.
  std::vector<BaseValue> paths() const {
    std::vector<BaseValue> out;
    for (const auto& [node, role] : roles_) out.push_back(scalar(*node, {}, "", ""));
    std::sort(out.begin(), out.end(),
              [](const BaseValue& a, const BaseValue& b) { return a.begin < b.begin; });
    return out;
  }

private:
  void role(const toml::node* n, BaseValue::Role r) {
    if (n && n->is_string()) roles_[n] = r;
    if (const toml::array* a = n ? n->as_array() : nullptr)
      for (const toml::node& e : *a) role(&e, r);
  }

  const toml::node* child(const toml::node* n, const char* k) {
    const toml::table* t = n ? n->as_table() : nullptr;
    return t ? t->get(k) : nullptr;
  }

  /// The keys that name files (docs/scenario.md): database, deck, la..le, and the force
  /// histories, whose csv: terms do.
  void collectRoles() {
    using R = BaseValue::Role;
    auto each = [&](const toml::node* arr, auto&& f) {
      if (const toml::array* a = arr ? arr->as_array() : nullptr)
        for (const toml::node& e : *a) f(&e);
    };
    const toml::node* station = root_.get("station");
    role(child(station, "database"), R::Path);
    role(child(station, "deck"), R::Path);
    each(root_.get("appendage"), [&](const toml::node* a) {
      role(child(a, "database"), R::Path);
      role(child(a, "deck"), R::Path);
      role(child(a, "hinge_torque"), R::History);
    });
    each(root_.get("force"), [&](const toml::node* f) { role(child(f, "history"), R::History); });
    each(child(root_.get("control"), "array_drive"),
         [&](const toml::node* d) { role(child(d, "command"), R::History); });
    each(root_.get("internal_loads"), [&](const toml::node* l) {
      for (const char* k : {"la", "lb", "lc", "ld", "le"}) role(child(l, k), R::Path);
    });
  }

  std::filesystem::path file_;
  std::string text_;
  TextOffsets offsets_;
  toml::table root_;
  std::map<const toml::node*, BaseValue::Role> roles_;
};

/// The unit of a key from its last name (docs/schema.md "Sweep table"), or "".
std::string unitOfKey(const std::string& key, const synth::Units& u) {
  std::string last = key.substr(key.rfind('.') + 1);
  last = last.substr(0, last.find('['));
  const std::set<std::string> time{
      "duration",      "output_interval", "step",     "max_step", "summary_interval",
      "sample_period", "lead_time",       "lag_time", "T_F",      "T_M",
      "T_L",           "minimum_on_time"};
  if (last == "mass") return u.mass;
  if (last == "inertia") return u.mass + "*" + u.length + "^2";
  if (last == "cg" || last == "point" || last == "attach_point" || last == "position")
    return u.length;
  if (time.count(last)) return u.time;
  if (last == "force" || last == "thrust" || last == "magnitude") return u.force;
  if (last == "torque" || last == "torque_limit" || last == "K_M" || last == "K_F")
    return u.force + "*" + u.length;
  if (last.size() > 4 && last.substr(last.size() - 4) == "_deg") return "deg";
  if (last == "gain") return "1/" + u.time + "^2";
  if (last == "damping" || last == "damping_ratio" || last == "nmodes") return "1";
  return "";
}

bool integral(double v) {
  return std::isfinite(v) && std::floor(v) == v && std::abs(v) < 9.0e15;
}

/// `values = [...]`, or `from`, `to`, `count` (and `spacing`): the parameter's list.
void readList(TableReader& t, SweepParameter& p) {
  if (t.has("values")) {
    for (const char* k : {"from", "to", "count", "spacing"})
      if (t.has(k)) t.fail(k, "give values, or from, to and count, not both");
    p.values = detail::numbers(t, "values");
    if (p.values.empty()) t.fail("values", "no values");
    p.kind = ParameterKind::Values;
    return;
  }
  const double from = t.number("from"), to = t.number("to");
  const auto count = t.optionalInteger("count");
  if (!count) t.fail("count", "missing: the number of grid values (>= 2)");
  if (*count < 2 || *count > 1000000) t.fail("count", "must be 2 .. 1000000");
  const std::string spacing = t.optionalString("spacing").value_or("linear");
  if (spacing != "linear" && spacing != "log")
    t.fail("spacing", "'" + spacing + "': expected \"linear\" or \"log\"");
  if (spacing == "log" && !(from > 0 && to > 0))
    t.fail("from", "a log grid needs from > 0 and to > 0");
  const auto n = static_cast<std::size_t>(*count);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(n - 1);
    p.values.push_back(i + 1 == n         ? to
                       : spacing == "log" ? from * std::pow(to / from, s)
                                          : from + (to - from) * s);
  }
  p.kind = ParameterKind::Grid;
}

void readDistribution(TableReader& t, SweepParameter& p) {
  const std::string d = t.string("distribution");
  if (d == "uniform") {
    p.kind = ParameterKind::Uniform;
    p.low = t.number("low");
    p.high = t.number("high");
    if (!(p.high > p.low)) t.fail("high", "must be above low");
  } else if (d == "normal") {
    p.kind = ParameterKind::Normal;
    p.mean = t.number("mean");
    p.sd = t.number("sd");
    if (!(p.sd > 0)) t.fail("sd", "must be > 0");
  } else {
    t.fail("distribution", "'" + d + "': expected \"uniform\" or \"normal\"");
  }
  for (const char* k : {"values", "from", "to", "count", "spacing", "zip"})
    if (t.has(k)) t.fail(k, "not with a distribution");
}

/// A target's key, resolved and checked against the parameter's values.
ParameterTarget readTarget(TableReader& t, const Base& base) {
  ParameterTarget g;
  g.key = t.string("key");
  g.sweepKey = t.key("key");
  g.at = t.at("key");
  if (auto s = t.optionalNumber("scale")) g.scale = *s;
  if (auto o = t.optionalNumber("offset")) g.offset = *o;
  g.ratio = t.optionalBoolean("ratio").value_or(false);
  g.format = t.optionalString("format").value_or("");
  if (g.ratio && (t.has("scale") || t.has("offset")))
    t.fail("ratio", "ratio = true scales the base value: not with scale or offset");
  const toml::node& n = base.find(g.key, g.at, t.key("key"));
  if (g.ratio) {
    base.numbers(n, g.at, t.key("key"), g.key, g.base);
  } else {
    g.base.push_back(base.scalar(n, g.at, t.key("key"), g.key));
    const BaseValue& b = g.base.front();
    if (b.kind == BaseValue::Kind::String) {
      if (g.format.find("{}") == std::string::npos)
        t.fail("key", "'" + g.key + "' is a string (\"" + b.string +
                          "\"): give format = \"...{}...\", the text with {} where the value goes");
    } else if (!g.format.empty()) {
      t.fail("format", "'" + g.key + "' is a number: format is for string keys");
    }
  }
  if (g.ratio && !g.format.empty()) t.fail("format", "not with ratio = true");
  return g;
}

void checkValues(const SweepParameter& p, const ParameterTarget& g, const SourcePosition& at,
                 const std::string& key) {
  if (g.ratio || g.base.front().kind != BaseValue::Kind::Integer) return;
  if (p.drawn())
    throw ScenarioError(at, key,
                        "'" + g.key + "' is an integer: it takes values or a grid, not draws");
  for (double v : p.values)
    if (!integral(g.scale * v + g.offset))
      throw ScenarioError(at, key,
                          "'" + g.key +
                              "' is an integer in the base scenario; the parameter gives it " +
                              shortestText(g.scale * v + g.offset));
}

SweepParameter readParameter(TableReader& t, const Base& base, const synth::Units& units) {
  SweepParameter p;
  p.at = t.at();
  if (t.has("distribution"))
    readDistribution(t, p);
  else
    readList(t, p);
  p.zip = t.optionalString("zip").value_or("");
  p.zipAt = t.at("zip");
  p.section = t.path();
  p.targets.push_back(readTarget(t, base));
  const ParameterTarget& key = p.targets.front();
  if (key.ratio) t.fail("ratio", "ratio = true is for also = [...] keys");
  checkValues(p, key, key.at, t.key("key"));
  p.name = t.optionalString("name").value_or(key.key);
  const bool valid = !p.name.empty() && std::none_of(p.name.begin(), p.name.end(), [](char c) {
    return c == '/' || c == ',' || c == '"' || std::isspace(static_cast<unsigned char>(c));
  });
  if (!valid) t.fail("name", "'" + p.name + "': a column name, without / , \" or blanks");
  p.unit = t.optionalString("unit").value_or(unitOfKey(key.key, units));
  for (TableReader& a : detail::tables(t, "also")) {
    ParameterTarget g = readTarget(a, base);
    if (g.ratio &&
        !(key.base.front().kind != BaseValue::Kind::String && key.base.front().number != 0))
      a.fail("ratio", "ratio = true divides by the base value of " + key.key +
                          ", which must be a non-zero number");
    checkValues(p, g, g.at, a.key("key"));
    a.finish();
    p.targets.push_back(std::move(g));
  }
  t.finish();
  return p;
}

/// "a number", "an array", ...: a value's kind in messages.
std::string kindOf(const toml::node& n) {
  if (n.is_integer()) return "an integer";
  if (n.is_floating_point()) return "a number";
  if (n.is_string()) return "a string";
  if (n.is_boolean()) return "a boolean";
  if (n.is_array()) return "an array";
  if (n.is_table()) return "a table";
  return "a date or time";
}

/// A TOML value as text.
std::string tomlText(const toml::node& n) {
  std::ostringstream o;
  n.visit([&](const auto& v) { o << v; });
  return o.str();
}

std::vector<FixedValue> readFixed(TableReader& top, const Base& base) {
  std::vector<FixedValue> out;
  const toml::node* n = top.find("fixed");
  if (!n) return out;
  const toml::table* t = n->as_table();
  if (!t) top.fail("fixed", "expected a table of \"key.path\" = value");
  for (const auto& [k, v] : *t) {
    FixedValue f;
    f.key = std::string(k.str());
    f.at = detail::positionOf(v.source(), top.file());
    const std::string key = "fixed.\"" + f.key + "\"";
    const toml::node& b = base.find(f.key, f.at, key);
    if (b.type() != v.type() && !(b.is_floating_point() && v.is_integer()))
      throw ScenarioError(
          f.at, key, "'" + f.key + "' is " + kindOf(b) + " in the base scenario, not " + kindOf(v));
    f.base = base.range(b);
    f.text =
        v.is_string() ? tomlString(base.absolute(v.as_string()->get(), f.base.role)) : tomlText(v);
    out.push_back(std::move(f));
  }
  return out;
}

/// Two edits of one value, or of a value and a part of it: an error at the later.
void checkOverlaps(const SweepDefinition& d) {
  struct Edit {
    std::size_t begin, end;
    std::string key, sweepKey;
    SourcePosition at;
  };
  std::vector<Edit> edits;
  for (const SweepParameter& p : d.parameters)
    for (const ParameterTarget& g : p.targets)
      for (const BaseValue& b : g.base) edits.push_back({b.begin, b.end, g.key, g.sweepKey, g.at});
  for (const FixedValue& f : d.fixed)
    edits.push_back({f.base.begin, f.base.end, f.key, "fixed.\"" + f.key + "\"", f.at});
  for (std::size_t i = 0; i < edits.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (edits[i].begin < edits[j].end && edits[j].begin < edits[i].end)
        throw ScenarioError(edits[i].at, edits[i].sweepKey,
                            "'" + edits[i].key + "' is a value that " + edits[j].sweepKey +
                                " (line " + std::to_string(edits[j].at.line) +
                                ") edits already, as '" + edits[j].key + "'");
}

} // namespace

SweepDefinition readSweep(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError({file.string(), 0, 0}, "", "cannot open the sweep file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseSweep(text.str(), file);
}

SweepDefinition parseSweep(std::string_view text, const std::filesystem::path& file) {
  SweepDefinition d;
  d.file = std::filesystem::absolute(file).lexically_normal();
  d.text = std::string(text);
  const std::string name = file.string();
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(detail::positionOf(e.source(), name), "", std::string(e.description()));
  }
  TableReader top(root, "", name);
  const std::filesystem::path scenario(top.string("scenario"));
  d.scenario =
      (scenario.is_absolute() ? scenario : d.file.parent_path() / scenario).lexically_normal();
  {
    std::ifstream in(d.scenario, std::ios::binary);
    if (!in) top.fail("scenario", "cannot open the base scenario " + d.scenario.string());
    std::ostringstream s;
    s << in.rdbuf();
    d.scenarioText = s.str();
  }
  const Scenario parsed = parseScenario(d.scenarioText, d.scenario);
  d.units = parsed.units;
  for (const AppendageSpec& a : parsed.appendages) d.appendages.push_back(a.name);
  const Base base(d.scenario, d.scenarioText);
  d.paths = base.paths();

  for (TableReader& p : detail::tables(top, "parameter"))
    d.parameters.push_back(readParameter(p, base, d.units));
  if (d.parameters.empty())
    throw ScenarioError({name, 1, 1}, "parameter", "missing: at least one [[parameter]]");
  d.fixed = readFixed(top, base);
  if (const toml::node* peaks = top.find("peaks")) {
    const toml::array* a = peaks->as_array();
    if (!a) top.fail("peaks", "expected a list of results paths");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string key = "peaks[" + std::to_string(i + 1) + "]";
      const std::string p = detail::asString(*a->get(i), key, name);
      if (p.empty() || p[0] != '/')
        throw ScenarioError(detail::positionOf(a->get(i)->source(), name), key,
                            "'" + p + "': a results path from /, e.g. /control/cmg");
      d.peaks.push_back(p);
    }
  }
  const bool drawn = std::any_of(d.parameters.begin(), d.parameters.end(),
                                 [](const SweepParameter& p) { return p.drawn(); });
  if (auto mc = top.optionalTable("monte_carlo")) {
    d.monteCarloAt = mc->at();
    const auto cases = mc->optionalInteger("cases");
    if (!cases || *cases < 1 || *cases > 10000000)
      mc->fail("cases", "the number of draws, 1 .. 10000000, is required");
    const auto seed = mc->optionalInteger("seed");
    if (!seed || *seed < 0)
      mc->fail("seed", "an integer >= 0 is required (the same draws every run)");
    d.draws = *cases;
    d.seed = static_cast<std::uint64_t>(*seed);
    mc->finish();
    if (!drawn) mc->fail("cases", "no [[parameter]] has a distribution");
  } else if (drawn) {
    throw ScenarioError(
        {name, 1, 1}, "monte_carlo",
        "missing: a parameter has a distribution; give [monte_carlo] cases and seed");
  }
  top.finish();

  std::map<std::string, const SweepParameter*> byName;
  for (const SweepParameter& p : d.parameters)
    if (!byName.emplace(p.name, &p).second)
      throw ScenarioError(p.at, p.section + ".name", "the name " + p.name + " is used twice");
  for (const SweepParameter& p : d.parameters) {
    if (p.zip.empty()) continue;
    const auto it = byName.find(p.zip);
    if (it == byName.end() || it->second == &p)
      throw ScenarioError(p.zipAt, p.section + ".zip",
                          "'" + p.zip + "' is not another parameter's name");
    const SweepParameter& lead = *it->second;
    if (!lead.zip.empty() || lead.drawn())
      throw ScenarioError(p.zipAt, p.section + ".zip",
                          "'" + p.zip + "' must be a list or grid parameter that zips with none");
    if (lead.values.size() != p.values.size())
      throw ScenarioError(p.zipAt, p.section + ".zip",
                          std::to_string(p.values.size()) + " values against " + p.zip + "'s " +
                              std::to_string(lead.values.size()) +
                              ": zipped lists have one length");
  }
  checkOverlaps(d);
  return d;
}

} // namespace flexdyn::solve
