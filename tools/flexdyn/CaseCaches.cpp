#include "CaseCaches.hpp"

#include "solve/ComponentCache.hpp"
#include "solve/ContentHash.hpp"

#include <map>
#include <system_error>

namespace flexdyn::cli {

namespace fs = std::filesystem;

namespace {

std::vector<const solve::ComponentRef*> deckRefs(const solve::Scenario& s) {
  std::vector<const solve::ComponentRef*> refs;
  if (s.station.flexible && s.station.flexible->deck) refs.push_back(&*s.station.flexible);
  for (const solve::AppendageSpec& a : s.appendages)
    if (a.ref.deck) refs.push_back(&a.ref);
  return refs;
}

/// `cache` as the case's scenario.cache.h5: a hard link, else a copy.
void link(const fs::path& cache, const fs::path& folder) {
  const fs::path target = folder / "scenario.cache.h5";
  fs::remove(target);
  std::error_code ec;
  fs::create_hard_link(cache, target, ec);
  if (ec) fs::copy_file(cache, target);
}

} // namespace

void prepareCaseCaches(const std::vector<CaseWithDecks>& cases, const fs::path& cacheDir,
                       const fs::path& seed,
                       const std::function<void(std::size_t, const std::string&)>& failed,
                       const std::function<void(const std::string&)>& progress) {
  std::map<std::string, std::vector<const CaseWithDecks*>> groups; // by their keys' hash
  for (const CaseWithDecks& c : cases) {
    const auto refs = deckRefs(c.scenario);
    if (refs.empty()) continue;
    try {
      std::string keys;
      for (const solve::ComponentRef* r : refs)
        keys += r->section + " " + solve::cacheKey(*r, c.scenario) + "\n";
      groups[solve::fnv1a64(keys).substr(8)].push_back(&c);
    } catch (const solve::ScenarioError& e) {
      failed(c.index, e.what());
    }
  }
  if (groups.empty()) return;
  fs::create_directories(cacheDir);
  for (const auto& [hash, members] : groups) {
    // The first case's scenario read as if it lay in cacheDir: its cache is cacheDir/<hash>.
    const CaseWithDecks& first = *members.front();
    const fs::path cache = cacheDir / (hash + ".cache.h5");
    if (!fs::exists(cache) && fs::is_regular_file(seed)) fs::copy_file(seed, cache);
    try {
      const solve::Scenario s = solve::parseScenario(first.text, cacheDir / (hash + ".toml"));
      for (const std::string& line : solve::describeCache(solve::updateComponentCache(s), "sweep"))
        progress(line);
    } catch (const solve::ScenarioError& e) {
      for (const CaseWithDecks* c : members) // named in the case's own scenario
        failed(c->index,
               solve::ScenarioError({(c->folder / "scenario.toml").string(), e.line(), e.column()},
                                    e.key(), e.message())
                   .what());
      continue;
    }
    for (const CaseWithDecks* c : members) link(cache, c->folder);
  }
}

} // namespace flexdyn::cli
