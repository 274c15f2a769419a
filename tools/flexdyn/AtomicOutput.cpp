#include "AtomicOutput.hpp"

#include <fstream>
#include <random>
#include <stdexcept>
#include <system_error>

namespace flexdyn::cli {

namespace fs = std::filesystem;

void writeAtomically(const fs::path& target,
                     const std::function<void(const fs::path& tmp)>& write) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(dir))
    throw std::runtime_error(target.string() + ": directory " + dir.string() + " does not exist");
  std::random_device rd;
  const fs::path tmp =
      dir / ("." + target.filename().string() + ".tmp-" + std::to_string(rd() % 1000000));
  try {
    write(tmp);
    std::error_code ec;
    if (fs::is_directory(target)) { // a directory output: swap it out, then drop the old one
      const fs::path old = tmp.string() + ".old";
      fs::rename(target, old);
      fs::rename(tmp, target, ec);
      if (ec)
        fs::rename(old, target);
      else
        fs::remove_all(old);
    } else {
      fs::rename(tmp, target, ec);
    }
    if (ec)
      throw std::runtime_error(target.string() + ": cannot rename into place: " + ec.message());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

void writeTextAtomically(const fs::path& target, const std::string& text) {
  writeAtomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error(target.string() + ": cannot write");
  });
}

} // namespace flexdyn::cli
