#pragma once
// A content hash for keys that say whether an input changed (the component cache's entries, a
// sweep's base scenario and sweep file): FNV-1a, 64 bits, over the bytes of a text. Not a
// cryptographic hash: it tells changed inputs apart, it does not guard against forgery.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace flexdyn::solve {

/// "fnv1a64:<16 lower-case hex digits>" of `text`.
std::string fnv1a64(std::string_view text);
/// The same of a file's bytes, read in blocks (a large database is not held in memory);
/// nullopt when the file cannot be read.
std::optional<std::string> fnv1a64File(const std::filesystem::path& file);

} // namespace flexdyn::solve
