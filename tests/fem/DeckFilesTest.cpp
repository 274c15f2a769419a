// fem::deckFiles: the files a deck reads, for a cache key (solve/ComponentCache.hpp): the deck,
// then every INCLUDE at any depth in reading order, named as the reader opens them.
#include "fem/DeckError.hpp"
#include "fem/DeckReader.hpp"

#include <gtest/gtest.h>
#include <string>
#include <vector>

using namespace flexdyn::fem;

namespace {
const std::string decks = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/";
}

TEST(DeckFiles, TheDeckThenEveryIncludeAtAnyDepth) {
  EXPECT_EQ(deckFiles(decks + "test/include_main.bdf"),
            (std::vector<std::string>{decks + "test/include_main.bdf",
                                      decks + "test/sub/include_child.bdf",
                                      decks + "test/sub/grandchild.bdf"}));
  EXPECT_EQ(deckFiles(decks + "table2_cantilever.bdf"),
            std::vector<std::string>{decks + "table2_cantilever.bdf"});
}

TEST(DeckFiles, AMissingIncludeIsADeckError) {
  EXPECT_THROW(deckFiles(decks + "test/include_missing.bdf"), DeckError);
  EXPECT_THROW(deckFiles(decks + "test/include_cycle.bdf"), DeckError);
}
