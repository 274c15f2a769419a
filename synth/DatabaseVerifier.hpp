#pragma once
// Every check of a modal database on demand (flexdyn inspect --verify): those every read runs,
// and the expensive ones only this runs (docs/schema.md "Validation").

#include <filesystem>
#include <string>
#include <vector>

namespace flexdyn::synth {

/// One check of one component ("" for the file as a whole): what was checked, the measured
/// value (or what is wrong), the tolerance ("-" if there is none) and whether it passed.
struct VerifyCheck {
  std::string component;
  std::string check;
  std::string measured;
  std::string tolerance;
  bool ok = false;
};

/// Runs the checks on every component of the database at `path`. A bad file is not an
/// exception: it is a failed check whose `measured` names the object and the problem.
std::vector<VerifyCheck> verifyDatabase(const std::filesystem::path& path);

} // namespace flexdyn::synth
