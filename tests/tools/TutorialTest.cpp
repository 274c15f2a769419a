// docs/tutorial.md as written: its ```sh blocks run in order in one shell in an empty folder,
// each file it tells the reader to save (a block after `<!-- file: NAME -->`) written where the
// reader is, `flexdyn` on PATH (this build's) and `src` the source tree, as the tutorial says;
// then the outputs it names are there and the numbers its text quotes are what the commands
// printed.
#include "tests/tools/RunFlexdyn.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

/// The tutorial as one bash script: its sh blocks, and its files as here-documents, each
/// announced on stderr with its line in the tutorial.
std::string tutorialScript(const fs::path& md) {
  std::ifstream in(md);
  std::string script = "set -euo pipefail\n", line, file;
  enum { Text, Shell, File } state = Text;
  for (int n = 1; std::getline(in, line); ++n) {
    if (state == Text) {
      if (line.rfind("<!-- file: ", 0) == 0) {
        file = line.substr(11, line.find(" -->") - 11);
      } else if (line == "```sh") {
        state = Shell;
        script += "echo '== tutorial.md:" + std::to_string(n) + "' >&2\n";
      } else if (line.rfind("```", 0) == 0 && line.size() > 3 && !file.empty()) {
        state = File;
        script += "cat > '" + file + "' <<'TUTORIAL_EOF'\n";
      }
      continue;
    }
    if (line == "```") {
      if (state == File) script += "TUTORIAL_EOF\n";
      state = Text;
      file.clear();
      continue;
    }
    script += line + "\n";
  }
  EXPECT_EQ(state, Text) << "an unclosed block in " << md;
  return script;
}

} // namespace

TEST(Tutorial, EveryCommandWorksAsWritten) {
  const fs::path dir = flexdyn::test::emptyDirectory("flexdyn-tutorial");
  const fs::path src(FLEXDYN_SOURCE_DIR);
  const std::string script = tutorialScript(src / "docs/tutorial.md");
  ASSERT_NE(script.find("flexdyn run"), std::string::npos);
  std::ofstream(dir / "tutorial.sh") << script;
  const fs::path bin = fs::path(FLEXDYN_BINARY).parent_path();
  const flexdyn::test::RunResult r = flexdyn::test::runCommand(
      "PATH='" + bin.string() + "':\"$PATH\" src='" + src.string() + "' bash tutorial.sh", dir);
  ASSERT_EQ(r.status, 0) << r.err.substr(r.err.size() > 3000 ? r.err.size() - 3000 : 0);
  const fs::path t = dir / "tutorial";
  for (const char* output :
       {"decks/core.bdf", "decks/wing.bdf", "wing.h5", "docking.cache.h5", "docking.h5",
        "docking_listing.txt", "plots/loads_array_1.png", "docking.html", "docking.run/docking.h5",
        "docking.run/docking.html", "station_docking_campaign.run/station_docking_campaign.html",
        "sweep/sweep.csv", "sweep/envelope.csv", "sweep/sweep.html"})
    EXPECT_TRUE(fs::is_regular_file(t / output)) << output;
  // The numbers its text quotes: the wing's weight (summary), the seven modes select keeps,
  // the moment y as the largest of array_1's loads (peaks), and the cache reused by run.
  for (const char* said : {"2.930000E+03", "selection: mpf y,z, target 0.5, achieved 0.522297; "
                                           "7 modes: 2 3 42 43 83 84 95"})
    EXPECT_NE(r.out.find(said), std::string::npos) << said;
  const auto peakOf = [&](const std::string& row) {
    const auto at = r.out.find(row);
    EXPECT_NE(at, std::string::npos) << row;
    std::istringstream in(r.out.substr(at + row.size()));
    double v = 0;
    in >> v;
    return v;
  };
  const double my = peakOf("/loads/array_1/modal_acceleration/moment  y");
  for (const char* c : {"x", "z"})
    EXPECT_GT(my, peakOf(std::string("/loads/array_1/modal_acceleration/moment  ") + c)) << c;
  EXPECT_NE(r.err.find("flexdyn run: cache: reused appendage[1] (component array_1"),
            std::string::npos);
  // The sweep's four cases ran.
  const std::string table = flexdyn::test::slurp(t / "sweep/sweep.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5) << table;
  EXPECT_EQ(table.find(",failed,"), std::string::npos) << table;
  fs::remove_all(dir);
}
