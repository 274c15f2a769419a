// tools/fuzz/fuzz_inputs.py through the built binary (docs/validation.md "Bad-input fuzzing"):
// mutated copies of the shipped decks and scenarios through modes, transient and simulate, and
// not one crash, output left behind by a failed run, error that names no file, or printed NaN.
// Seeds 3 and 4 are the runs that found a transient error without its deck and the NaN of a
// spring of zero rate (both fixed); they keep those inputs and 398 others in the suite.
#include "RunFlexdyn.hpp"

#include <gtest/gtest.h>

namespace fs = std::filesystem;
using flexdyn::test::runCommand;

TEST(FuzzInputs, MutatedDecksAndScenariosGetCleanErrors) {
  const fs::path dir = flexdyn::test::emptyDirectory("flexdyn-fuzz");
  for (const char* seed : {"3", "4"}) {
    const flexdyn::test::RunResult r = runCommand(
        "python3 '" FLEXDYN_SOURCE_DIR "/tools/fuzz/fuzz_inputs.py' --flexdyn '" FLEXDYN_BINARY
        "' --count 200 --seed " +
            std::string(seed) + " --work '" + (dir / "work").string() + "'",
        dir);
    EXPECT_EQ(r.status, 0) << "seed " << seed << "\n" << r.out << r.err;
    EXPECT_NE(r.out.find("200 cases"), std::string::npos) << r.out << r.err;
    EXPECT_NE(r.out.find(": 0 problems"), std::string::npos) << r.out;
  }
  fs::remove_all(dir);
}
