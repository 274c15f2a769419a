#pragma once
// Nastran bulk-data reader: free, small and large field, continuations, INCLUDE,
// case control (SPC, METHOD) before BEGIN BULK. See docs/deck.md.

#include "fem/Model.hpp"

#include <string>
#include <vector>

namespace flexdyn::fem {

/// Reads, cross-checks and resolves a deck (coordinates to basic, MAT1 completion).
/// Throws DeckError naming file, line, card and ID on any bad input.
Model readDeck(const std::string& path);

/// Same, from text in memory; `name` is used in messages and INCLUDEs resolve against `baseDir`.
Model readDeckText(const std::string& text, const std::string& name,
                   const std::string& baseDir = ".");

/// The files a deck reads: `path` first, then every file it INCLUDEs (recursively), in reading
/// order, each named as the reader opens it. Throws DeckError as readDeck does for the INCLUDEs.
std::vector<std::string> deckFiles(const std::string& path);

/// One line per kind of input the reader skipped (Model::ignored), for stderr:
/// "deck.bdf:3: note: PARAM,POST ignored (print and output control)", with ", 4 times" when
/// it recurs.
std::vector<std::string> ignoredNotes(const Model& model);

}  // namespace flexdyn::fem
