#include "solve/ResultsFile.hpp"

#include "synth/detail/Hdf5.hpp"

#include <cstring>
#include <fstream>
#include <functional>

namespace flexdyn::solve {

namespace h5 = synth::detail;

namespace {

std::string per(const std::string& base, const std::string& time, int k) {
  if (k == 0) return base;
  if (time.empty()) return "";
  return base + "/" + time + (k == 2 ? "^2" : "");
}

/// "/a/b/c" -> ("/a/b", "c"); "/c" -> ("/", "c").
std::pair<std::string, std::string> splitPath(const std::string& path) {
  if (path.empty() || path.front() != '/' || path.back() == '/')
    throw std::invalid_argument("results path '" + path + "' must be absolute, like /a/b");
  const size_t slash = path.rfind('/');
  return {slash == 0 ? "/" : path.substr(0, slash), path.substr(slash + 1)};
}

} // namespace

std::string ResultUnits::motion(int k) const {
  if (units.length.empty()) return "";
  const std::string lin = per(units.length, units.time, k), rot = per("rad", units.time, k);
  if (lin.empty()) return "";
  return lin + " (components 1-3), " + rot + " (components 4-6)";
}

std::string ResultUnits::forceAndMoment() const {
  if (units.force.empty() || units.length.empty()) return "";
  return units.force + " (forces), " + units.force + "*" + units.length + " (moments)";
}

std::string ResultUnits::energy() const {
  if (units.force.empty() || units.length.empty()) return "";
  return units.force + "*" + units.length;
}

namespace {

/// A new file on disk (truncating one of the name), or with `append` the existing one opened for
/// writing, for streaming.
h5::Object openOnDisk(const std::string& label, const std::filesystem::path& path, bool append) {
  const h5::Where at{label, "/"};
  const hid_t id = append ? H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)
                          : H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  return {h5::Handle(h5::check(id, at,
                               std::string("cannot ") + (append ? "open" : "create") +
                                   " the file " + path.string()),
                     H5Fclose),
          at};
}

/// A dataset that grows by rows.
struct Growing {
  h5::Object dataset;
  std::vector<hsize_t> rowShape; // empty: one-dimensional
  hsize_t rows = 0;
};

/// Rank of a growing dataset: its rows, then the row shape.
constexpr int kMaxGrowingRank = 3;

} // namespace

struct ResultsWriter::Impl {
  h5::QuietErrors quiet; // failures are thrown with the error stack, not printed
  std::string label;
  bool onDisk = false;
  h5::Object file;
  std::map<std::string, h5::Object> groups;
  std::vector<Growing> growing;

  explicit Impl(const std::string& l) : label(l), file(h5::createInMemoryFile(l)) {}
  Impl(const std::string& l, const std::filesystem::path& path, bool append)
      : label(l), onDisk(true), file(openOnDisk(l, path, append)) {}

  const h5::Object& group(const std::string& path) {
    if (path == "/") return file;
    if (auto it = groups.find(path); it != groups.end()) return it->second;
    const auto [parentPath, name] = splitPath(path);
    const h5::Object& parent = group(parentPath);
    return groups
        .emplace(path, h5::hasLink(parent, name) ? h5::openChild(parent, name)
                                                 : h5::createGroup(parent, name))
        .first->second;
  }

  /// The group at `path`, or the dataset (opened for the attribute) when it is one.
  void withObject(const std::string& path, const std::function<void(const h5::Object&)>& f) {
    if (path == "/" || groups.count(path)) {
      f(group(path));
      return;
    }
    const auto [parentPath, name] = splitPath(path);
    h5::Object obj = h5::openChild(group(parentPath), name);
    f(obj);
  }
};

ResultsWriter::ResultsWriter(const std::string& label) : impl_(std::make_unique<Impl>(label)) {}
ResultsWriter::ResultsWriter(const std::string& label, const std::filesystem::path& file,
                             bool append)
    : impl_(std::make_unique<Impl>(label, file, append)) {}
ResultsWriter::~ResultsWriter() = default;

namespace {

std::vector<hsize_t> toHsize(const std::vector<std::uint64_t>& dims, size_t count,
                             const std::string& path) {
  size_t n = 1;
  for (auto d : dims) n *= d;
  if (n != count)
    throw std::invalid_argument("results dataset " + path + ": " + std::to_string(count) +
                                " values do not fill the given shape");
  return {dims.begin(), dims.end()};
}

} // namespace

void ResultsWriter::dataset(const std::string& path, const std::vector<double>& data,
                            const std::vector<std::uint64_t>& dims, const std::string& units) {
  const auto [parent, name] = splitPath(path);
  h5::writeDataset(impl_->group(parent), name, data.data(), toHsize(dims, data.size(), path),
                   units);
}

void ResultsWriter::dataset(const std::string& path, const std::vector<std::int64_t>& data,
                            const std::vector<std::uint64_t>& dims, const std::string& units) {
  const auto [parent, name] = splitPath(path);
  h5::writeDataset(impl_->group(parent), name, data.data(), toHsize(dims, data.size(), path),
                   units);
}

void ResultsWriter::dataset(const std::string& path, const std::vector<std::string>& data) {
  const auto [parentPath, name] = splitPath(path);
  const h5::Object& parent = impl_->group(parentPath);
  const h5::Where at{impl_->label, path};
  const h5::Handle type(h5::check(H5Tcopy(H5T_C_S1), at, "cannot copy the string type"),
                        H5Tclose);
  h5::check(H5Tset_size(type.get(), H5T_VARIABLE), at, "cannot size the string type");
  h5::check(H5Tset_cset(type.get(), H5T_CSET_UTF8), at, "cannot set the string cset");
  const hsize_t n = data.size();
  const h5::Handle space(h5::check(H5Screate_simple(1, &n, nullptr), at, "cannot make the space"),
                         H5Sclose);
  const h5::Handle set(h5::check(H5Dcreate2(parent.id(), name.c_str(), type.get(), space.get(),
                                            H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                 at, "cannot create the dataset"),
                       H5Dclose);
  std::vector<const char*> text;
  for (const std::string& s : data) text.push_back(s.c_str());
  if (n > 0)
    h5::check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), at,
              "cannot write the dataset");
}

std::size_t ResultsWriter::growingDataset(const std::string& path, std::size_t columns,
                                          std::size_t chunkRows, const std::string& units) {
  return growingDataset(
      path, columns == 0 ? std::vector<std::uint64_t>{} : std::vector<std::uint64_t>{columns},
      chunkRows, units);
}

std::size_t ResultsWriter::growingDataset(const std::string& path,
                                          const std::vector<std::uint64_t>& rowShape,
                                          std::size_t chunkRows, const std::string& units) {
  const auto [parentPath, name] = splitPath(path);
  const h5::Object& parent = impl_->group(parentPath);
  const h5::Where at{impl_->label, path};
  const int rank = 1 + static_cast<int>(rowShape.size());
  if (rank > kMaxGrowingRank) h5::fail(at, "has too many dimensions for a growing dataset");
  hsize_t dims[kMaxGrowingRank] = {0}, maxDims[kMaxGrowingRank] = {H5S_UNLIMITED},
          chunk[kMaxGrowingRank] = {std::max<hsize_t>(chunkRows, 1)};
  for (std::size_t i = 0; i < rowShape.size(); ++i) {
    dims[i + 1] = rowShape[i]; // an empty dimension: chunks of 1 need an unlimited maximum
    maxDims[i + 1] = rowShape[i] == 0 ? H5S_UNLIMITED : rowShape[i];
    chunk[i + 1] = std::max<hsize_t>(rowShape[i], 1);
  }
  h5::Handle space(h5::check(H5Screate_simple(rank, dims, maxDims), at, "cannot create its space"),
                   H5Sclose);
  h5::Handle dcpl(h5::check(H5Pcreate(H5P_DATASET_CREATE), at, "cannot create a property list"),
                  H5Pclose);
  h5::check(H5Pset_chunk(dcpl.get(), rank, chunk), at, "cannot set the chunk size");
  h5::Object ds{h5::Handle(h5::check(H5Dcreate2(parent.id(), name.c_str(), H5T_IEEE_F64LE,
                                                space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                                     at, "cannot create the dataset"),
                           H5Dclose),
                at};
  if (!units.empty()) h5::writeAttribute(ds, "units", units);
  impl_->growing.push_back({std::move(ds), {rowShape.begin(), rowShape.end()}});
  return impl_->growing.size() - 1;
}

void ResultsWriter::appendRows(std::size_t dataset, const double* rows, std::size_t n) {
  Growing& g = impl_->growing.at(dataset);
  if (n == 0) return;
  const h5::Where& at = g.dataset.at;
  const int rank = 1 + static_cast<int>(g.rowShape.size());
  hsize_t size[kMaxGrowingRank] = {g.rows + n}, start[kMaxGrowingRank] = {g.rows},
          count[kMaxGrowingRank] = {n};
  for (std::size_t i = 0; i < g.rowShape.size(); ++i) size[i + 1] = count[i + 1] = g.rowShape[i];
  h5::check(H5Dset_extent(g.dataset.id(), size), at, "cannot extend the dataset");
  h5::Handle file(h5::check(H5Dget_space(g.dataset.id()), at, "cannot get its space"), H5Sclose);
  h5::check(H5Sselect_hyperslab(file.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), at,
            "cannot select the new rows");
  h5::Handle memory(h5::check(H5Screate_simple(rank, count, nullptr), at, "cannot create a space"),
                    H5Sclose);
  h5::check(
      H5Dwrite(g.dataset.id(), H5T_NATIVE_DOUBLE, memory.get(), file.get(), H5P_DEFAULT, rows), at,
      "cannot write the rows");
  g.rows += n;
}

std::size_t ResultsWriter::reopenGrowing(const std::string& path, std::size_t rows) {
  const auto [parentPath, name] = splitPath(path);
  h5::Object ds = h5::openChild(impl_->group(parentPath), name);
  const h5::Where at = ds.at;
  h5::Handle space(h5::check(H5Dget_space(ds.id()), at, "cannot get its space"), H5Sclose);
  const int rank = h5::check(H5Sget_simple_extent_ndims(space.get()), at, "cannot get its rank");
  hsize_t dims[kMaxGrowingRank] = {0}, maxDims[kMaxGrowingRank] = {0};
  if (rank >= 1 && rank <= kMaxGrowingRank)
    h5::check(H5Sget_simple_extent_dims(space.get(), dims, maxDims), at, "cannot get its dims");
  if (rank < 1 || rank > kMaxGrowingRank || maxDims[0] != H5S_UNLIMITED || dims[0] < rows)
    h5::fail(at, "is not a growing dataset of at least " + std::to_string(rows) + " rows");
  dims[0] = rows;
  h5::check(H5Dset_extent(ds.id(), dims), at, "cannot cut the dataset");
  impl_->growing.push_back(
      {std::move(ds), std::vector<hsize_t>(dims + 1, dims + rank), static_cast<hsize_t>(rows)});
  return impl_->growing.size() - 1;
}

void ResultsWriter::overwrite(const std::string& path, const std::vector<double>& data,
                              const std::vector<std::uint64_t>& dims) {
  const auto [parentPath, name] = splitPath(path);
  const h5::Object& parent = impl_->group(parentPath);
  const std::vector<hsize_t> want = toHsize(dims, data.size(), path);
  if (h5::hasLink(parent, name)) {
    const h5::Object ds = h5::openChild(parent, name);
    h5::Handle space(h5::check(H5Dget_space(ds.id()), ds.at, "cannot get its space"), H5Sclose);
    std::vector<hsize_t> have(static_cast<std::size_t>(
        h5::check(H5Sget_simple_extent_ndims(space.get()), ds.at, "cannot get its rank")));
    h5::check(H5Sget_simple_extent_dims(space.get(), have.data(), nullptr), ds.at,
              "cannot get its dims");
    if (have == want) {
      h5::check(H5Dwrite(ds.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                ds.at, "cannot overwrite the dataset");
      return;
    }
    remove(path);
  }
  h5::writeDataset(parent, name, data.data(), want);
}

void ResultsWriter::remove(const std::string& path) {
  const auto [parentPath, name] = splitPath(path);
  const h5::Object& parent = impl_->group(parentPath);
  impl_->groups.erase(path);
  if (h5::hasLink(parent, name))
    h5::check(H5Ldelete(parent.id(), name.c_str(), H5P_DEFAULT), {impl_->label, path},
              "cannot remove it");
}

namespace {

/// Deletes the attribute `name` of `o`, if it has one.
void dropAttribute(const h5::Object& o, const std::string& name) {
  if (h5::hasAttribute(o, name))
    h5::check(H5Adelete(o.id(), name.c_str()), o.at, "cannot remove the attribute " + name);
}

} // namespace

void ResultsWriter::removeRootAttribute(const std::string& name) {
  dropAttribute(impl_->file, name);
}

std::size_t ResultsWriter::rowCount(std::size_t dataset) const {
  return static_cast<std::size_t>(impl_->growing.at(dataset).rows);
}

namespace {

/// Writes the attribute `name` of `o`, replacing one of that name.
template <class V> void replaceAttribute(const h5::Object& o, const std::string& name, const V& v) {
  dropAttribute(o, name);
  h5::writeAttribute(o, name, v);
}

} // namespace

void ResultsWriter::attribute(const std::string& path, const std::string& name,
                              const std::string& value) {
  impl_->withObject(path, [&](const h5::Object& o) { replaceAttribute(o, name, value); });
}

void ResultsWriter::attribute(const std::string& path, const std::string& name, double value) {
  impl_->withObject(path, [&](const h5::Object& o) { replaceAttribute(o, name, value); });
}

void ResultsWriter::attribute(const std::string& path, const std::string& name,
                              std::int64_t value) {
  impl_->withObject(path, [&](const h5::Object& o) { replaceAttribute(o, name, value); });
}

void ResultsWriter::save(const std::filesystem::path& file) {
  if (impl_->onDisk) throw std::logic_error("ResultsWriter::save: the writer streams to disk");
  const std::vector<unsigned char> image = h5::fileImage(impl_->file);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw ResultsFileError(file.string() + ": cannot create: " + std::strerror(errno));
  out.write(reinterpret_cast<const char*>(image.data()),
            static_cast<std::streamsize>(image.size()));
  out.flush();
  if (!out) throw ResultsFileError(file.string() + ": cannot write: " + std::strerror(errno));
}

void ResultsWriter::flush() {
  h5::check(H5Fflush(impl_->file.id(), H5F_SCOPE_GLOBAL), impl_->file.at, "cannot flush the file");
}

void ResultsWriter::close() {
  impl_->growing.clear();
  impl_->groups.clear();
  h5::closeFile(impl_->file);
}

} // namespace flexdyn::solve
