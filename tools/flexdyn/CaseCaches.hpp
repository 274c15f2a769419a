#pragma once
// The component caches of a sweep's cases (docs/sweep.md "Decks"): cases whose deck-based
// components have the same cache keys (docs/scenario.md "Components from decks") share one
// cache database, DIR/cache/<hash of their keys>.cache.h5, built or refreshed here, once, before
// any case runs (from the base scenario's own cache, when it has one); each case's folder gets
// it as its scenario.cache.h5 (a hard link, else a copy),
// which `flexdyn simulate` of the case then reuses without writing. A mode count varied by the
// sweep gives each count its own cache.

#include "solve/Scenario.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace flexdyn::cli {

struct CaseWithDecks {
  std::size_t index = 0;
  std::filesystem::path folder;
  std::string text; // its scenario
  solve::Scenario scenario;
};

/// Builds the caches of `cases` (those without decks are skipped) into `cacheDir` and links
/// them into the cases' folders. A new cache starts as a copy of `seed` when it exists (the
/// base scenario's own cache, as `flexdyn run` or `simulate` of the base left it), so that only
/// the entries whose keys differ from it are built. A case whose cache cannot be built (its
/// deck is missing, its modes fail) goes to `failed` with the message, and is not linked.
/// `progress` gets one line per entry built or reused.
void prepareCaseCaches(const std::vector<CaseWithDecks>& cases,
                       const std::filesystem::path& cacheDir, const std::filesystem::path& seed,
                       const std::function<void(std::size_t index, const std::string&)>& failed,
                       const std::function<void(const std::string&)>& progress);

} // namespace flexdyn::cli
