// Fuzzes the scenario reader (solve/Scenario.hpp: readScenario, the TOML syntax, types, values
// and unknown keys of every section, the force histories they name) through a scenario file.
// The input is split at the first 0x01 byte: the scenario before it, after it the file
// table.csv beside it, for `"csv:table.csv"` force histories. Bad input must throw
// solve::ScenarioError.
#include "tools/fuzz/FuzzSupport.hpp"

#include "solve/Scenario.hpp"

namespace {

constexpr size_t kMaxInput = 64 * 1024;

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace flexdyn;
  if (size > kMaxInput) return -1;
  const std::filesystem::path file =
      fuzz::writeInputFiles(data, size, "scenario.toml", "table.csv");
  try {
    solve::readScenario(file);
  } catch (const solve::ScenarioError&) {
  }
  return 0;
}
