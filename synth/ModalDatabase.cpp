#include "synth/ModalDatabase.hpp"

#include "synth/detail/ComponentIo.hpp"
#include "synth/detail/Hdf5.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <functional>
#include <optional>
#include <random>
#include <unistd.h>
#include <utility>

namespace flexdyn::synth {
namespace {

namespace fs = std::filesystem;
using namespace detail;

std::string composeWhat(const std::string& file, const std::string& object,
                        const std::string& message, const std::string& stack) {
  std::string s;
  if (!file.empty()) s += file + ": ";
  if (!object.empty()) s += object + ": ";
  s += message;
  if (!stack.empty()) s += "\nHDF5 error stack:\n" + stack;
  return s;
}

std::string describe(const Units& u) {
  return "length=" + u.length + ", mass=" + u.mass + ", time=" + u.time + ", force=" + u.force;
}

void requireNamed(const Units& u, const std::string& file) {
  if (u.length.empty() || u.mass.empty() || u.time.empty() || u.force.empty())
    throw UnitsMismatchError(file, "/", "units must all be named (" + describe(u) + ")");
}

/// Opens `path` read-only after checking it is an HDF5 file at all.
Object openHdf5(const fs::path& path) {
  const Where at{path.string(), "/"};
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw DatabaseError(at.file, "", "no such file");
  if (fs::file_size(path, ec) == 0 && !ec)
    throw FormatError(at.file, "", "the file is empty, so not a flexdyn modal database");
  if (check(H5Fis_hdf5(at.file.c_str()), at, "cannot inspect the file") == 0)
    throw FormatError(at.file, "", "not an HDF5 file, so not a flexdyn modal database");
  try {
    return openReadOnly(at.file);
  } catch (const DatabaseError& e) {
    // HDF5 checks the end of file its superblock records against the file's size.
    const std::string& stack = e.hdf5Stack();
    const auto p = stack.find("truncated file");
    if (p == std::string::npos) throw;
    const std::string detail = stack.substr(p, stack.find(" [", p) - p);
    throw FormatError(at.file, "/",
                      "the file is truncated: it ends before the end its HDF5 superblock records "
                      "(" +
                          detail + "); copy it again from its source",
                      stack);
  }
}

/// Checks the root's format and schema_version and returns its units.
Units readRoot(const Object& root) {
  if (!hasAttribute(root, "format"))
    fail<FormatError>(root.at, "not a flexdyn modal database (no root attribute 'format')");
  const std::string format = readStringAttribute(root, "format");
  if (format != ModalDatabase::kFormat)
    fail<FormatError>(root.at, "not a flexdyn modal database (format is '" + format +
                                   "', expected '" + ModalDatabase::kFormat + "')");
  if (!hasAttribute(root, "schema_version"))
    fail<FormatError>({root.at.file, "/ @schema_version"},
                      "attribute is missing (a flexdyn modal database has an int64 "
                      "schema_version)");
  const std::int64_t version = readIntAttribute(root, "schema_version");
  if (version > ModalDatabase::kSchemaVersion)
    fail<FormatError>(root.at, "schema_version " + std::to_string(version) +
                                   " is newer than this flexdyn reads (" +
                                   std::to_string(ModalDatabase::kSchemaVersion) +
                                   "); use a newer flexdyn");
  if (version < 1)
    fail<FormatError>(root.at, "invalid schema_version " + std::to_string(version) +
                                   " (versions start at 1)");
  return {readStringAttribute(root, "units_length"), readStringAttribute(root, "units_mass"),
          readStringAttribute(root, "units_time"), readStringAttribute(root, "units_force")};
}

void syncPath(const fs::path& p, int flags, const std::string& what) {
  const int fd = ::open(p.c_str(), flags);
  if (fd < 0) throw DatabaseError(p.string(), "", what + ": " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw DatabaseError(p.string(), "", what + ": " + std::strerror(err));
}

/// Creates ".<target>.tmp-<random>" exclusively in the target's directory (same file system,
/// so the final rename is atomic) and returns its descriptor.
int createTemporary(const fs::path& target, fs::path& tmp) {
  std::random_device rd;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  for (;;) {
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%08x%08x", rd(), rd());
    tmp = dir / ("." + target.filename().string() + ".tmp-" + suffix);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST)
      throw DatabaseError(tmp.string(), "", std::string("cannot create: ") + std::strerror(errno));
  }
}

void writeAll(int fd, const std::vector<unsigned char>& bytes, const fs::path& p) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw DatabaseError(p.string(), "", std::string("cannot write: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

/// Builds the new file with `fill`, writes it to a temporary beside `target`, syncs it and
/// renames it over `target`. On any failure the temporary is removed and `target` untouched.
/// HDF5 assembles the file in memory: HDF5 1.10 cannot cleanly close a file whose flush hit
/// an I/O error (it crashes at exit), so all disk I/O is the checked POSIX calls here.
void writeAtomically(const fs::path& target, const std::function<void(const Object&)>& fill,
                     std::optional<fs::perms> perms) {
  std::vector<unsigned char> image;
  {
    Object file = createInMemoryFile(target.string());
    fill(file);
    image = fileImage(file);
    closeFile(file);
  }
  fs::path tmp;
  struct RemoveOnFailure {
    const fs::path& p;
    int fd = -1;
    bool armed = true;
    ~RemoveOnFailure() {
      if (fd >= 0) ::close(fd);
      std::error_code ec;
      if (armed) fs::remove(p, ec);
    }
  } guard{tmp};
  guard.fd = createTemporary(target, tmp);
  writeAll(guard.fd, image, tmp);
  if (::fsync(guard.fd) != 0)
    throw DatabaseError(tmp.string(), "", std::string("cannot sync: ") + std::strerror(errno));
  const int fd = std::exchange(guard.fd, -1);
  if (::close(fd) != 0)
    throw DatabaseError(tmp.string(), "", std::string("cannot close: ") + std::strerror(errno));
  if (perms) {
    std::error_code ec;
    fs::permissions(tmp, *perms, ec);
    if (ec) throw DatabaseError(tmp.string(), "", "cannot set permissions: " + ec.message());
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0)
    throw DatabaseError(target.string(), "",
                        "cannot rename " + tmp.string() + " over it: " + std::strerror(errno));
  guard.armed = false;
  syncPath(tmp.parent_path(), O_RDONLY | O_DIRECTORY,
           "the database was replaced but its directory could not be synced");
}

} // namespace

DatabaseError::DatabaseError(const std::string& file, const std::string& object,
                             const std::string& message, const std::string& hdf5Stack)
    : std::runtime_error(composeWhat(file, object, message, hdf5Stack)), file_(file),
      object_(object), message_(message), stack_(hdf5Stack) {}

ModalDatabase::ModalDatabase(fs::path path, Units units)
    : path_(std::move(path)), units_(std::move(units)) {}

ModalDatabase ModalDatabase::open(const fs::path& path) {
  const QuietErrors quiet;
  const Object root = openHdf5(path);
  return ModalDatabase(path, readRoot(root));
}

ModalDatabase ModalDatabase::create(const fs::path& path, const Units& units) {
  const QuietErrors quiet;
  requireNamed(units, path.string());
  std::error_code ec;
  if (fs::exists(path, ec)) throw DatabaseError(path.string(), "", "already exists");
  writeAtomically(
      path,
      [&](const Object& root) {
        writeAttribute(root, "format", std::string(kFormat));
        writeAttribute(root, "schema_version", std::int64_t{kSchemaVersion});
        writeAttribute(root, "units_length", units.length);
        writeAttribute(root, "units_mass", units.mass);
        writeAttribute(root, "units_time", units.time);
        writeAttribute(root, "units_force", units.force);
        Object components = createGroup(root, "components");
        components.h.close(components.at);
      },
      std::nullopt);
  return ModalDatabase(path, units);
}

ModalDatabase ModalDatabase::openOrCreate(const fs::path& path, const Units& units) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return create(path, units);
  ModalDatabase db = open(path);
  if (db.units() != units)
    throw UnitsMismatchError(path.string(), "/",
                             "the database is in " + describe(db.units()) + ", not " +
                                 describe(units));
  return db;
}

std::vector<std::string> ModalDatabase::listComponents() const {
  const QuietErrors quiet;
  const Object root = openHdf5(path_);
  readRoot(root);
  if (!hasLink(root, "components")) return {};
  return linkNames(openChild(root, "components"));
}

bool ModalDatabase::hasComponent(const std::string& name) const {
  const auto names = listComponents();
  return std::find(names.begin(), names.end(), name) != names.end();
}

ComponentModes ModalDatabase::readComponent(const std::string& name) const {
  const QuietErrors quiet;
  const Object root = openHdf5(path_);
  const Units units = readRoot(root);
  const bool present = !name.empty() && name.find('/') == std::string::npos &&
                       hasLink(root, "components") && hasLink(openChild(root, "components"), name);
  if (!present) {
    std::string known;
    for (const std::string& n : listComponents()) known += (known.empty() ? "" : ", ") + n;
    throw ComponentError(
        path_.string(), "/components/" + name,
        "no such component (the database has: " + (known.empty() ? "none" : known) + ")");
  }
  return readComponentGroup(openChild(openChild(root, "components"), name), name, units);
}

void ModalDatabase::writeComponent(const ComponentModes& c) {
  const QuietErrors quiet;
  const std::string file = path_.string();
  validate(c, file);
  if (c.units != units_)
    throw UnitsMismatchError(file, "/components/" + c.name,
                             "the component is in " + describe(c.units) +
                                 " but the database is in " + describe(units_));
  const Object old = openHdf5(path_);
  const Units onFile = readRoot(old);
  if (onFile != units_)
    throw UnitsMismatchError(file, "/",
                             "the file is now in " + describe(onFile) + ", not " +
                                 describe(units_) + " as when it was opened");
  std::error_code ec;
  const fs::perms perms = fs::status(path_, ec).permissions();
  if (ec) throw DatabaseError(file, "", "cannot read permissions: " + ec.message());

  // Rebuild rather than edit in place: HDF5 does not reclaim the space of a deleted component,
  // and a copy keeps every other object (and root attribute) exactly as it was.
  writeAtomically(
      path_,
      [&](const Object& root) {
        copyAttributes(old, root);
        for (const std::string& name : linkNames(old))
          if (name != "components") copyChild(old, name, root);
        Object components = createGroup(root, "components");
        if (hasLink(old, "components")) {
          const Object from = openChild(old, "components");
          copyAttributes(from, components);
          for (const std::string& name : linkNames(from))
            if (name != c.name) copyChild(from, name, components);
        }
        writeComponentGroup(components, c);
        components.h.close(components.at);
      },
      perms);
}

} // namespace flexdyn::synth
