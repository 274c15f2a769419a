#include "solve/ContentHash.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>

namespace flexdyn::solve {

namespace {

constexpr std::uint64_t kOffsetBasis = 14695981039346656037ull;

std::uint64_t step(std::uint64_t h, std::string_view bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull; // FNV prime
  }
  return h;
}

std::string text(std::uint64_t h) {
  char b[32];
  std::snprintf(b, sizeof b, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return b;
}

} // namespace

std::string fnv1a64(std::string_view bytes) {
  return text(step(kOffsetBasis, bytes));
}

std::optional<std::string> fnv1a64File(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::uint64_t h = kOffsetBasis;
  std::array<char, 1 << 16> block;
  while (in.read(block.data(), block.size()) || in.gcount() > 0)
    h = step(h, std::string_view(block.data(), static_cast<std::size_t>(in.gcount())));
  if (in.bad()) return std::nullopt;
  return text(h);
}

} // namespace flexdyn::solve
