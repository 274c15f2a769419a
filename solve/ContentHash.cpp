#include "solve/ContentHash.hpp"

#include <cstdint>
#include <cstdio>

namespace flexdyn::solve {

std::string fnv1a64(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull; // offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull; // FNV prime
  }
  char b[32];
  std::snprintf(b, sizeof b, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return b;
}

} // namespace flexdyn::solve
