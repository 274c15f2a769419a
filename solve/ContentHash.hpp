#pragma once
// A content hash for keys that say whether an input changed (the component cache's entries, a
// sweep's base scenario and sweep file): FNV-1a, 64 bits, over the bytes of a text. Not a
// cryptographic hash: it tells changed inputs apart, it does not guard against forgery.

#include <string>
#include <string_view>

namespace flexdyn::solve {

/// "fnv1a64:<16 lower-case hex digits>" of `text`.
std::string fnv1a64(std::string_view text);

} // namespace flexdyn::solve
