#pragma once
// Test support: hand edits of an HDF5 file with the C API, as an engineer with h5py would make
// them (replace a dataset, delete one, set an attribute), and a flipped byte in a dataset's raw
// data found through its storage address. Every call is checked (ASSERT, so call them inside
// ASSERT_NO_FATAL_FAILURE).

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>
#include <vector>

namespace flexdyn::test {

/// An HDF5 identifier closed with its close function on scope exit.
struct H5Id {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5Id() {
    if (id >= 0) close(id);
  }
  operator hid_t() const { return id; }
};

/// Deletes the link `object` (a full path) and writes a new contiguous dataset there.
inline void replaceDataset(const std::filesystem::path& file, const std::string& object,
                           hid_t fileType, const std::vector<hsize_t>& dims, hid_t memType,
                           const void* data) {
  const H5Id f{H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(f.id, 0) << file;
  if (H5Lexists(f, object.c_str(), H5P_DEFAULT) > 0) {
    ASSERT_GE(H5Ldelete(f, object.c_str(), H5P_DEFAULT), 0) << object;
  }
  const H5Id space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose};
  const H5Id d{
      H5Dcreate2(f, object.c_str(), fileType, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose};
  ASSERT_GE(d.id, 0) << object;
  if (data) {
    ASSERT_GE(H5Dwrite(d, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0) << object;
  }
}

inline void replaceDataset(const std::filesystem::path& file, const std::string& object,
                           const std::vector<hsize_t>& dims, const std::vector<double>& v) {
  replaceDataset(file, object, H5T_IEEE_F64LE, dims, H5T_NATIVE_DOUBLE, v.data());
}

inline void replaceDataset(const std::filesystem::path& file, const std::string& object,
                           const std::vector<hsize_t>& dims, const std::vector<std::int64_t>& v) {
  replaceDataset(file, object, H5T_STD_I64LE, dims, H5T_NATIVE_INT64, v.data());
}

/// The whole dataset converted to T (double or int64) and its dimensions.
template <class T>
inline void readDataset(const std::filesystem::path& file, const std::string& object,
                        std::vector<T>& values, std::vector<hsize_t>& dims) {
  const H5Id f{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(f.id, 0) << file;
  const H5Id d{H5Dopen2(f, object.c_str(), H5P_DEFAULT), H5Dclose};
  ASSERT_GE(d.id, 0) << object;
  const H5Id space{H5Dget_space(d), H5Sclose};
  dims.assign(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  values.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  const hid_t mem = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
  ASSERT_GE(H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0) << object;
}

inline void deleteLink(const std::filesystem::path& file, const std::string& object) {
  const H5Id f{H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(f.id, 0) << file;
  ASSERT_GE(H5Ldelete(f, object.c_str(), H5P_DEFAULT), 0) << object;
}

/// Replaces the root attribute `name` by a scalar of `type` holding *value.
inline void setRootAttribute(const std::filesystem::path& file, const std::string& name, hid_t type,
                             const void* value) {
  const H5Id f{H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(f.id, 0) << file;
  if (H5Aexists(f, name.c_str()) > 0) {
    ASSERT_GE(H5Adelete(f, name.c_str()), 0);
  }
  const H5Id space{H5Screate(H5S_SCALAR), H5Sclose};
  const H5Id a{H5Acreate2(f, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  ASSERT_GE(a.id, 0) << name;
  ASSERT_GE(H5Awrite(a, type, value), 0) << name;
}

inline void setRootAttribute(const std::filesystem::path& file, const std::string& name,
                             std::int64_t value) {
  setRootAttribute(file, name, H5T_NATIVE_INT64, &value);
}

inline void setRootAttribute(const std::filesystem::path& file, const std::string& name,
                             const std::string& value) {
  const H5Id type{H5Tcopy(H5T_C_S1), H5Tclose};
  ASSERT_GE(H5Tset_size(type, value.size() + 1), 0);
  setRootAttribute(file, name, type, value.c_str());
}

/// File offset of the first byte of a dataset's raw data: H5Dget_offset for a contiguous
/// layout, H5Dget_chunk_info's address of chunk 0 for a chunked one.
inline void rawDataOffset(const std::filesystem::path& file, const std::string& object,
                          haddr_t& offset) {
  const H5Id f{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(f.id, 0) << file;
  const H5Id d{H5Dopen2(f, object.c_str(), H5P_DEFAULT), H5Dclose};
  ASSERT_GE(d.id, 0) << object;
  const H5Id dcpl{H5Dget_create_plist(d), H5Pclose};
  if (H5Pget_layout(dcpl) == H5D_CHUNKED) {
    const H5Id space{H5Dget_space(d), H5Sclose};
    hsize_t coords[8], size = 0;
    unsigned mask = 0;
    ASSERT_GE(H5Dget_chunk_info(d, space, 0, coords, &mask, &offset, &size), 0) << object;
  } else {
    offset = H5Dget_offset(d);
  }
  ASSERT_NE(offset, HADDR_UNDEF) << object;
}

/// Inverts the bits of byte `k` of the dataset's raw data, as a failing disk sector would.
inline void flipRawByte(const std::filesystem::path& file, const std::string& object,
                        std::size_t k) {
  haddr_t offset = 0;
  ASSERT_NO_FATAL_FAILURE(rawDataOffset(file, object, offset));
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  ASSERT_TRUE(io) << file;
  io.seekg(static_cast<std::streamoff>(offset + k));
  char byte = 0;
  ASSERT_TRUE(io.get(byte));
  io.seekp(static_cast<std::streamoff>(offset + k));
  io.put(static_cast<char>(~byte));
  ASSERT_TRUE(io.flush());
}

} // namespace flexdyn::test
