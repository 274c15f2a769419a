// The files a scenario reads and their digest (solve/ScenarioInputs.hpp), what a resumed sweep
// compares: a database, a deck with the file it INCLUDEs, the csv: tables of a force history, a
// hinge torque and an array drive command, and [[internal_loads]] matrices, each once; the
// digest changes when one file's content changes, and not when a file is written again with the
// same content; a file's digest, read in blocks, is the digest of its bytes.
#include "solve/ScenarioInputs.hpp"
#include "solve/ContentHash.hpp"
#include "solve/Scenario.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

using namespace flexdyn;
namespace fs = std::filesystem;

namespace {

const fs::path kSource(FLEXDYN_SOURCE_DIR);

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

/// A rigid hub with a database appendage (a csv: hinge torque) and a deck appendage, a force
/// with a csv: table, an array drive command from a table and an internal-loads matrix.
std::string scenarioText(const fs::path& deck) {
  return "[units]\nlength = \"m\"\nmass = \"kg\"\ntime = \"s\"\nforce = \"N\"\n\n"
         "[station]\nname = \"hub\"\nmass = 100.0\ninertia = [[10.0, 0.0, 0.0], [0.0, 10.0, "
         "0.0], [0.0, 0.0, 10.0]]\n\n"
         "[[appendage]]\nname = \"wing\"\ndatabase = \"wing.h5\"\ncomponent = \"wing\"\nmodes = "
         "\"all\"\n"
         "attach_point = [1.0, 0.0, 0.0]\nhinge_axes = [[0.0, 0.0, 1.0]]\n"
         "hinge_torque = [\"csv:torque.csv\"]\n\n"
         "[[appendage]]\nname = \"boom\"\ndeck = \"" +
         deck.string() +
         "\"\nnmodes = 3\ninterface = 1\nattach_point = [-1.0, 0.0, 0.0]\n\n"
         "[[force]]\npoint = [0.0, 0.0, 0.0]\nforce = [1.0, 0.0, 0.0]\n"
         "history = \"step:1 + csv:push.csv@0.5 + csv:./push.csv@0.7\"\n\n"
         "[[internal_loads]]\nname = \"strut\"\nla = \"la.csv\"\n\n"
         "[[control.array_drive]]\nname = \"drive\"\nappendage = \"wing\"\naxis = 1\n"
         "type = \"continuous\"\ncommand = \"csv:cmd.csv\"\nA = 100.0\nK_B = 10.0\nT_F = 0.5\n"
         "T_M = 0.1\nG = 10.0\nK_G = 10.0\n\n"
         "[simulation]\nduration = 1.0\noutput_interval = 0.1\n";
}

} // namespace

TEST(ScenarioInputs, ListsEveryFileTheScenarioReadsOnce) {
  const fs::path dir = test::emptyDirectory("flexdyn-scenario-inputs");
  const fs::path deck = kSource / "data/decks/cantilever_beam_free.bdf"; // INCLUDEs a .inc
  for (const char* f : {"torque.csv", "push.csv", "cmd.csv"}) write(dir / f, "0,0\n1,1\n");
  const solve::Scenario s = solve::parseScenario(scenarioText(deck), dir / "case.toml");
  const std::vector<fs::path> files = solve::scenarioInputFiles(s);
  const std::vector<fs::path> expected = {
      (kSource / "data/decks/cantilever_beam_free.bdf").lexically_normal(),
      (kSource / "data/decks/include/cantilever_beam_mat1.inc").lexically_normal(),
      dir / "cmd.csv",
      dir / "la.csv",
      dir / "push.csv",
      dir / "torque.csv",
      dir / "wing.h5"};
  std::vector<fs::path> sorted = expected;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(files, sorted);
  fs::remove_all(dir);
}

TEST(ScenarioInputs, DigestChangesWhenAFilesContentChanges) {
  const fs::path dir = test::emptyDirectory("flexdyn-scenario-digest");
  const fs::path deck = dir / "boom.bdf";
  write(deck, "INCLUDE 'boom.inc'\n");
  write(dir / "boom.inc", "GRID,1,,0.,0.,0.\n");
  for (const char* f : {"wing.h5", "torque.csv", "push.csv", "la.csv", "cmd.csv"})
    write(dir / f, "0,0\n1,1\n");
  const solve::Scenario s = solve::parseScenario(scenarioText(deck), dir / "case.toml");
  const std::string first = solve::ScenarioInputDigest{}(s);
  EXPECT_EQ(first.rfind("fnv1a64:", 0), 0u) << first;
  EXPECT_EQ(solve::ScenarioInputDigest{}(s), first);
  write(dir / "push.csv", "0,0\n1,1\n"); // written again, the same bytes
  EXPECT_EQ(solve::ScenarioInputDigest{}(s), first);

  // Each file in turn: a changed byte changes the digest, and putting it back restores it.
  for (const char* f : {"boom.inc", "wing.h5", "torque.csv", "push.csv", "la.csv", "cmd.csv"}) {
    std::ifstream in(dir / f, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    in.close();
    write(dir / f, text + "#\n");
    EXPECT_NE(solve::ScenarioInputDigest{}(s), first) << f;
    write(dir / f, text);
    EXPECT_EQ(solve::ScenarioInputDigest{}(s), first) << f;
  }
  fs::remove(dir / "wing.h5"); // a missing file counts too
  EXPECT_NE(solve::ScenarioInputDigest{}(s), first);
  fs::remove_all(dir);
}

TEST(ScenarioInputs, FileDigestIsTheTextDigestOfItsBytes) {
  // FNV-1a 64 reference values (the published test vectors): "" and "a".
  EXPECT_EQ(solve::fnv1a64(""), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(solve::fnv1a64("a"), "fnv1a64:af63dc4c8601ec8c");
  const fs::path dir = test::emptyDirectory("flexdyn-file-digest");
  std::string bytes;
  for (int i = 0; i < 200000; ++i)
    bytes += static_cast<char>((i * 7919) % 256); // over three 64 KiB blocks
  write(dir / "big.bin", bytes);
  write(dir / "empty.bin", "");
  EXPECT_EQ(solve::fnv1a64File(dir / "big.bin"), solve::fnv1a64(bytes));
  EXPECT_EQ(solve::fnv1a64File(dir / "empty.bin"), solve::fnv1a64(""));
  EXPECT_FALSE(solve::fnv1a64File(dir / "none.bin"));
  fs::remove_all(dir);
}
