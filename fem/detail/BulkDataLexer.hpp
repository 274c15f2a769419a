#pragma once
// Deck text to cards: INCLUDE expansion, the BEGIN BULK / ENDDATA split, free, small and large
// field lines, tabs, '$' comments and continuations (explicit markers and blank ones).

#include "fem/Model.hpp"

#include <string>
#include <vector>

namespace flexdyn::fem::detail {

struct DeckLine {
  std::string text;
  SourceLocation loc;
};

/// One bulk-data card. Its data fields are laid out as in small field, 8 per line:
/// fields[0..7] are Nastran fields 2..9 of the first line, fields[8..15] those of the first
/// continuation, and so on (two large-field lines make one such line).
struct RawCard {
  std::string name;                // upper case, without the large-field '*'
  std::vector<std::string> fields; // trimmed, as written
  SourceLocation loc;              // where the card starts
};

struct LexedDeck {
  std::vector<DeckLine> caseControl; // non-blank lines before BEGIN BULK, comments removed
  std::vector<RawCard> cards;
  std::vector<DeckLine> comments; // whole-line comments anywhere: the text after '$'
  std::vector<std::string> files; // the deck and every file it INCLUDEs, in reading order
};

/// Reads the deck at `path` (named as given in messages) and every file it INCLUDEs.
LexedDeck lexDeckFile(const std::string& path);

/// Same for text in memory named `name`; INCLUDE paths are relative to `baseDir`.
LexedDeck lexDeckText(const std::string& text, const std::string& name, const std::string& baseDir);

} // namespace flexdyn::fem::detail
