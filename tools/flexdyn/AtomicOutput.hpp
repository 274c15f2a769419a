#pragma once
// Outputs are written beside their target under a temporary name and renamed into place, so
// a failed run never leaves a half-written or clobbered result.

#include <filesystem>
#include <functional>
#include <string>

namespace flexdyn::cli {

/// Calls `write(tmp)` with a temporary path in the target's directory, then renames tmp over
/// `target`. On any exception the temporary is removed and the target is untouched.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& tmp)>& write);

/// `text` written to `target` so (std::runtime_error "<target>: cannot write" when it fails).
void writeTextAtomically(const std::filesystem::path& target, const std::string& text);

} // namespace flexdyn::cli
