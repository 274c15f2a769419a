#include "solve/ResultsReader.hpp"

#include "synth/detail/Hdf5.hpp"

#include <algorithm>
#include <sstream>

namespace flexdyn::solve {

namespace h5 = synth::detail;

struct ResultsReader::Impl {
  std::optional<h5::Object> file;
  const h5::Object& root() const { return *file; }
};

namespace {

/// One line from a database error: "FILE: OBJECT: what" (HDF5's stack is left out).
[[noreturn]] void rethrow(const synth::DatabaseError& e) {
  std::string where = e.file();
  if (!e.object().empty() && e.object() != "/") where += ": " + e.object();
  throw ResultsReadError(where + ": " + e.message());
}

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '/');)
    if (!p.empty()) parts.push_back(p);
  return parts;
}

/// Opens the object at an absolute path, or nothing if a link on the way is missing.
std::optional<h5::Object> openPath(const h5::Object& root, const std::string& path) {
  const std::vector<std::string> parts = splitPath(path);
  if (parts.empty()) return std::nullopt;
  std::optional<h5::Object> cur;
  const h5::Object* parent = &root;
  for (const std::string& p : parts) {
    const H5I_type_t type = H5Iget_type(parent->id()); // the root is the file itself
    if ((type != H5I_GROUP && type != H5I_FILE) || !h5::hasLink(*parent, p)) return std::nullopt;
    cur.emplace(h5::openChild(*parent, p));
    parent = &*cur;
  }
  return cur;
}

void collect(const h5::Object& group, const std::string& prefix, std::vector<std::string>& out) {
  for (const std::string& name : h5::linkNames(group)) {
    if (H5Lexists(group.id(), name.c_str(), H5P_DEFAULT) <= 0 ||
        H5Oexists_by_name(group.id(), name.c_str(), H5P_DEFAULT) <= 0)
      continue; // dangling soft or external link
    const h5::Object child = h5::openChild(group, name);
    const H5I_type_t type = H5Iget_type(child.id());
    if (type == H5I_GROUP)
      collect(child, prefix + name + "/", out);
    else if (type == H5I_DATASET)
      out.push_back(prefix + name);
  }
}

std::string stringAttribute(const h5::Object& obj, const std::string& name) {
  if (!h5::hasAttribute(obj, name)) return "";
  try {
    return h5::readStringAttribute(obj, name);
  } catch (const synth::FormatError&) {
    return ""; // not a string: no label
  }
}

} // namespace

ResultsReader::ResultsReader(const std::filesystem::path& file)
    : impl_(std::make_unique<Impl>()), file_(file) {
  const h5::QuietErrors quiet;
  if (!std::filesystem::is_regular_file(file))
    throw ResultsReadError(file.string() + ": no such file");
  if (H5Fis_hdf5(file.c_str()) <= 0) throw ResultsReadError(file.string() + ": not an HDF5 file");
  try {
    impl_->file.emplace(h5::openReadOnly(file.string()));
  } catch (const synth::DatabaseError& e) {
    rethrow(e);
  }
  status_ = rootAttribute("status").value_or("complete");
  if (status_ == "running")
    throw ResultsReadError(file.string() + ": is incomplete: the run that wrote it did not finish "
                                           "(status running: it was killed, or is still running)");
  if (!hasDataset("/time"))
    throw ResultsReadError(file.string() + ": /time: is missing (not a results file)");
  ResultsSeries t = read("/time");
  if (t.dims.size() != 1 || t.values.empty())
    throw ResultsReadError(file.string() + ": /time: must be a 1-D dataset with samples");
  time_ = std::move(t.values);
  timeUnits_ = t.units.empty() ? rootAttribute("units_time").value_or("") : t.units;
}

ResultsReader::~ResultsReader() = default;

std::string ResultsReader::incompleteWarning() const {
  if (status_ == "complete") return "";
  std::ostringstream w;
  w.precision(10);
  w << file_.string() << ": status " << status_;
  if (const auto m = rootAttribute("status_message")) w << ": " << *m;
  w << " (results end at t = " << time_.back() << ")";
  return w.str();
}

bool ResultsReader::hasDataset(const std::string& path) const {
  const h5::QuietErrors quiet;
  try {
    const std::optional<h5::Object> o = openPath(impl_->root(), path);
    return o && H5Iget_type(o->id()) == H5I_DATASET;
  } catch (const synth::DatabaseError& e) {
    rethrow(e);
  }
}

std::vector<std::string> ResultsReader::datasets(const std::string& group) const {
  const h5::QuietErrors quiet;
  std::vector<std::string> out;
  try {
    if (splitPath(group).empty()) {
      collect(impl_->root(), "/", out);
    } else {
      const std::optional<h5::Object> g = openPath(impl_->root(), group);
      if (!g || H5Iget_type(g->id()) != H5I_GROUP) return {};
      std::string prefix = group;
      if (prefix.front() != '/') prefix.insert(prefix.begin(), '/');
      if (prefix.back() != '/') prefix += '/';
      collect(*g, prefix, out);
    }
  } catch (const synth::DatabaseError& e) {
    rethrow(e);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> ResultsReader::groups(const std::string& group) const {
  const h5::QuietErrors quiet;
  std::vector<std::string> out;
  try {
    const std::optional<h5::Object> g = openPath(impl_->root(), group);
    if (!g || H5Iget_type(g->id()) != H5I_GROUP) return {};
    for (const std::string& name : h5::linkNames(*g)) {
      if (H5Oexists_by_name(g->id(), name.c_str(), H5P_DEFAULT) <= 0) continue;
      if (H5Iget_type(h5::openChild(*g, name).id()) == H5I_GROUP) out.push_back(name);
    }
  } catch (const synth::DatabaseError& e) {
    rethrow(e);
  }
  return out;
}

std::optional<std::string> ResultsReader::rootAttribute(const std::string& name) const {
  const h5::QuietErrors quiet;
  try {
    if (!h5::hasAttribute(impl_->root(), name)) return std::nullopt;
    const std::string v = stringAttribute(impl_->root(), name);
    if (v.empty()) return std::nullopt;
    return v;
  } catch (const synth::DatabaseError& e) {
    rethrow(e);
  }
}

ResultsSeries ResultsReader::read(const std::string& path) const {
  const h5::QuietErrors quiet;
  ResultsSeries s;
  s.path = path;
  try {
    const std::vector<std::string> parts = splitPath(path);
    const std::optional<h5::Object> o = openPath(impl_->root(), path);
    if (!o || H5Iget_type(o->id()) != H5I_DATASET)
      throw ResultsReadError(file_.string() + ": " + path + ": no such dataset");
    std::string parentPath;
    for (size_t i = 0; i + 1 < parts.size(); ++i) parentPath += "/" + parts[i];
    const std::optional<h5::Object> parent =
        parentPath.empty() ? std::nullopt : openPath(impl_->root(), parentPath);
    h5::Array<double> a = h5::readDoubles(parent ? *parent : impl_->root(), parts.back());
    s.dims.assign(a.dims.begin(), a.dims.end());
    s.values = std::move(a.values);
    s.units = stringAttribute(*o, "units");
    std::stringstream cols(stringAttribute(*o, "columns"));
    for (std::string c; cols >> c;) s.columns.push_back(c);
  } catch (const synth::DatabaseError& e) {
    rethrow(e);
  }
  return s;
}

} // namespace flexdyn::solve
