// Components built from decks into a scenario's cache (solve/ComponentCache.hpp): exactly the
// entries whose deck (or a file it INCLUDEs) or options changed are rebuilt; a deck-based
// scenario simulates bit for bit as the database-based one built by `flexdyn modes`; bad input
// names the file, line, column and key; `flexdyn simulate` says what it built and reused and
// records the entries in the results.
#include "ScenarioErrors.hpp"

#include "solve/ComponentCache.hpp"
#include "solve/ResultsReader.hpp"
#include "solve/Scenario.hpp"
#include "solve/Simulation.hpp"
#include "solve/SimulationSetup.hpp"
#include "synth/ModalDatabase.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>

using namespace flexdyn;
namespace fs = std::filesystem;

namespace {

const fs::path kSource(FLEXDYN_SOURCE_DIR);
const fs::path kBeam = kSource / "data/decks/table1_table3_cantilever.bdf";

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

/// A rigid 5-slug centre (ty only) carrying `appendages` ([[appendage]] tables) at its origin.
std::string scenario(const std::string& appendages) {
  return "[units]\nlength = \"ft\"\nmass = \"slug\"\ntime = \"s\"\nforce = \"lbf\"\n\n"
         "[station]\nname = \"centre\"\nmass = 5.0\nrigid_dofs = [\"ty\"]\n\n" +
         appendages;
}

std::string appendage(const std::string& name, const std::string& keys) {
  return "[[appendage]]\nname = \"" + name + "\"\nattach_point = [0.0, 0.0, 0.0]\n" + keys + "\n";
}

/// built (true) or reused (false) per component.
std::map<std::string, bool> builtOf(const std::vector<solve::CacheEntry>& entries) {
  std::map<std::string, bool> m;
  for (const solve::CacheEntry& e : entries) m[e.component] = e.built;
  return m;
}

} // namespace

TEST(ComponentCache, RebuildsExactlyTheEntriesWhoseDeckOrOptionsChanged) {
  const fs::path dir = test::emptyDirectory("flexdyn-cache-rebuild");
  fs::copy_file(kBeam, dir / "a_body.bdf");
  write(dir / "a.bdf", "$ the beam, through an INCLUDE\nINCLUDE 'a_body.bdf'\n");
  fs::copy_file(kBeam, dir / "b.bdf");
  fs::copy_file(kBeam, dir / "c.bdf");
  const std::string common = "interface = 1\nnormalize = \"grid:41,2\"\n";
  const std::string text =
      scenario(appendage("a", "deck = \"a.bdf\"\nnmodes = 6\n" + common) +
               appendage("b", "deck = \"b.bdf\"\nnmodes = 6\n" + common) +
               appendage("c", "deck = \"c.bdf\"\nnmodes = 6\n" + common +
                                  "select = { target = 0.9, directions = [\"y\"] }\n"));
  const fs::path file = dir / "case.toml";
  const auto entries = [&](const std::string& t) {
    return solve::buildStructure(solve::parseScenario(t, file)).cache;
  };

  const auto first = entries(text);
  EXPECT_EQ(builtOf(first), (std::map<std::string, bool>{{"a", true}, {"b", true}, {"c", true}}));
  const auto again = entries(text);
  EXPECT_EQ(builtOf(again),
            (std::map<std::string, bool>{{"a", false}, {"b", false}, {"c", false}}));

  // A comment in a's INCLUDEd file and b's mode request change; c is as it was.
  std::ofstream(dir / "a_body.bdf", std::ios::app) << "$ edited\n";
  const std::string changed =
      test::replaced(text, "deck = \"b.bdf\"\nnmodes = 6", "deck = \"b.bdf\"\nnmodes = 5");
  const synth::ComponentModes cBefore =
      synth::ModalDatabase::open(dir / "case.cache.h5").readComponent("c");
  const auto third = entries(changed);
  EXPECT_EQ(builtOf(third), (std::map<std::string, bool>{{"a", true}, {"b", true}, {"c", false}}));
  EXPECT_NE(third[0].key, first[0].key);
  EXPECT_NE(third[1].key, first[1].key);
  EXPECT_EQ(third[2].key, first[2].key);

  // The keys are the components' cache_key attributes; c was not written again.
  const synth::ModalDatabase db = synth::ModalDatabase::open(dir / "case.cache.h5");
  for (const solve::CacheEntry& e : third)
    EXPECT_EQ(db.readComponent(e.component).provenance.cacheKey, e.key) << e.component;
  const synth::ComponentModes c = db.readComponent("c");
  EXPECT_EQ(c.provenance.createdUtc, cBefore.provenance.createdUtc);
  ASSERT_TRUE(c.selection);
  EXPECT_EQ(c.selection->criterion.rfind("mpf", 0), 0u) << c.selection->criterion;
  EXPECT_EQ(db.readComponent("b").frequencyHz.size(), 5);
  EXPECT_EQ(builtOf(entries(changed)),
            (std::map<std::string, bool>{{"a", false}, {"b", false}, {"c", false}}));
  fs::remove_all(dir);
}

TEST(ComponentCache, DeckScenarioSimulatesBitForBitAsTheDatabaseOne) {
  const fs::path dir = test::emptyDirectory("flexdyn-cache-same");
  ASSERT_NO_FATAL_FAILURE(test::runFlexdynAll(
      {"modes " + kBeam.string() +
       " --out table1_table3_cantilever.h5 --component cantilever --nmodes 10 --interface 1 "
       "--normalize grid:41,2 -q"},
      dir));
  const std::string text = test::slurp(kSource / "data/scenarios/table3_simulate.toml");
  const std::string deckText = test::replaced(
      text, "database = \"table1_table3_cantilever.h5\"\ncomponent = \"cantilever\"",
      "deck = \"" + kBeam.string() + "\"\nnmodes = 10\ninterface = 1\nnormalize = \"grid:41,2\"");
  const auto run = [&](const std::string& t, const std::string& name) {
    solve::SimulationSetup setup = solve::buildSimulation(solve::parseScenario(t, dir / name));
    setup.options.duration = 0.1;
    return solve::simulate(*setup.system, setup.initialState, setup.options);
  };
  const solve::SimulationResult db = run(text, "table3_simulate.toml");
  const solve::SimulationResult deck = run(deckText, "table3_deck.toml");
  ASSERT_EQ(db.status, solve::SimulationStatus::Success) << db.message;
  ASSERT_EQ(deck.status, solve::SimulationStatus::Success) << deck.message;
  ASSERT_EQ(db.time, deck.time);
  ASSERT_EQ(db.states.size(), deck.states.size());
  for (std::size_t i = 0; i < db.states.size(); ++i) {
    EXPECT_EQ(db.states[i], deck.states[i]) << "t = " << db.time[i];
    EXPECT_EQ(db.snapshots[i].modalAcceleration[0].force,
              deck.snapshots[i].modalAcceleration[0].force);
    EXPECT_EQ(db.snapshots[i].modalDisplacement[0].moment,
              deck.snapshots[i].modalDisplacement[0].moment);
  }
  fs::remove_all(dir);
}

TEST(ComponentCache, SimulateSaysWhatItBuiltAndRecordsTheEntries) {
  const fs::path dir = test::emptyDirectory("flexdyn-cache-cli");
  std::string text = test::slurp(kSource / "data/scenarios/table3_simulate.toml");
  text =
      test::replaced(text, "database = \"table1_table3_cantilever.h5\"\ncomponent = \"cantilever\"",
                     "deck = \"beam.bdf\"\nnmodes = 10\ninterface = 1\nnormalize = \"grid:41,2\"");
  text = test::replaced(text, "modes = [1, 2, 3, 4, 5]", "select = { nmodes = 3 }");
  text = test::replaced(text, "duration = 2.0", "duration = 0.05");
  fs::copy_file(kBeam, dir / "beam.bdf");
  write(dir / "case.toml", text);

  const test::RunResult built = test::runFlexdyn("simulate case.toml --out r.h5 -q", dir);
  ASSERT_EQ(built.status, 0) << built.err;
  EXPECT_NE(built.err.find("cache: built appendage[1] (component beam"), std::string::npos)
      << built.err;
  const test::RunResult reused = test::runFlexdyn("simulate case.toml --out r.h5 -q", dir);
  ASSERT_EQ(reused.status, 0) << reused.err;
  EXPECT_NE(reused.err.find("cache: reused appendage[1] (component beam"), std::string::npos)
      << reused.err;

  const synth::ComponentModes c =
      synth::ModalDatabase::open(dir / "case.cache.h5").readComponent("beam");
  const auto recorded = solve::ResultsReader(dir / "r.h5").rootAttribute("cache_entries");
  ASSERT_TRUE(recorded);
  EXPECT_EQ(*recorded, "appendage[1];beam.bdf;case.cache.h5;beam;" + c.provenance.cacheKey);
  ASSERT_TRUE(c.selection);
  EXPECT_EQ(c.selection->modes.size(), 3u);
  const test::RunResult inspect = test::runFlexdyn("inspect case.cache.h5", dir);
  EXPECT_EQ(inspect.status, 0) << inspect.err;
  fs::remove_all(dir);
}

TEST(ComponentCache, SystemModesOfADeckStationEqualThoseOfItsDatabase) {
  const fs::path dir = test::emptyDirectory("flexdyn-cache-station");
  const fs::path deck = kSource / "data/decks/free_beam_40.bdf";
  ASSERT_NO_FATAL_FAILURE(test::runFlexdynAll(
      {"modes " + deck.string() + " --out beam.h5 --component beam --nmodes 12 -q"}, dir));
  const std::string units = "[units]\nlength = \"ft\"\nmass = \"slug\"\ntime = \"s\"\n"
                            "force = \"lbf\"\n\n[station]\nname = \"beam\"\nplanar = \"xy\"\n";
  write(dir / "db.toml", units + "database = \"beam.h5\"\ncomponent = \"beam\"\nmodes = \"all\"\n");
  write(dir / "deck.toml", units + "deck = \"" + deck.string() + "\"\nnmodes = 12\n");
  const test::RunResult db = test::runFlexdyn("system-modes db.toml --out db.csv", dir);
  ASSERT_EQ(db.status, 0) << db.err;
  const test::RunResult built = test::runFlexdyn("system-modes deck.toml --out deck.csv", dir);
  ASSERT_EQ(built.status, 0) << built.err;
  EXPECT_NE(built.err.find("system-modes: cache: built station (component beam"), std::string::npos)
      << built.err;
  const auto table = [&](const std::string& csv) { // without the first line, which names the file
    const std::string t = test::slurp(dir / csv);
    return t.substr(t.find('\n'));
  };
  EXPECT_EQ(table("deck.csv"), table("db.csv"));
  const test::RunResult reused = test::runFlexdyn("system-modes deck.toml", dir);
  EXPECT_NE(reused.err.find("system-modes: cache: reused station"), std::string::npos)
      << reused.err;
  fs::remove_all(dir);
}

TEST(ComponentCache, BadInputNamesTheKey) {
  const fs::path dir = test::emptyDirectory("flexdyn-cache-bad");
  const fs::path file = dir / "bad.toml";
  const std::string name = file.string();
  const std::string missing = scenario(appendage("beam", "deck = \"nowhere.bdf\"\ninterface = 1"));
  test::expectScenarioError([&] { solve::buildStructure(solve::parseScenario(missing, file)); },
                            missing, name, "appendage[1].deck", "\"nowhere.bdf\"", "no such deck");

  const std::string both = scenario(appendage(
      "beam", "deck = \"beam.bdf\"\ndatabase = \"db.h5\"\ncomponent = \"c\"\nmodes = \"all\""));
  test::expectScenarioError([&] { solve::parseScenario(both, file); }, both, name,
                            "appendage[1].database", "\"db.h5\"", "not both");

  const std::string unknown =
      scenario(appendage("beam", "deck = \"beam.bdf\"\nselect = { target = 0.9, speed = 3 }"));
  test::expectScenarioError([&] { solve::parseScenario(unknown, file); }, unknown, name,
                            "appendage[1].select.speed", "speed", "unknown key");

  const std::string twoRequests =
      scenario(appendage("beam", "deck = \"beam.bdf\"\nnmodes = 5\nfmax = 10.0"));
  test::expectScenarioError([&] { solve::parseScenario(twoRequests, file); }, twoRequests, name,
                            "appendage[1].fmax", "10.0", "at most one of nmodes, fmax, band");

  const std::string onDatabase = scenario(
      appendage("beam", "database = \"db.h5\"\ncomponent = \"c\"\nmodes = \"all\"\nnmodes = 5"));
  test::expectScenarioError([&] { solve::parseScenario(onDatabase, file); }, onDatabase, name,
                            "appendage[1].nmodes", "5\n", "goes with deck");
  fs::remove_all(dir);
}
