#include "synth/detail/Hdf5.hpp"

#include <algorithm>
#include <cstring>

namespace flexdyn::synth::detail {
namespace {

std::string childPath(const Where& parent, const std::string& name) {
  return parent.object == "/" ? "/" + name : parent.object + "/" + name;
}

Where childWhere(const Object& parent, const std::string& name) {
  return {parent.at.file, childPath(parent.at, name)};
}

std::string message(hid_t id) {
  char buf[256] = {0};
  H5E_type_t type;
  if (H5Eget_msg(id, &type, buf, sizeof buf) < 0) return "?";
  return buf;
}

herr_t appendFrame(unsigned n, const H5E_error2_t* e, void* client) {
  auto& out = *static_cast<std::string*>(client);
  out += "  #" + std::to_string(n) + " " + (e->file_name ? e->file_name : "?") + ":" +
         std::to_string(e->line) + " " + (e->func_name ? e->func_name : "?") +
         "(): " + (e->desc ? e->desc : "") + " [" + message(e->maj_num) + " / " +
         message(e->min_num) + "]\n";
  return 0;
}

Handle makeScalarSpace(const Where& at) {
  return Handle(check(H5Screate(H5S_SCALAR), at, "cannot create a scalar dataspace"), H5Sclose);
}

/// Fixed-length, null-terminated string type for `s` (ASCII unless it has non-ASCII bytes).
Handle makeStringType(const std::string& s, const Where& at) {
  Handle t(check(H5Tcopy(H5T_C_S1), at, "cannot copy the string type"), H5Tclose);
  check(H5Tset_size(t.get(), s.size() + 1), at, "cannot size the string type");
  check(H5Tset_strpad(t.get(), H5T_STR_NULLTERM), at, "cannot set string padding");
  const bool ascii =
      std::all_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
  check(H5Tset_cset(t.get(), ascii ? H5T_CSET_ASCII : H5T_CSET_UTF8), at,
        "cannot set the string character set");
  return t;
}

hsize_t elementCount(const std::vector<hsize_t>& dims) {
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  return count;
}

/// Chunk dimensions of at most kChunkBytes (trailing dimensions kept whole while they fit).
std::vector<hsize_t> chunkDims(const std::vector<hsize_t>& dims, std::size_t elementSize) {
  constexpr hsize_t kChunkBytes = hsize_t{1} << 20;
  std::vector<hsize_t> chunk = dims;
  for (std::size_t k = 0; k < chunk.size(); ++k) {
    hsize_t rest = elementSize; // bytes of one index of dimension k
    for (std::size_t m = k + 1; m < chunk.size(); ++m) rest *= chunk[m];
    chunk[k] = std::clamp<hsize_t>(kChunkBytes / rest, 1, dims[k]);
    if (rest <= kChunkBytes) break; // else keep one index here and shrink the next dimension
  }
  return chunk;
}

/// A dataset creation list with Fletcher32 over chunks, or H5P_DEFAULT's contiguous layout for
/// a scalar or empty dataset (nothing to protect, and HDF5 cannot chunk it).
Handle checksummedLayout(const std::vector<hsize_t>& dims, std::size_t elementSize,
                         const Where& at) {
  Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), at, "cannot create a dataset creation list"),
              H5Pclose);
  if (dims.empty() || elementCount(dims) == 0) return dcpl;
  const std::vector<hsize_t> chunk = chunkDims(dims, elementSize);
  check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), at,
        "cannot set the chunk size");
  check(H5Pset_fletcher32(dcpl.get()), at, "cannot add the Fletcher32 filter");
  return dcpl;
}

void writeArray(const Object& parent, const std::string& name, hid_t fileType, hid_t memType,
                const void* data, const std::vector<hsize_t>& dims, const std::string& units,
                hid_t dcpl = H5P_DEFAULT) {
  const Where at = childWhere(parent, name);
  Handle space =
      dims.empty()
          ? makeScalarSpace(at)
          : Handle(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), at,
                         "cannot create the dataspace"),
                   H5Sclose);
  Object dset{Handle(check(H5Dcreate2(parent.id(), name.c_str(), fileType, space.get(), H5P_DEFAULT,
                                      dcpl, H5P_DEFAULT),
                           at, "cannot create the dataset"),
                     H5Dclose),
              at};
  if (elementCount(dims) > 0)
    check(H5Dwrite(dset.id(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), at,
          "cannot write the dataset");
  if (!units.empty()) writeAttribute(dset, "units", units);
  dset.h.close(at);
}

bool hasFletcher32(const Object& dset) {
  Handle dcpl(check(H5Dget_create_plist(dset.id()), dset.at, "cannot get the creation list"),
              H5Pclose);
  const int n = check(H5Pget_nfilters(dcpl.get()), dset.at, "cannot count the filters");
  for (int i = 0; i < n; ++i) {
    unsigned flags = 0, config = 0;
    std::size_t nValues = 0;
    const H5Z_filter_t id = check(H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags,
                                                 &nValues, nullptr, 0, nullptr, &config),
                                  dset.at, "cannot get a filter");
    if (id == H5Z_FILTER_FLETCHER32) return true;
  }
  return false;
}

/// H5Dread of the whole dataset; a Fletcher32 failure becomes "checksum mismatch".
void readWhole(const Object& dset, hid_t memType, void* buf) {
  if (H5Dread(dset.id(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0) return;
  const std::string stack = takeErrorStack();
  if (stack.find("Fletcher32") != std::string::npos)
    throw FormatError(dset.at.file, dset.at.object,
                      "checksum mismatch: the file is corrupt (the Fletcher32 checksum of the "
                      "stored data disagrees with the data)",
                      stack);
  throw FormatError(dset.at.file, dset.at.object,
                    "cannot read the dataset (the file is truncated or corrupt)", stack);
}

Object openDataset(const Object& parent, const std::string& name) {
  Object dset = openChild(parent, name);
  if (H5Iget_type(dset.id()) != H5I_DATASET) fail<FormatError>(dset.at, "is not a dataset");
  return dset;
}

/// Dimensions and element count of a dataset; the values sized to hold it.
template <class T> Array<T> shapeOf(const Object& dset) {
  const Where& at = dset.at;
  Handle space(check(H5Dget_space(dset.id()), at, "cannot get the dataspace"), H5Sclose);
  const int rank = check(H5Sget_simple_extent_ndims(space.get()), at, "cannot get the rank");
  Array<T> a;
  a.at = at;
  a.dims.resize(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space.get(), a.dims.data(), nullptr), at,
        "cannot get the dimensions");
  const auto n = check(H5Sget_simple_extent_npoints(space.get()), at, "cannot count elements");
  try {
    a.values.resize(static_cast<std::size_t>(n));
  } catch (const std::exception&) { // bad_alloc, length_error
    fail<FormatError>(at, "has " + std::to_string(n) + " elements, too many to read into memory");
  }
  return a;
}

template <class T>
Array<T> readArray(const Object& parent, const std::string& name, H5T_class_t expected,
                   hid_t memType, const char* typeName) {
  Object dset = openDataset(parent, name);
  const Where& at = dset.at;
  Handle type(check(H5Dget_type(dset.id()), at, "cannot get the dataset type"), H5Tclose);
  if (check(H5Tget_class(type.get()), at, "cannot get the type class") != expected)
    fail<FormatError>(at, std::string("is not of ") + typeName + " type");
  Array<T> a = shapeOf<T>(dset);
  if (!a.values.empty()) readWhole(dset, memType, a.values.data());
  return a;
}

/// Whether `type` converts to float64 (wantFloat) or int64 without loss, else why not.
std::string losslessProblem(hid_t type, bool wantFloat, const Where& at) {
  const H5T_class_t cls = check(H5Tget_class(type), at, "cannot get the type class");
  const std::size_t size = H5Tget_size(type);
  if (size == 0) fail(at, "cannot get the type size");
  if (wantFloat) {
    if (cls != H5T_FLOAT) return "";
    return size <= 8 ? "ok" : "wider than float64, so it cannot be read without loss";
  }
  if (cls != H5T_INTEGER) return "";
  const H5T_sign_t sign = H5Tget_sign(type);
  if (sign == H5T_SGN_ERROR) fail(at, "cannot get the integer sign");
  if (sign == H5T_SGN_2) return size <= 8 ? "ok" : "wider than int64";
  return size < 8 ? "ok" : "unsigned 64-bit values above 2^63-1 do not fit int64";
}

template <class T>
Array<T> readLossless(const Object& parent, const std::string& name, bool wantFloat,
                      hid_t memType) {
  Object dset = openDataset(parent, name);
  const Where& at = dset.at;
  Handle type(check(H5Dget_type(dset.id()), at, "cannot get the dataset type"), H5Tclose);
  const std::string problem = losslessProblem(type.get(), wantFloat, at);
  if (problem != "ok")
    fail<FormatError>(at, "has dtype " + dtypeName(type.get()) + ", expected " +
                              (wantFloat ? "float64" : "int64") +
                              (problem.empty() ? "" : " (" + problem + ")"));
  Array<T> a = shapeOf<T>(dset);
  if (a.values.empty()) return a;
  if (H5Dget_storage_size(dset.id()) == 0)
    fail<FormatError>(at, "has " + std::to_string(a.values.size()) +
                              " elements but no stored data (created, never written)");
  readWhole(dset, memType, a.values.data());
  return a;
}

herr_t collectDataset(hid_t, const char* name, const H5O_info_t* info, void* client) {
  if (info->type == H5O_TYPE_DATASET)
    static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}

Object openAttribute(const Object& obj, const std::string& name) {
  const Where at{obj.at.file, obj.at.object + " @" + name};
  if (!hasAttribute(obj, name)) fail<FormatError>(at, "attribute is missing");
  return {
      Handle(check(H5Aopen(obj.id(), name.c_str(), H5P_DEFAULT), at, "cannot open the attribute"),
             H5Aclose),
      at};
}

void requireScalar(const Object& attr) {
  Handle space(check(H5Aget_space(attr.id()), attr.at, "cannot get the attribute dataspace"),
               H5Sclose);
  if (check(H5Sget_simple_extent_npoints(space.get()), attr.at, "cannot count elements") != 1)
    fail<FormatError>(attr.at, "attribute is not a single value");
}

template <class T>
T readNumber(const Object& obj, const std::string& name, hid_t memType, bool allowFloat) {
  Object attr = openAttribute(obj, name);
  Handle type(check(H5Aget_type(attr.id()), attr.at, "cannot get the attribute type"), H5Tclose);
  const H5T_class_t cls = check(H5Tget_class(type.get()), attr.at, "cannot get the type class");
  if (cls != H5T_INTEGER && !(allowFloat && cls == H5T_FLOAT))
    fail<FormatError>(attr.at,
                      allowFloat ? "attribute is not a number" : "attribute is not an integer");
  requireScalar(attr);
  T v{};
  check(H5Aread(attr.id(), memType, &v), attr.at, "cannot read the attribute");
  return v;
}

herr_t collectName(hid_t, const char* name, const H5A_info_t*, void* client) {
  static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}

} // namespace

std::string takeErrorStack() {
  const hid_t stack = H5Eget_current_stack(); // copies and clears the default stack
  if (stack < 0) return "";
  std::string out;
  H5Ewalk2(stack, H5E_WALK_DOWNWARD, appendFrame, &out);
  H5Eclose_stack(stack);
  return out;
}

QuietErrors::QuietErrors() {
  if (H5Eget_auto2(H5E_DEFAULT, &func_, &data_) < 0 ||
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) < 0)
    throw DatabaseError("", "", "cannot replace HDF5's error handler");
}

QuietErrors::~QuietErrors() {
  H5Eset_auto2(H5E_DEFAULT, func_, data_);
}

Handle::~Handle() {
  if (id_ >= 0) closer_(id_); // errors here are unreportable; close() reports them
}

void Handle::close(const Where& at) {
  const hid_t id = id_;
  id_ = H5I_INVALID_HID;
  if (id >= 0) check(closer_(id), at, "cannot close");
}

Object openReadOnly(const std::string& path) {
  const Where at{path, "/"};
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), at, "cannot create a file access list"), H5Pclose);
  check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), at, "cannot set the close degree");
  return {
      Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), at, "cannot open the file"),
             H5Fclose),
      at};
}

Object createInMemoryFile(const std::string& label) {
  const Where at{label, "/"};
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), at, "cannot create a file access list"), H5Pclose);
  check(H5Pset_fapl_core(fapl.get(), std::size_t{4} << 20, false), at,
        "cannot select the in-memory driver");
  check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), at, "cannot set the close degree");
  const std::string name = label + " (in memory)"; // never touches the disk
  return {Handle(check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), at,
                       "cannot create the in-memory file"),
                 H5Fclose),
          at};
}

std::vector<unsigned char> fileImage(const Object& file) {
  check(H5Fflush(file.id(), H5F_SCOPE_GLOBAL), file.at, "cannot flush the file");
  const ssize_t size =
      check(H5Fget_file_image(file.id(), nullptr, 0), file.at, "cannot size the file image");
  std::vector<unsigned char> image(static_cast<std::size_t>(size));
  check(H5Fget_file_image(file.id(), image.data(), image.size()), file.at,
        "cannot get the file image");
  return image;
}

void closeFile(Object& file) {
  check(H5Fflush(file.id(), H5F_SCOPE_GLOBAL), file.at, "cannot flush the file");
  file.h.close(file.at);
}

bool hasLink(const Object& parent, const std::string& name) {
  return check(H5Lexists(parent.id(), name.c_str(), H5P_DEFAULT), childWhere(parent, name),
               "cannot look up the link") > 0;
}

std::vector<std::string> linkNames(const Object& group) {
  H5G_info_t info;
  check(H5Gget_info(group.id(), &info), group.at, "cannot get the group info");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = check(
        H5Lget_name_by_idx(group.id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT),
        group.at, "cannot get a link name");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    check(H5Lget_name_by_idx(group.id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                             name.size(), H5P_DEFAULT),
          group.at, "cannot get a link name");
    name.resize(static_cast<std::size_t>(len));
    names.push_back(std::move(name));
  }
  return names;
}

Object openChild(const Object& parent, const std::string& name) {
  const Where at = childWhere(parent, name);
  if (!hasLink(parent, name)) fail<FormatError>(at, "is missing");
  return {
      Handle(check(H5Oopen(parent.id(), name.c_str(), H5P_DEFAULT), at, "cannot open"), H5Oclose),
      at};
}

Object createGroup(const Object& parent, const std::string& name) {
  const Where at = childWhere(parent, name);
  return {Handle(check(H5Gcreate2(parent.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       at, "cannot create the group"),
                 H5Gclose),
          at};
}

void copyChild(const Object& from, const std::string& name, const Object& to) {
  check(H5Ocopy(from.id(), name.c_str(), to.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
        childWhere(from, name), "cannot copy to " + to.at.file);
}

void copyAttributes(const Object& from, const Object& to) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  check(H5Aiterate2(from.id(), H5_INDEX_NAME, H5_ITER_INC, &idx, collectName, &names), from.at,
        "cannot list attributes");
  for (const std::string& name : names) {
    Object src = openAttribute(from, name);
    Handle type(check(H5Aget_type(src.id()), src.at, "cannot get the attribute type"), H5Tclose);
    Handle space(check(H5Aget_space(src.id()), src.at, "cannot get the attribute dataspace"),
                 H5Sclose);
    // Read in the file's own type: the bytes (or VL pointers) go back unchanged.
    const auto n = check(H5Sget_simple_extent_npoints(space.get()), src.at, "cannot count");
    const std::size_t size = H5Tget_size(type.get());
    if (size == 0) fail(src.at, "cannot get the attribute type size");
    std::vector<unsigned char> buf(static_cast<std::size_t>(n) * size);
    check(H5Aread(src.id(), type.get(), buf.data()), src.at, "cannot read the attribute");
    const bool variable =
        check(H5Tdetect_class(type.get(), H5T_VLEN), src.at, "cannot inspect the type") > 0 ||
        (check(H5Tget_class(type.get()), src.at, "cannot get the type class") == H5T_STRING &&
         check(H5Tis_variable_str(type.get()), src.at, "cannot inspect the type") > 0);
    struct Reclaim { // frees VL memory whatever happens below
      bool on;
      hid_t type, space;
      void* buf;
      ~Reclaim() {
        if (on) H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf);
      }
    } reclaim{variable, type.get(), space.get(), buf.data()};
    const Where at{to.at.file, to.at.object + " @" + name};
    Handle dst(
        check(H5Acreate2(to.id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              at, "cannot create the attribute"),
        H5Aclose);
    check(H5Awrite(dst.get(), type.get(), buf.data()), at, "cannot write the attribute");
    dst.close(at);
  }
}

void writeDataset(const Object& parent, const std::string& name, const double* data,
                  const std::vector<hsize_t>& dims, const std::string& units) {
  writeArray(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, dims, units);
}

void writeDataset(const Object& parent, const std::string& name, const std::int64_t* data,
                  const std::vector<hsize_t>& dims, const std::string& units) {
  writeArray(parent, name, H5T_STD_I64LE, H5T_NATIVE_INT64, data, dims, units);
}

Array<double> readDoubles(const Object& parent, const std::string& name) {
  return readArray<double>(parent, name, H5T_FLOAT, H5T_NATIVE_DOUBLE, "floating-point");
}

Array<std::int64_t> readInts(const Object& parent, const std::string& name) {
  return readArray<std::int64_t>(parent, name, H5T_INTEGER, H5T_NATIVE_INT64, "integer");
}

void writeChecksummedDataset(const Object& parent, const std::string& name, const double* data,
                             const std::vector<hsize_t>& dims, const std::string& units) {
  const Handle dcpl = checksummedLayout(dims, sizeof(double), childWhere(parent, name));
  writeArray(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, dims, units, dcpl.get());
}

void writeChecksummedDataset(const Object& parent, const std::string& name,
                             const std::int64_t* data, const std::vector<hsize_t>& dims,
                             const std::string& units) {
  const Handle dcpl = checksummedLayout(dims, sizeof(std::int64_t), childWhere(parent, name));
  writeArray(parent, name, H5T_STD_I64LE, H5T_NATIVE_INT64, data, dims, units, dcpl.get());
}

Array<double> readFloat64(const Object& parent, const std::string& name) {
  return readLossless<double>(parent, name, true, H5T_NATIVE_DOUBLE);
}

Array<std::int64_t> readInt64(const Object& parent, const std::string& name) {
  return readLossless<std::int64_t>(parent, name, false, H5T_NATIVE_INT64);
}

std::string dtypeName(hid_t type) {
  const std::size_t bits = 8 * H5Tget_size(type);
  switch (H5Tget_class(type)) {
  case H5T_INTEGER:
    return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
  case H5T_FLOAT:
    return "float" + std::to_string(bits);
  case H5T_STRING:
    return H5Tis_variable_str(type) > 0 ? "string (variable-length)" : "string";
  case H5T_COMPOUND:
    return "compound";
  case H5T_ENUM:
    return "enum";
  case H5T_ARRAY:
    return "array";
  case H5T_VLEN:
    return "variable-length sequence";
  case H5T_OPAQUE:
    return "opaque";
  case H5T_REFERENCE:
    return "reference";
  case H5T_BITFIELD:
    return "bitfield";
  default:
    return "unknown";
  }
}

ChecksumSurvey verifyChecksums(const Object& group) {
  std::vector<std::string> names;
  check(H5Ovisit2(group.id(), H5_INDEX_NAME, H5_ITER_INC, collectDataset, &names, H5O_INFO_BASIC),
        group.at, "cannot list the datasets");
  ChecksumSurvey survey;
  for (const std::string& name : names) {
    const Object dset = openDataset(group, name);
    if (!hasFletcher32(dset)) {
      ++survey.plain;
      continue;
    }
    ++survey.checksummed;
    Handle type(check(H5Dget_type(dset.id()), dset.at, "cannot get the dataset type"), H5Tclose);
    Handle native(check(H5Tget_native_type(type.get(), H5T_DIR_DEFAULT), dset.at,
                        "cannot get the native type"),
                  H5Tclose);
    const std::size_t size = H5Tget_size(native.get());
    if (size == 0) fail(dset.at, "cannot get the type size");
    const Array<unsigned char> shape = shapeOf<unsigned char>(dset);
    std::vector<unsigned char> bytes;
    try {
      bytes.resize(shape.values.size() * size);
    } catch (const std::exception&) {
      fail<FormatError>(dset.at, "is too large to read into memory");
    }
    if (bytes.empty()) continue;
    readWhole(dset, native.get(), bytes.data());
    if (check(H5Tdetect_class(native.get(), H5T_VLEN), dset.at, "cannot inspect the type") > 0 ||
        check(H5Tis_variable_str(native.get()), dset.at, "cannot inspect the type") > 0) {
      Handle space(check(H5Dget_space(dset.id()), dset.at, "cannot get the dataspace"), H5Sclose);
      check(H5Dvlen_reclaim(native.get(), space.get(), H5P_DEFAULT, bytes.data()), dset.at,
            "cannot free variable-length data");
    }
  }
  return survey;
}

void writeAttribute(const Object& obj, const std::string& name, const std::string& value) {
  const Where at{obj.at.file, obj.at.object + " @" + name};
  Handle type = makeStringType(value, at);
  Handle space = makeScalarSpace(at);
  Handle attr(
      check(H5Acreate2(obj.id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
            at, "cannot create the attribute"),
      H5Aclose);
  check(H5Awrite(attr.get(), type.get(), value.c_str()), at, "cannot write the attribute");
  attr.close(at);
}

void writeAttribute(const Object& obj, const std::string& name, double value) {
  const Where at{obj.at.file, obj.at.object + " @" + name};
  Handle space = makeScalarSpace(at);
  Handle attr(check(H5Acreate2(obj.id(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                               H5P_DEFAULT),
                    at, "cannot create the attribute"),
              H5Aclose);
  check(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), at, "cannot write the attribute");
  attr.close(at);
}

void writeAttribute(const Object& obj, const std::string& name, std::int64_t value) {
  const Where at{obj.at.file, obj.at.object + " @" + name};
  Handle space = makeScalarSpace(at);
  Handle attr(check(H5Acreate2(obj.id(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                               H5P_DEFAULT),
                    at, "cannot create the attribute"),
              H5Aclose);
  check(H5Awrite(attr.get(), H5T_NATIVE_INT64, &value), at, "cannot write the attribute");
  attr.close(at);
}

bool hasAttribute(const Object& obj, const std::string& name) {
  return check(H5Aexists(obj.id(), name.c_str()), Where{obj.at.file, obj.at.object + " @" + name},
               "cannot look up the attribute") > 0;
}

std::string readStringAttribute(const Object& obj, const std::string& name) {
  Object attr = openAttribute(obj, name);
  Handle type(check(H5Aget_type(attr.id()), attr.at, "cannot get the attribute type"), H5Tclose);
  if (check(H5Tget_class(type.get()), attr.at, "cannot get the type class") != H5T_STRING)
    fail<FormatError>(attr.at, "attribute is not a string");
  requireScalar(attr);
  if (check(H5Tis_variable_str(type.get()), attr.at, "cannot inspect the string type") > 0) {
    Handle mem(check(H5Tcopy(H5T_C_S1), attr.at, "cannot copy the string type"), H5Tclose);
    check(H5Tset_size(mem.get(), H5T_VARIABLE), attr.at, "cannot size the string type");
    const H5T_cset_t cset = check(H5Tget_cset(type.get()), attr.at, "cannot get the cset");
    check(H5Tset_cset(mem.get(), cset), attr.at, "cannot set the cset");
    char* p = nullptr;
    check(H5Aread(attr.id(), mem.get(), &p), attr.at, "cannot read the attribute");
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0) fail(attr.at, "cannot get the string size");
  std::string s(size, '\0');
  check(H5Aread(attr.id(), type.get(), s.data()), attr.at, "cannot read the attribute");
  s.resize(strnlen(s.c_str(), size));
  if (check(H5Tget_strpad(type.get()), attr.at, "cannot get the padding") == H5T_STR_SPACEPAD)
    s.erase(s.find_last_not_of(' ') + 1); // npos + 1 == 0 clears an all-blank string
  return s;
}

double readDoubleAttribute(const Object& obj, const std::string& name) {
  return readNumber<double>(obj, name, H5T_NATIVE_DOUBLE, true);
}

std::int64_t readIntAttribute(const Object& obj, const std::string& name) {
  return readNumber<std::int64_t>(obj, name, H5T_NATIVE_INT64, false);
}

std::string libraryVersion() {
  unsigned major = 0, minor = 0, release = 0;
  check(H5get_libversion(&major, &minor, &release), Where{}, "cannot get the HDF5 version");
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
}

} // namespace flexdyn::synth::detail
