#include "solve/CaseScenario.hpp"

#include "solve/ForceHistory.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

namespace flexdyn::solve {

std::string shortestText(double v, bool asFloat) {
  char b[40];
  std::string s(b, std::to_chars(b, b + sizeof b, v).ptr);
  if (asFloat && std::isfinite(v) && s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string tomlString(std::string_view s) {
  std::string q = "\"";
  for (char c : s) {
    switch (c) {
    case '"':
      q += "\\\"";
      break;
    case '\\':
      q += "\\\\";
      break;
    case '\n':
      q += "\\n";
      break;
    case '\t':
      q += "\\t";
      break;
    case '\r':
      q += "\\r";
      break;
    default:
      if (static_cast<unsigned char>(c) < 0x20) {
        char e[8];
        std::snprintf(e, sizeof e, "\\u%04x", static_cast<unsigned>(c));
        q += e;
      } else {
        q += c;
      }
    }
  }
  return q + "\"";
}

std::string absolutePaths(const std::string& s, BaseValue::Role role,
                          const std::filesystem::path& dir) {
  switch (role) {
  case BaseValue::Role::Path: {
    const std::filesystem::path p(s);
    return p.is_relative() && !p.empty() ? (dir / p).lexically_normal().string() : s;
  }
  case BaseValue::Role::History:
    return ForceHistory::withAbsolutePaths(s, dir);
  case BaseValue::Role::None:
    break;
  }
  return s;
}

namespace {

struct Edit {
  std::size_t begin, end;
  std::string text;
};

/// The value v written at a base value: as its kind, in `format` for a string.
std::string valueText(const BaseValue& b, double v, const ParameterTarget& g, std::size_t index,
                      const std::filesystem::path& dir) {
  switch (b.kind) {
  case BaseValue::Kind::Integer:
    if (!(std::isfinite(v) && std::floor(v) == v && std::abs(v) < 9.0e15))
      throw ScenarioError(g.at, g.key,
                          "is an integer in the base scenario; case " + std::to_string(index) +
                              " gives it " + shortestText(v));
    return std::to_string(static_cast<long long>(v));
  case BaseValue::Kind::Float:
    return shortestText(v, true);
  case BaseValue::Kind::String: {
    std::string s = g.format;
    const std::string n = shortestText(v);
    for (std::size_t at = s.find("{}"); at != std::string::npos; at = s.find("{}", at + n.size()))
      s.replace(at, 2, n);
    return tomlString(absolutePaths(s, b.role, dir));
  }
  }
  return {};
}

} // namespace

std::string caseScenarioText(const SweepDefinition& d, const SweepCase& c) {
  const std::filesystem::path dir = d.scenario.parent_path();
  std::vector<Edit> edits;
  for (const BaseValue& p : d.paths)
    edits.push_back({p.begin, p.end, tomlString(absolutePaths(p.string, p.role, dir))});
  for (std::size_t i = 0; i < d.parameters.size(); ++i) {
    const SweepParameter& p = d.parameters[i];
    const double v = c.inputs[i];
    const double ref = p.targets.front().base.front().number;
    for (const ParameterTarget& g : p.targets)
      for (const BaseValue& b : g.base)
        edits.push_back({b.begin, b.end,
                         valueText(b, g.ratio ? b.number * (v / ref) : g.scale * v + g.offset, g,
                                   c.index, dir)});
  }
  for (const FixedValue& f : d.fixed) edits.push_back({f.base.begin, f.base.end, f.text});
  // A parameter's or [fixed]'s edit of a path string replaces the path's own (same range).
  std::stable_sort(edits.begin(), edits.end(),
                   [](const Edit& a, const Edit& b) { return a.begin < b.begin; });
  std::vector<Edit> kept;
  for (Edit& e : edits) {
    if (!kept.empty() && kept.back().begin == e.begin)
      kept.back() = std::move(e);
    else
      kept.push_back(std::move(e));
  }

  std::string out = "# flexdyn sweep " + d.file.string() + ": case " + std::to_string(c.index) +
                    ", the base scenario " + d.scenario.string() +
                    " with its file paths made absolute and\n#";
  for (std::size_t i = 0; i < d.parameters.size(); ++i)
    out += (i ? ", " : " ") + d.parameters[i].name + " = " + shortestText(c.inputs[i]);
  out += "\n";
  std::size_t from = 0;
  for (const Edit& e : kept) {
    out.append(d.scenarioText, from, e.begin - from);
    out += e.text;
    from = e.end;
  }
  out.append(d.scenarioText, from);
  return out;
}

} // namespace flexdyn::solve
