#pragma once
// The component cache of a scenario (docs/scenario.md "Components from decks"): every station
// or appendage that names a `deck` gets its modes (`flexdyn modes`' code path and defaults) and
// its selection (`flexdyn select`'s criteria) built into "<scenario stem>.cache.h5" beside the
// scenario, a normal modal database, one component per entry named after the station or
// appendage. Each component carries its key (attribute cache_key): a hash of the deck and every
// file it INCLUDEs, of every option that changes the modes or the selection, of the scenario's
// units and of the database schema version. An entry is rebuilt exactly when its key changed.
// The cache is read and written under the same lock file as `flexdyn modes --out` takes.

#include "solve/Scenario.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// The key of a deck-based component: "fnv1a64:<16 hex digits>". Throws ScenarioError at the
/// deck key for a deck (or INCLUDE) that cannot be read.
std::string cacheKey(const ComponentRef& ref, const Scenario& scenario);

/// Builds the entries whose key changed (or that are missing) and reuses the others; nothing
/// to do for a scenario without decks. Throws ScenarioError naming the deck key for a deck that
/// cannot be read or whose modes or selection fail, or whose units are not the scenario's.
std::vector<CacheEntry> updateComponentCache(const Scenario& scenario);

/// "flexdyn <command>: cache: built appendage[1] (component beam, deck d.bdf) in s.cache.h5",
/// one line per entry, for stderr.
std::vector<std::string> describeCache(const std::vector<CacheEntry>& entries,
                                       const std::string& command);

} // namespace flexdyn::solve
