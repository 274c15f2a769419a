// Fuzzes the modal-database reader (synth/ModalDatabase.hpp, docs/schema.md) with the values and
// shapes a database holds: the fuzz bytes choose n_nodes, n_dof, n_modes, node ids, DOFs, every
// value (NaN, infinities, huge and raw doubles among them), the CSC structure of the mass matrix,
// the root and component attributes and optional groups; then each dataset is kept, dropped,
// re-shaped, given another dtype, or stored chunked with Fletcher32. The file is written with the
// HDF5 C API and read back with ModalDatabase::open + readComponent; raw HDF5 bytes are not
// fuzzed (HDF5 is not flexdyn's code). Only synth::DatabaseError may escape the reader,
// verifyDatabase never throws, and a component that reads must write and read back unchanged.
#include "tools/fuzz/FuzzSupport.hpp"

#include "synth/DatabaseVerifier.hpp"
#include "synth/ModalDatabase.hpp"

#include <hdf5.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace {

using flexdyn::fuzz::ByteReader;
using flexdyn::fuzz::require;

constexpr size_t kMaxInput = 4096;
const std::string kGroup = "/components/c";

/// A value a database may hold, biased towards the edges.
double value(ByteReader& in) {
  switch (in.below(10)) {
  case 0:
    return 0;
  case 1:
    return 1;
  case 2:
    return static_cast<double>(in.below(16)) - 4;
  case 3:
    return std::numeric_limits<double>::quiet_NaN();
  case 4:
    return in.below(2) ? INFINITY : -INFINITY;
  case 5:
    return in.below(2) ? 1e308 : 1e-308;
  case 6:
    return 0.5 + in.below(256) / 64.0;
  default:
    return in.rawDouble();
  }
}

std::int64_t integer(ByteReader& in) {
  switch (in.below(8)) {
  case 0:
    return in.rawInt64();
  case 1:
    return -1;
  default:
    return in.below(12);
  }
}

struct Dataset {
  std::string path; // below kGroup, or absolute
  std::vector<hsize_t> dims;
  std::vector<double> f; // float datasets
  std::vector<std::int64_t> i;
  bool isFloat = true;
};

hsize_t count(const std::vector<hsize_t>& dims) {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

Dataset floats(const std::string& path, std::vector<hsize_t> dims, ByteReader& in) {
  Dataset d{path, std::move(dims), {}, {}, true};
  d.f.resize(count(d.dims));
  for (double& x : d.f) x = value(in);
  return d;
}

Dataset ints(const std::string& path, std::vector<hsize_t> dims, std::vector<std::int64_t> v) {
  return {path, std::move(dims), {}, std::move(v), false};
}

/// The datasets of one component: sizes, ids and values from the bytes, mostly consistent so that
/// the reader's later checks are reached.
std::vector<Dataset> component(ByteReader& in) {
  const hsize_t nNodes = in.below(4), nModes = in.below(4);
  std::vector<std::int64_t> ids;
  for (hsize_t k = 0; k < nNodes; ++k) ids.push_back(in.below(4) ? 10 * (k + 1) : integer(in));
  std::vector<std::int64_t> dofs;
  for (std::int64_t id : ids) // each grid's components, or a few fuzzed rows
    for (int c = 1; c <= 6; ++c)
      if (in.below(8)) dofs.insert(dofs.end(), {in.below(16) ? id : integer(in), c});
  if (in.below(4) == 0) dofs.insert(dofs.end(), {99, in.below(4) ? 0 : integer(in)}); // SPOINT
  const hsize_t nDof = dofs.size() / 2;

  std::vector<Dataset> out;
  out.push_back(ints("nodes/id", {nNodes}, ids));
  out.push_back(floats("nodes/xyz", {nNodes, 3}, in));
  out.push_back(ints("dofs", {nDof, 2}, dofs));
  Dataset freq = floats("modes/frequency_hz", {nModes}, in);
  if (in.below(2)) // ascending, as a real one is
    for (hsize_t k = 0; k < nModes; ++k) freq.f[k] = 1.0 + static_cast<double>(k);
  out.push_back(freq);
  out.push_back(floats("modes/generalized_mass", {nModes}, in));
  out.push_back(floats("modes/damping", {nModes}, in));
  out.push_back(floats("modes/shapes", {nDof, nModes}, in));
  if (in.below(4) == 0) out.push_back(floats("modes/viscous_damping", {nModes, nModes}, in));

  // Mass: a diagonal or fuzzed CSC structure.
  std::vector<std::int64_t> indptr{0}, indices;
  const bool diagonal = in.below(2);
  for (hsize_t j = 0; j < nDof; ++j) {
    const unsigned entries = diagonal ? 1 : in.below(3);
    for (unsigned e = 0; e < entries; ++e)
      indices.push_back(diagonal ? static_cast<std::int64_t>(j) : integer(in));
    indptr.push_back(static_cast<std::int64_t>(indices.size()));
  }
  if (in.below(8) == 0) indptr[in.below(static_cast<unsigned>(indptr.size()))] = integer(in);
  Dataset data = floats("mass/data", {indices.size()}, in);
  if (diagonal && in.below(2))
    for (double& x : data.f) x = 1.0 + std::abs(std::isfinite(x) ? std::fmod(x, 8.0) : 0.0);
  out.push_back(data);
  out.push_back(ints("mass/indices", {indices.size()}, indices));
  out.push_back(ints("mass/indptr", {indptr.size()}, indptr));
  out.push_back(ints("mass/shape", {2},
                     {in.below(8) ? static_cast<std::int64_t>(nDof) : integer(in),
                      static_cast<std::int64_t>(nDof)}));
  out.push_back(floats("rigid/mass", {}, in));
  out.push_back(floats("rigid/cg", {3}, in));
  out.push_back(floats("rigid/inertia", {3, 3}, in));
  if (in.below(4) == 0) {
    std::vector<std::int64_t> picked(in.below(3));
    for (auto& m : picked) m = integer(in);
    out.push_back(ints("selection/modes", {picked.size()}, picked));
  }
  if (in.below(4) == 0) {
    out.push_back(floats("participation/modal_force", {nModes, 3}, in));
    out.push_back(floats("participation/modal_moment", {nModes, 3}, in));
    out.push_back(floats("participation/effective_mass", {nModes, 6}, in));
    out.push_back(floats("participation/mpf", {nModes, 6}, in));
  }
  if (in.below(6) == 0) {
    const hsize_t rates = in.below(3);
    out.push_back(floats("campbell/spin_rate", {rates}, in));
    out.push_back(floats("campbell/frequency_hz", {rates, nModes}, in));
  }
  return out;
}

/// Keeps, drops, re-shapes or re-types a dataset as the bytes say; false: drop it.
bool mutate(Dataset& d, ByteReader& in) {
  switch (in.below(24)) {
  case 0:
    return false;
  case 1: // another shape: one more row, or one dimension less or more
    if (!d.dims.empty() && in.below(2))
      ++d.dims[0];
    else if (!d.dims.empty() && in.below(2))
      d.dims.pop_back();
    else
      d.dims.push_back(1 + in.below(2));
    d.f.resize(d.isFloat ? count(d.dims) : 0, 0.5);
    d.i.resize(d.isFloat ? 0 : count(d.dims), 1);
    return true;
  case 2: // the other class
    if (d.isFloat) {
      for (double x : d.f)
        d.i.push_back(std::isfinite(x) ? static_cast<std::int64_t>(std::fmod(x, 1e15)) : 0);
      d.f.clear();
    } else {
      for (std::int64_t x : d.i) d.f.push_back(static_cast<double>(x));
      d.i.clear();
    }
    d.isFloat = !d.isFloat;
    return true;
  default:
    return true;
  }
}

void check(herr_t rc, const char* what) {
  require(rc >= 0, what);
}

/// Writes one dataset below the file, intermediate groups created; chunked with Fletcher32, or
/// stored as float32 / uint8, when the bytes say so.
void write(hid_t file, const Dataset& d, ByteReader& in) {
  const std::string path = d.path.starts_with('/') ? d.path : kGroup + "/" + d.path;
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  check(H5Pset_create_intermediate_group(lcpl, 1), "intermediate groups");
  const hid_t space =
      d.dims.empty() ? H5Screate(H5S_SCALAR)
                     : H5Screate_simple(static_cast<int>(d.dims.size()), d.dims.data(), nullptr);
  check(space, "dataspace");
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const unsigned layout = in.below(4);
  if (layout == 0 && !d.dims.empty() && count(d.dims) > 0) {
    check(H5Pset_chunk(dcpl, static_cast<int>(d.dims.size()), d.dims.data()), "chunk");
    check(H5Pset_fletcher32(dcpl), "fletcher32");
  }
  const hid_t fileType = layout == 1 ? (d.isFloat ? H5T_IEEE_F32BE : H5T_STD_U8LE)
                                     : (d.isFloat ? H5T_IEEE_F64LE : H5T_STD_I64LE);
  const hid_t dset = H5Dcreate2(file, path.c_str(), fileType, space, lcpl, dcpl, H5P_DEFAULT);
  check(dset, "create dataset");
  if (count(d.dims) > 0 && in.below(16)) // else: created, never written
    check(H5Dwrite(dset, d.isFloat ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, H5S_ALL, H5S_ALL,
                   H5P_DEFAULT, d.isFloat ? static_cast<const void*>(d.f.data()) : d.i.data()),
          "write dataset");
  check(H5Dclose(dset), "close dataset");
  check(H5Pclose(dcpl), "close dcpl");
  check(H5Sclose(space), "close space");
  check(H5Pclose(lcpl), "close lcpl");
}

void attribute(hid_t obj, const char* name, const std::string& s) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  check(H5Tset_size(type, s.size() + 1), "string size");
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(a, "create attribute");
  check(H5Awrite(a, type, s.c_str()), "write attribute");
  check(H5Aclose(a), "close attribute");
  check(H5Sclose(space), "close space");
  check(H5Tclose(type), "close type");
}

void attribute(hid_t obj, const char* name, hid_t type, const void* v) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(a, "create attribute");
  check(H5Awrite(a, type, v), "write attribute");
  check(H5Aclose(a), "close attribute");
  check(H5Sclose(space), "close space");
}

/// A number attribute: an int64, a double or a string, as the bytes say.
void numberAttribute(hid_t obj, const char* name, std::int64_t usual, ByteReader& in) {
  switch (in.below(8)) {
  case 0: {
    const double v = value(in);
    attribute(obj, name, H5T_NATIVE_DOUBLE, &v);
    return;
  }
  case 1:
    attribute(obj, name, "1");
    return;
  case 2:
    return; // missing
  default: {
    const std::int64_t v = in.below(4) ? usual : integer(in);
    attribute(obj, name, H5T_NATIVE_INT64, &v);
  }
  }
}

void writeDatabase(const std::filesystem::path& path, ByteReader& in) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  check(file, "create file");
  attribute(file, "format", in.below(16) ? "flexdyn-modal-db" : in.string(20));
  numberAttribute(file, "schema_version", 1, in);
  for (const char* u : {"units_length", "units_mass", "units_time", "units_force"})
    if (in.below(32)) attribute(file, u, in.below(8) ? "m" : in.string(4));
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  check(H5Pset_create_intermediate_group(lcpl, 1), "intermediate groups");
  const hid_t g = H5Gcreate2(file, kGroup.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  check(g, "create group");
  constexpr std::array<const char*, 4> kBoundaries{"free-free", "cantilever", "constrained", "x"};
  attribute(g, "boundary", kBoundaries[in.below(4)]);
  if (in.below(2)) numberAttribute(g, "interface_grid", 10, in);
  const double spin = in.below(4) ? 0 : value(in);
  attribute(g, "spin_rate", H5T_NATIVE_DOUBLE, &spin);
  constexpr std::array<const char*, 5> kNorms{"mass", "max", "grid:10,3", "grid:7,9", ""};
  if (const char* n = kNorms[in.below(5)]; *n) attribute(g, "normalization", n);
  numberAttribute(g, "rigid_body_modes", 0, in);
  if (in.below(4) == 0) numberAttribute(g, "sturm_count", 2, in);
  std::vector<Dataset> datasets = component(in);
  for (Dataset& d : datasets)
    if (mutate(d, in)) write(file, d, in);
  if (H5Lexists(g, "selection", H5P_DEFAULT) > 0 &&
      H5Lexists(g, "selection/modes", H5P_DEFAULT) > 0) {
    const hid_t m = H5Oopen(g, "selection/modes", H5P_DEFAULT);
    check(m, "open selection");
    attribute(m, "criterion", in.below(8) ? "list" : "");
    const double target = value(in), achieved = value(in);
    attribute(m, "target", H5T_NATIVE_DOUBLE, &target);
    attribute(m, "achieved", H5T_NATIVE_DOUBLE, &achieved);
    numberAttribute(m, "index_base", 0, in);
    check(H5Oclose(m), "close selection");
  }
  check(H5Gclose(g), "close group");
  check(H5Pclose(lcpl), "close lcpl");
  check(H5Fclose(file), "close file");
}

bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace flexdyn;
  if (size > kMaxInput) return -1;
  static const bool quiet = H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  require(quiet, "cannot silence HDF5");
  ByteReader in(data, size);
  const std::filesystem::path file = fuzz::scratchDirectory() / "modal.h5";
  const std::filesystem::path copy = fuzz::scratchDirectory() / "copy.h5";
  writeDatabase(file, in);

  std::optional<synth::ComponentModes> c;
  try {
    const synth::ModalDatabase db = synth::ModalDatabase::open(file);
    db.listComponents();
    c = db.readComponent("c");
  } catch (const synth::DatabaseError&) {
  }
  const std::vector<synth::VerifyCheck> checks = synth::verifyDatabase(file);
  require(!checks.empty(), "verify returned no check");
  require(checks[0].ok || !c, "verify refused the file of a component that reads");
  if (!c) return 0;
  // What the reader accepts, the writer accepts and reads back unchanged.
  std::filesystem::remove(copy);
  synth::ModalDatabase out = synth::ModalDatabase::create(copy, c->units);
  out.writeComponent(*c);
  const synth::ComponentModes back = out.readComponent("c");
  require(sameBits(back.shapes, c->shapes), "shapes read back otherwise");
  require(back.dofs == c->dofs, "dofs read back otherwise");
  return 0;
}
