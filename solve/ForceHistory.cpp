#include "solve/ForceHistory.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>

namespace flexdyn::solve {

namespace {

constexpr std::array<std::string_view, 4> kKinds{"step", "triangle", "half-sine", "csv"};

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

/// A whole token as a finite double, or nothing.
bool toDouble(std::string_view s, double& out) {
  s = trim(s);
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1); // from_chars rejects a leading '+'
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(out);
}

double number(std::string_view token, std::string_view term, const char* what) {
  double v = 0;
  if (!toDouble(token, v))
    throw ForceHistoryError("force history '" + std::string(term) + "': " + what + " '" +
                            std::string(trim(token)) + "' is not a finite number");
  return v;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  size_t pos = 0;
  while (true) {
    const size_t next = s.find(sep, pos);
    parts.push_back(s.substr(pos, next == std::string_view::npos ? s.npos : next - pos));
    if (next == std::string_view::npos) return parts;
    pos = next + 1;
  }
}

/// True if `s` starts with "<kind>:" (after blanks): a '+' before it separates terms.
bool startsTerm(std::string_view s) {
  s = trim(s);
  return std::any_of(kKinds.begin(), kKinds.end(), [&](std::string_view k) {
    return s.size() > k.size() && s.substr(0, k.size()) == k && s[k.size()] == ':';
  });
}

std::vector<std::string_view> splitTerms(std::string_view spec) {
  std::vector<std::string_view> terms;
  size_t begin = 0;
  for (size_t i = 0; i < spec.size(); ++i)
    if (spec[i] == '+' && startsTerm(spec.substr(i + 1))) {
      terms.push_back(spec.substr(begin, i - begin));
      begin = i + 1;
    }
  terms.push_back(spec.substr(begin));
  return terms;
}

void requirePositive(double v, const char* what, std::string_view term) {
  if (!(v > 0.0))
    throw ForceHistoryError("force history '" + std::string(term) + "': " + what +
                            " must be positive");
}

/// Shortest text that reads back as exactly v.
std::string format(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), ec == std::errc() ? end : buf.data());
}

void validate(const ForceTerm& term) {
  std::visit(
      [](const auto& t) {
        using T = std::decay_t<decltype(t)>;
        auto finite = [](double v, const char* what) {
          if (!std::isfinite(v))
            throw ForceHistoryError(std::string("force history: ") + what + " is not finite");
        };
        finite(t.start, "start time");
        if constexpr (std::is_same_v<T, StepForce>) {
          finite(t.magnitude, "step magnitude");
        } else if constexpr (std::is_same_v<T, TabulatedForce>) {
          if (t.time.empty() || t.time.size() != t.value.size())
            throw ForceHistoryError("force history: a table needs matching, non-empty columns");
          for (size_t i = 0; i < t.time.size(); ++i) {
            finite(t.time[i], "table time");
            finite(t.value[i], "table value");
            if (i > 0 && !(t.time[i] > t.time[i - 1]))
              throw ForceHistoryError("force history: table times must increase strictly");
          }
          // Interpolation divides by differences of times: their span must be a number too.
          if (!std::isfinite(t.time.back() - t.time.front()))
            throw ForceHistoryError("force history: " + t.source + ": table times " +
                                    format(t.time.front()) + " to " + format(t.time.back()) +
                                    " span more than the largest number");
        } else {
          const double mag = [&] {
            if constexpr (std::is_same_v<T, TrianglePulse>)
              return t.peak;
            else
              return t.magnitude;
          }();
          finite(mag, "pulse magnitude");
          finite(t.duration, "pulse duration");
          if (!(t.duration > 0.0))
            throw ForceHistoryError("force history: pulse duration must be positive");
        }
      },
      term);
}

ForceTerm parseTerm(std::string_view text, const std::filesystem::path& baseDir) {
  const std::string_view term = trim(text);
  const size_t colon = term.find(':');
  if (term.empty() || colon == std::string_view::npos)
    throw ForceHistoryError("force history '" + std::string(term) +
                            "': expected KIND:ARGS with KIND one of step, triangle, "
                            "half-sine, csv");
  const std::string_view kind = trim(term.substr(0, colon));
  std::string_view args = term.substr(colon + 1);

  // Optional start time after the last '@' (for csv only if what follows is a number).
  double start = 0;
  if (const size_t at = args.rfind('@'); at != std::string_view::npos) {
    double t0 = 0;
    if (toDouble(args.substr(at + 1), t0)) {
      start = t0;
      args = args.substr(0, at);
    } else if (kind != "csv") {
      number(args.substr(at + 1), term, "start time");
    }
  }

  if (kind == "csv") {
    const std::filesystem::path p(std::string(trim(args)));
    if (p.empty()) throw ForceHistoryError("force history '" + std::string(term) + "': no path");
    // The file system would stop at a NUL and read another file than the one named.
    if (p.native().find('\0') != std::string::npos)
      throw ForceHistoryError("force history 'csv:...': the path holds a NUL character");
    TabulatedForce table = ForceHistory::readCsv(p.is_relative() ? baseDir / p : p);
    table.start = start;
    return table;
  }
  const std::vector<std::string_view> a = split(args, ':');
  auto arity = [&](size_t n, const char* form) {
    if (a.size() != n)
      throw ForceHistoryError("force history '" + std::string(term) + "': expected " + form);
  };
  if (kind == "step") {
    arity(1, "step:F[@T0]");
    return StepForce{number(a[0], term, "magnitude"), start};
  }
  if (kind == "triangle") {
    arity(2, "triangle:PEAK:DURATION[@T0]");
    TrianglePulse p{number(a[0], term, "peak"), number(a[1], term, "duration"), start};
    requirePositive(p.duration, "duration", term);
    return p;
  }
  if (kind == "half-sine") {
    arity(2, "half-sine:F:DURATION[@T0]");
    HalfSinePulse p{number(a[0], term, "magnitude"), number(a[1], term, "duration"), start};
    requirePositive(p.duration, "duration", term);
    return p;
  }
  throw ForceHistoryError("force history '" + std::string(term) + "': unknown kind '" +
                          std::string(kind) + "' (step, triangle, half-sine, csv)");
}

} // namespace

double evaluate(const ForceTerm& term, double t) {
  return std::visit(
      [t](const auto& f) -> double {
        using T = std::decay_t<decltype(f)>;
        const double s = t - f.start; // time since the term's start
        if constexpr (std::is_same_v<T, StepForce>) {
          return s >= 0.0 ? f.magnitude : 0.0;
        } else if constexpr (std::is_same_v<T, TrianglePulse>) {
          if (s < 0.0 || s > f.duration) return 0.0;
          // s / D first, here and below: 2 s (or pi s) overflows for a pulse longer than 9e307
          return f.peak * (1.0 - std::abs(2.0 * (s / f.duration) - 1.0));
        } else if constexpr (std::is_same_v<T, HalfSinePulse>) {
          if (s < 0.0 || s > f.duration) return 0.0;
          return f.magnitude * std::sin(std::numbers::pi * (s / f.duration));
        } else {
          const auto& x = f.time;
          if (s <= x.front()) return f.value.front();
          if (s >= x.back()) return f.value.back();
          // First knot beyond s: s lies in [x[i-1], x[i]).
          const size_t i = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), s) - x.begin());
          const double w = (s - x[i - 1]) / (x[i] - x[i - 1]);
          return (1.0 - w) * f.value[i - 1] + w * f.value[i];
        }
      },
      term);
}

ForceHistory::ForceHistory(ForceTerm term) {
  validate(term);
  terms_.push_back(std::move(term));
}

ForceHistory ForceHistory::parse(std::string_view spec, const std::filesystem::path& baseDir) {
  if (trim(spec).empty()) throw ForceHistoryError("force history: empty spec");
  ForceHistory h;
  for (std::string_view term : splitTerms(spec)) h += ForceHistory(parseTerm(term, baseDir));
  return h;
}

std::string ForceHistory::withAbsolutePaths(std::string_view spec,
                                            const std::filesystem::path& baseDir) {
  std::string out;
  for (std::string_view term : splitTerms(spec)) {
    if (!out.empty()) out += '+';
    const std::string_view t = trim(term);
    const size_t colon = t.find(':');
    if (colon == std::string_view::npos || trim(t.substr(0, colon)) != "csv") {
      out += term;
      continue;
    }
    // csv:PATH[@T0]: the start time, when what follows the last '@' is a number, stays.
    std::string_view path = t.substr(colon + 1), start;
    double t0 = 0;
    if (const size_t at = path.rfind('@');
        at != std::string_view::npos && toDouble(path.substr(at + 1), t0)) {
      start = path.substr(at);
      path = path.substr(0, at);
    }
    const std::filesystem::path p(std::string(trim(path)));
    out += "csv:" + (p.is_relative() && !p.empty() ? (baseDir / p).string() : p.string()) +
           std::string(start);
  }
  return out;
}

TabulatedForce ForceHistory::readCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ForceHistoryError(path.string() + ": cannot open the force table");
  TabulatedForce table;
  table.source = path.string();
  std::string line;
  int lineNo = 0;
  bool headerAllowed = true;
  auto fail = [&](const std::string& what) {
    throw ForceHistoryError(path.string() + ":" + std::to_string(lineNo) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++lineNo;
    std::string_view row = trim(line);
    if (row.empty() || row.front() == '#') continue;
    const std::vector<std::string_view> cols = split(row, ',');
    double t = 0, v = 0;
    const bool numeric = cols.size() == 2 && toDouble(cols[0], t) && toDouble(cols[1], v);
    if (!numeric) {
      const bool header = headerAllowed && cols.size() == 2 && !toDouble(cols[0], t);
      if (header) {
        headerAllowed = false;
        continue;
      }
      fail("expected 'time,value' with two finite numbers, got '" + std::string(row) + "'");
    }
    headerAllowed = false;
    if (!table.time.empty() && !(t > table.time.back()))
      fail("time " + format(t) + " does not increase (previous " + format(table.time.back()) + ")");
    table.time.push_back(t);
    table.value.push_back(v);
  }
  if (in.bad()) throw ForceHistoryError(path.string() + ": read error");
  if (table.time.empty()) throw ForceHistoryError(path.string() + ": no data rows");
  return table;
}

ForceHistory& ForceHistory::operator+=(const ForceHistory& other) {
  terms_.insert(terms_.end(), other.terms_.begin(), other.terms_.end());
  return *this;
}

double ForceHistory::operator()(double t) const {
  double f = 0.0;
  for (const ForceTerm& term : terms_) f += evaluate(term, t);
  return f;
}

std::vector<double> ForceHistory::jumps() const {
  std::vector<double> t;
  for (const ForceTerm& term : terms_)
    if (const auto* s = std::get_if<StepForce>(&term); s && s->magnitude != 0.0)
      t.push_back(s->start);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

std::vector<double> ForceHistory::breakpoints() const {
  std::vector<double> t;
  for (const ForceTerm& term : terms_)
    std::visit(
        [&t](const auto& f) {
          using T = std::decay_t<decltype(f)>;
          if constexpr (std::is_same_v<T, StepForce>) {
            if (f.magnitude != 0.0) t.push_back(f.start);
          } else if constexpr (std::is_same_v<T, TrianglePulse>) {
            if (f.peak != 0.0)
              for (double s : {0.0, 0.5 * f.duration, f.duration}) t.push_back(f.start + s);
          } else if constexpr (std::is_same_v<T, HalfSinePulse>) {
            if (f.magnitude != 0.0) {
              t.push_back(f.start);
              t.push_back(f.start + f.duration);
            }
          } else {
            // Slope of segment i (before knot 0 and after the last: 0, the values held).
            const size_t n = f.time.size();
            const auto slope = [&f, n](size_t i) {
              return i == 0 || i == n ? 0.0
                                      : (f.value[i] - f.value[i - 1]) / (f.time[i] - f.time[i - 1]);
            };
            for (size_t i = 0; i < n; ++i)
              if (slope(i) != slope(i + 1)) t.push_back(f.start + f.time[i]);
          }
        },
        term);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

std::string ForceHistory::describe() const {
  if (terms_.empty()) return "0";
  std::string out;
  for (const ForceTerm& term : terms_) {
    if (!out.empty()) out += " + ";
    std::visit(
        [&](const auto& f) {
          using T = std::decay_t<decltype(f)>;
          if constexpr (std::is_same_v<T, StepForce>)
            out += "step:" + format(f.magnitude);
          else if constexpr (std::is_same_v<T, TrianglePulse>)
            out += "triangle:" + format(f.peak) + ":" + format(f.duration);
          else if constexpr (std::is_same_v<T, HalfSinePulse>)
            out += "half-sine:" + format(f.magnitude) + ":" + format(f.duration);
          else
            out += "csv:" + f.source;
          if (f.start != 0.0) out += "@" + format(f.start);
        },
        term);
  }
  return out;
}

} // namespace flexdyn::solve
