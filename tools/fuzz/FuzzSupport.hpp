#pragma once
// What the fuzz targets (tools/fuzz/targets/*.cpp) share: a scratch directory for the files a
// reader opens, and the decoding of fuzz bytes into the values a writer is given.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace flexdyn::fuzz {

/// This process's own directory under the temporary directory, made on first use, removed at
/// exit (so that two fuzzers running at once never share a file).
inline const std::filesystem::path& scratchDirectory() {
  struct Scratch {
    std::filesystem::path path;
    Scratch() {
      std::string name = (std::filesystem::temp_directory_path() / "flexdyn-fuzz-XXXXXX").string();
      if (!mkdtemp(name.data())) std::abort();
      path = name;
    }
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Scratch scratch;
  return scratch.path;
}

/// A finding that is not a crash: a wrong result. Prints `what` and aborts, which libFuzzer
/// reports with the input.
inline void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz check failed: %s\n", what);
  std::abort();
}

inline void writeFile(const std::filesystem::path& file, std::string_view text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

/// The fuzz input as text, split at the first 0x01 byte: the part after it is written to
/// `second` (empty without the byte), the part before it is returned.
inline std::string_view splitInput(const std::uint8_t* data, size_t size,
                                   const std::filesystem::path& second) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const size_t at = all.find('\x01');
  writeFile(second, at == std::string_view::npos ? std::string_view() : all.substr(at + 1));
  return all.substr(0, at);
}

/// The same, with the part before the byte written to `first`: the input as two files in the
/// scratch directory. Returns the path of `first`.
inline std::filesystem::path writeInputFiles(const std::uint8_t* data, size_t size,
                                             const std::string& first, const std::string& second) {
  const std::filesystem::path path = scratchDirectory() / first;
  writeFile(path, splitInput(data, size, scratchDirectory() / second));
  return path;
}

/// Fuzz bytes consumed from the front; past the end every value is 0 (or empty).
class ByteReader {
public:
  ByteReader(const std::uint8_t* data, size_t size) : data_(data), size_(size) {}

  bool empty() const { return size_ == 0; }

  std::uint8_t byte() {
    if (size_ == 0) return 0;
    --size_;
    return *data_++;
  }
  /// 0 .. n-1.
  unsigned below(unsigned n) { return byte() % n; }

  /// Eight bytes as they are: any double, NaN, infinities and subnormals included.
  double rawDouble() {
    const std::uint64_t bits = raw64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  std::int64_t rawInt64() { return static_cast<std::int64_t>(raw64()); }

  /// A string of up to `maxLength` bytes, its length first.
  std::string string(unsigned maxLength) {
    std::string s(below(maxLength + 1), '\0');
    for (char& c : s) c = static_cast<char>(byte());
    return s;
  }

private:
  std::uint64_t raw64() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = bits << 8 | byte();
    return bits;
  }

  const std::uint8_t* data_;
  size_t size_;
};

} // namespace flexdyn::fuzz
