#pragma once
// Thin checked layer over the HDF5 C API: RAII handles, errors turned into DatabaseError with
// HDF5's error stack, row-major datasets and scalar attributes. Internal to flexdyn_synth.

#include "synth/ModalDatabase.hpp"

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace flexdyn::synth::detail {

/// File and object path an HDF5 call acts on, for messages.
struct Where {
  std::string file;
  std::string object;
};

/// The current HDF5 error stack as text (one frame per line, innermost last); clears it.
std::string takeErrorStack();

/// Throws E with `what`, the location and the pending HDF5 error stack.
template <class E = DatabaseError>
[[noreturn]] void fail(const Where& at, const std::string& what) {
  throw E(at.file, at.object, what, takeErrorStack());
}

/// HDF5 calls return a negative value on failure.
template <class T> T check(T rc, const Where& at, const std::string& what) {
  if (rc < 0) fail(at, what);
  return rc;
}

/// Disables HDF5's automatic error printing while alive; restores the previous handler.
class QuietErrors {
public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// Owns one HDF5 identifier and releases it with the matching close function.
class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&&) = delete;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();

  hid_t get() const { return id_; }
  /// Closes now and reports a failure (a file close flushes, so this is where writes can fail).
  void close(const Where& at);

private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// An open file, group or dataset with its location.
struct Object {
  Handle h;
  Where at;
  hid_t id() const { return h.get(); }
};

/// Opens an existing file read-only.
Object openReadOnly(const std::string& path);
/// A new file held in memory only (core driver, no backing store): HDF5 does no disk I/O for
/// it, so it can always be closed cleanly. `label` names it in messages.
Object createInMemoryFile(const std::string& label);
/// The complete file image of an in-memory file (a valid HDF5 file), after a flush.
std::vector<unsigned char> fileImage(const Object& file);
/// Flushes and closes; throws if either fails.
void closeFile(Object& file);

bool hasLink(const Object& parent, const std::string& name);
/// Link names of a group, sorted by name.
std::vector<std::string> linkNames(const Object& group);
/// Opens a group or dataset; FormatError if it does not exist.
Object openChild(const Object& parent, const std::string& name);
Object createGroup(const Object& parent, const std::string& name);
/// Deep copy of parent/name in `from` to the same name below `to`.
void copyChild(const Object& from, const std::string& name, const Object& to);
/// Copies every attribute of `from` onto `to` (any type, including variable-length strings).
void copyAttributes(const Object& from, const Object& to);

/// Row-major array as read from a dataset; dims empty for a scalar.
template <class T> struct Array {
  std::vector<hsize_t> dims;
  std::vector<T> values;
  Where at; // the dataset, for messages
};

/// Writes a row-major dataset (dims empty: scalar) with an optional `units` attribute.
void writeDataset(const Object& parent, const std::string& name, const double* data,
                  const std::vector<hsize_t>& dims, const std::string& units = "");
void writeDataset(const Object& parent, const std::string& name, const std::int64_t* data,
                  const std::vector<hsize_t>& dims, const std::string& units = "");
/// Reads a whole dataset; FormatError if missing or of the wrong type class.
Array<double> readDoubles(const Object& parent, const std::string& name);
Array<std::int64_t> readInts(const Object& parent, const std::string& name);

/// Writes a row-major dataset chunked (chunks of at most 1 MiB) with HDF5's Fletcher32 checksum
/// filter, so a corrupted byte fails the read; a scalar or empty dataset is written plainly.
void writeChecksummedDataset(const Object& parent, const std::string& name, const double* data,
                             const std::vector<hsize_t>& dims, const std::string& units = "");
void writeChecksummedDataset(const Object& parent, const std::string& name,
                             const std::int64_t* data, const std::vector<hsize_t>& dims,
                             const std::string& units = "");
/// Reads a whole dataset that must convert to float64 (int64) without loss: IEEE floats of at
/// most 8 bytes (signed integers of at most 8 bytes, unsigned of at most 4), any byte order.
/// FormatError naming the dtype otherwise, for a dataset with no stored data, and "checksum
/// mismatch" when the Fletcher32 filter finds the stored bytes changed.
Array<double> readFloat64(const Object& parent, const std::string& name);
Array<std::int64_t> readInt64(const Object& parent, const std::string& name);
/// numpy's name for an HDF5 datatype, for messages: float64, int32, uint64, string, compound, ...
std::string dtypeName(hid_t type);

/// Datasets below a group: how many carry the Fletcher32 filter and how many do not.
struct ChecksumSurvey {
  int checksummed = 0, plain = 0;
};
/// Reads every dataset below `group` that carries Fletcher32 (FormatError "checksum mismatch"
/// naming the first corrupt one) and counts those that do not.
ChecksumSurvey verifyChecksums(const Object& group);

/// Scalar attributes. Strings are fixed-length, null-terminated, ASCII (UTF-8 if not ASCII).
void writeAttribute(const Object& obj, const std::string& name, const std::string& value);
void writeAttribute(const Object& obj, const std::string& name, double value);
void writeAttribute(const Object& obj, const std::string& name, std::int64_t value);
bool hasAttribute(const Object& obj, const std::string& name);
/// Reads fixed- or variable-length strings; FormatError if missing or not a scalar string.
std::string readStringAttribute(const Object& obj, const std::string& name);
double readDoubleAttribute(const Object& obj, const std::string& name);
std::int64_t readIntAttribute(const Object& obj, const std::string& name);

/// "major.minor.release" of the HDF5 library in use.
std::string libraryVersion();

} // namespace flexdyn::synth::detail
