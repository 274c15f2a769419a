#include "fem/detail/BulkDataLexer.hpp"

#include "fem/DeckError.hpp"
#include "fem/detail/NastranNumber.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace flexdyn::fem::detail {
namespace {

namespace fs = std::filesystem;

std::string trim(std::string_view s) {
  const auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  size_t b = 0, e = s.size();
  while (b < e && ws(s[b]))
    ++b;
  while (e > b && ws(s[e - 1]))
    --e;
  return std::string(s.substr(b, e - b));
}

std::string upper(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// The text before a '$' comment.
std::string_view uncommented(std::string_view s) {
  return s.substr(0, s.find('$'));
}

bool isCommentLine(std::string_view s) {
  const size_t i = s.find_first_not_of(" \t");
  return i != std::string_view::npos && s[i] == '$';
}

/// The first word of a line (ended by a blank, comma or '$'), upper case.
std::string firstWord(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const size_t e = s.find_first_of(" \t,$", b);
  return upper(std::string(s.substr(b, e == std::string_view::npos ? e : e - b)));
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::istringstream in(s);
  for (std::string t; in >> t;)
    w.push_back(t);
  return w;
}

/// Collects the lines of a deck and of the files it INCLUDEs, in reading order.
class LineCollector {
public:
  std::vector<DeckLine> lines;
  std::vector<std::string> files; // as named in messages, in reading order

  void addText(const std::string& text, const std::string& name, const fs::path& dir) {
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      SourceLocation loc{name, n};
      if (auto inc = includePath(line, loc)) {
        include(*inc, dir, loc);
      } else {
        lines.push_back({line, loc});
      }
    }
  }

  void addFile(const fs::path& path, const std::string& name, const SourceLocation& from,
               const std::string& what) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(path, ec);
    if (std::find(open_.begin(), open_.end(), canonical) != open_.end())
      throw DeckError(from, "INCLUDE cycle: '" + name + "' is already being read");
    std::ifstream in(path, std::ios::binary);
    if (!in || fs::is_directory(path, ec))
      throw DeckError(from, "cannot open " + what + " '" + name + "'");
    std::ostringstream text;
    text << in.rdbuf();
    files.push_back(name);
    open_.push_back(canonical);
    addText(text.str(), name, path.parent_path());
    open_.pop_back();
  }

private:
  std::vector<fs::path> open_;

  /// The file named by an INCLUDE line (quotes optional), or nothing for other lines.
  static std::optional<std::string> includePath(const std::string& line,
                                                const SourceLocation& loc) {
    if (isCommentLine(line)) return std::nullopt;
    const std::string t = trim(uncommented(line));
    if (t.size() < 7 || upper(t.substr(0, 7)) != "INCLUDE") return std::nullopt;
    if (t.size() > 7 && t[7] != ' ' && t[7] != '\t' && t[7] != '\'' && t[7] != '"')
      return std::nullopt;
    std::string rest = trim(t.substr(7));
    if (!rest.empty() && (rest[0] == '\'' || rest[0] == '"')) {
      const size_t close = rest.find(rest[0], 1);
      if (close == std::string::npos) throw DeckError(loc, "INCLUDE: unterminated quote");
      if (!trim(rest.substr(close + 1)).empty())
        throw DeckError(loc, "INCLUDE: unexpected text after the file name");
      rest = rest.substr(1, close - 1);
    }
    if (rest.empty()) throw DeckError(loc, "INCLUDE: no file name");
    return rest;
  }

  void include(const std::string& file, const fs::path& dir, const SourceLocation& from) {
    const fs::path p = fs::path(file).is_relative() ? dir / file : fs::path(file);
    addFile(p, p.lexically_normal().string(), from, "INCLUDE file");
  }
};

/// One physical bulk-data line split into fields.
struct PhysicalLine {
  std::string first;               // field 1: card name or continuation marker
  std::vector<std::string> fields; // fields 2..9 (small) or 2..5 (large)
  std::string marker;              // field 10
  bool large = false;
};

bool largeMarker(const std::string& first) {
  return !first.empty() && (first.back() == '*' || first.front() == '*');
}

PhysicalLine splitFree(const std::string& text, const SourceLocation& loc) {
  std::vector<std::string> tok;
  size_t start = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    tok.push_back(trim(text.substr(start, comma == std::string::npos ? comma : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  PhysicalLine p;
  p.first = tok[0];
  p.large = largeMarker(p.first);
  const size_t n = p.large ? 4 : 8;
  if (tok.size() > n + 2)
    throw DeckError(loc, "free-field line has " + std::to_string(tok.size()) + " fields, at most " +
                             std::to_string(n + 2) + " are allowed (continue on a new line)");
  for (size_t i = 1; i <= n; ++i)
    p.fields.push_back(i < tok.size() ? tok[i] : "");
  if (tok.size() == n + 2) p.marker = tok[n + 1];
  // Field 10 is the continuation marker: a number there is a data field one too many, which
  // Nastran would drop without a word.
  if (!p.marker.empty() && p.marker[0] != '+' && p.marker[0] != '*' &&
      (parseNastranInteger(p.marker) || parseNastranReal(p.marker)))
    throw DeckError(loc, "free-field line: field 10 '" + p.marker + "' is the continuation " +
                             "marker, not data (a line holds " + std::to_string(n) +
                             " data fields: continue on a new line)");
  return p;
}

PhysicalLine splitFixed(const std::string& raw, const SourceLocation& loc) {
  std::string text;
  for (char c : raw) {
    if (c == '\t') {
      text.append(8 - text.size() % 8, ' ');
    } else {
      text += c;
    }
  }
  if (text.size() > 80 && !trim(text.substr(80)).empty())
    throw DeckError(loc, "text beyond column 80 (use free or large field)");
  text.resize(80, ' ');
  PhysicalLine p;
  p.first = trim(text.substr(0, 8));
  p.large = largeMarker(p.first);
  const size_t width = p.large ? 16 : 8;
  for (size_t col = 8; col < 72; col += width)
    p.fields.push_back(trim(text.substr(col, width)));
  p.marker = trim(text.substr(72, 8));
  return p;
}

std::string markerKey(const std::string& m) {
  return upper(!m.empty() && (m[0] == '+' || m[0] == '*') ? trim(m.substr(1)) : m);
}

bool validCardName(const std::string& n) {
  if (n.empty() || !std::isalpha(static_cast<unsigned char>(n[0]))) return false;
  return std::all_of(n.begin(), n.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)); });
}

/// Bulk-data lines to cards.
std::vector<RawCard> assembleCards(const std::vector<const DeckLine*>& lines) {
  std::vector<RawCard> cards;
  bool open = false;
  std::string lastMarker;
  for (const DeckLine* l : lines) {
    const DeckLine& line = *l;
    const std::string text(uncommented(line.text));
    if (trim(text).empty()) continue;
    const PhysicalLine p = text.find(',') != std::string::npos ? splitFree(text, line.loc)
                                                               : splitFixed(text, line.loc);
    const bool continuation = p.first.empty() || p.first[0] == '+' || p.first[0] == '*';
    if (!continuation) {
      std::string name = upper(p.first);
      if (!name.empty() && name.back() == '*') name.pop_back();
      if (!validCardName(name)) {
        if (text.find('=') != std::string::npos)
          throw DeckError(line.loc,
                          "'" + trim(text) + "' looks like case control: put it before BEGIN BULK");
        throw DeckError(line.loc, "malformed card name '" + p.first + "'");
      }
      cards.push_back({name, {}, line.loc});
      open = true;
    } else {
      if (!open) throw DeckError(line.loc, "continuation line '" + p.first + "' follows no card");
      const std::string key = markerKey(p.first);
      if (!key.empty() && key != markerKey(lastMarker))
        throw DeckError(line.loc, "continuation '" + p.first +
                                      "' matches no card (the line before ends with '" +
                                      lastMarker + "'; continuations must follow their parent)");
      std::vector<std::string>& f = cards.back().fields;
      if (!p.large && f.size() % 8 != 0) f.resize(f.size() + 8 - f.size() % 8);
    }
    std::vector<std::string>& f = cards.back().fields;
    f.insert(f.end(), p.fields.begin(), p.fields.end());
    lastMarker = p.marker;
  }
  return cards;
}

LexedDeck split(const std::vector<DeckLine>& lines) {
  LexedDeck deck;
  // With BEGIN BULK, what precedes it is executive and case control; without, all is bulk.
  size_t bulkStart = 0;
  bool haveBegin = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (firstWord(lines[i].text) != "BEGIN") continue;
    const std::vector<std::string> w = words(upper(std::string(uncommented(lines[i].text))));
    if (w.size() != 2 || w[1] != "BULK")
      throw DeckError(lines[i].loc, "unsupported section '" + trim(lines[i].text) +
                                        "' (only BEGIN BULK is read)");
    if (haveBegin) throw DeckError(lines[i].loc, "second BEGIN BULK");
    haveBegin = true;
    bulkStart = i + 1;
  }
  std::vector<const DeckLine*> bulk;
  for (size_t i = 0; i < lines.size(); ++i) {
    const DeckLine& l = lines[i];
    if (isCommentLine(l.text)) {
      deck.comments.push_back({l.text.substr(l.text.find('$') + 1), l.loc});
      continue;
    }
    if (i + 1 == bulkStart) continue; // the BEGIN BULK line itself
    if (i < bulkStart) {
      const std::string t = trim(uncommented(l.text));
      if (!t.empty()) deck.caseControl.push_back({t, l.loc});
      continue;
    }
    if (firstWord(l.text) == "ENDDATA") break;
    bulk.push_back(&l);
  }
  deck.cards = assembleCards(bulk);
  return deck;
}

} // namespace

LexedDeck lexDeckFile(const std::string& path) {
  LineCollector c;
  c.addFile(path, path, SourceLocation{path, 0}, "deck file");
  LexedDeck deck = split(c.lines);
  deck.files = std::move(c.files);
  return deck;
}

LexedDeck lexDeckText(const std::string& text, const std::string& name,
                      const std::string& baseDir) {
  LineCollector c;
  c.addText(text, name, baseDir);
  LexedDeck deck = split(c.lines);
  deck.files = std::move(c.files);
  return deck;
}

} // namespace flexdyn::fem::detail
