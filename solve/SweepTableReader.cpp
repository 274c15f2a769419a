#include "solve/SweepTableReader.hpp"

#include "synth/detail/Hdf5.hpp"

#include <cmath>
#include <sstream>

namespace flexdyn::solve {

namespace h5 = synth::detail;

namespace {

std::vector<std::string> splitOn(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string s; std::getline(ss, s, sep);)
    if (!s.empty()) out.push_back(s);
  return out;
}

/// The object at an absolute path; FormatError naming it when a link is missing.
h5::Object openPath(const h5::Object& root, const std::string& path) {
  std::optional<h5::Object> cur;
  for (const std::string& p : splitOn(path, '/')) cur.emplace(h5::openChild(cur ? *cur : root, p));
  return std::move(*cur);
}

bool exists(const h5::Object& root, const std::string& path) {
  const h5::Object* parent = &root;
  std::optional<h5::Object> cur;
  for (const std::string& p : splitOn(path, '/')) {
    if (!h5::hasLink(*parent, p)) return false;
    cur.emplace(h5::openChild(*parent, p));
    parent = &*cur;
  }
  return true;
}

/// A float64 dataset of `rows` rows (and any columns), row-major.
std::vector<double> doubles(const h5::Object& root, const std::string& path, std::size_t rows) {
  const h5::Object parent = openPath(root, path.substr(0, path.rfind('/')));
  h5::Array<double> a = h5::readFloat64(parent, path.substr(path.rfind('/') + 1));
  if (a.dims.empty() || a.dims[0] != rows)
    throw synth::FormatError(a.at.file, path,
                             "has " + std::to_string(a.dims.empty() ? 0 : a.dims[0]) +
                                 " rows, the table " + std::to_string(rows) + " cases",
                             "");
  return std::move(a.values);
}

std::vector<std::int64_t> ints(const h5::Object& root, const std::string& path, std::size_t rows) {
  const h5::Object parent = openPath(root, path.substr(0, path.rfind('/')));
  h5::Array<std::int64_t> a = h5::readInt64(parent, path.substr(path.rfind('/') + 1));
  if (a.dims.empty() || a.dims[0] != rows)
    throw synth::FormatError(a.at.file, path, "does not have " + std::to_string(rows) + " rows",
                             "");
  return std::move(a.values);
}

/// A 1-D dataset of strings (variable- or fixed-length), `rows` long.
std::vector<std::string> strings(const h5::Object& root, const std::string& path,
                                 std::size_t rows) {
  const h5::Object d = openPath(root, path);
  const h5::Where& at = d.at;
  const h5::Handle type(h5::check(H5Dget_type(d.id()), at, "type"), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) h5::fail<synth::FormatError>(at, "is not strings");
  const h5::Handle space(h5::check(H5Dget_space(d.id()), at, "space"), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0 || static_cast<std::size_t>(n) != rows)
    h5::fail<synth::FormatError>(at, "does not have " + std::to_string(rows) + " rows");
  std::vector<std::string> out(rows);
  if (H5Tis_variable_str(type.get()) > 0) {
    const h5::Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    std::vector<char*> raw(rows, nullptr);
    h5::check(H5Dread(d.id(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), at, "read");
    for (std::size_t i = 0; i < rows; ++i) out[i] = raw[i] ? raw[i] : "";
    H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, raw.data());
  } else {
    const std::size_t size = H5Tget_size(type.get());
    std::vector<char> raw(rows * size + 1, '\0');
    h5::check(H5Dread(d.id(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), at, "read");
    for (std::size_t i = 0; i < rows; ++i)
      out[i] = std::string(raw.data() + i * size, strnlen(raw.data() + i * size, size));
  }
  return out;
}

std::string stringAttribute(const h5::Object& obj, const std::string& name) {
  return h5::hasAttribute(obj, name) ? h5::readStringAttribute(obj, name) : "";
}

/// The links of a group in creation order when it tracks it, else by name.
std::vector<std::string> linksInOrder(const h5::Object& group) {
  std::vector<std::string> names;
  const auto add = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->push_back(name);
    return 0;
  };
  hsize_t idx = 0;
  if (H5Literate(group.id(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, add, &names) >= 0) return names;
  H5Eclear2(H5E_DEFAULT);
  return h5::linkNames(group);
}

} // namespace

std::string SweepTable::attribute(const std::string& name) const {
  const auto it = attributes.find(name);
  return it == attributes.end() ? "" : it->second;
}

bool isSweepTable(const std::filesystem::path& file) {
  const h5::QuietErrors quiet;
  if (!std::filesystem::is_regular_file(file) || H5Fis_hdf5(file.c_str()) <= 0) return false;
  try {
    return stringAttribute(h5::openReadOnly(file.string()), "kind") == "sweep";
  } catch (const synth::DatabaseError&) {
    return false;
  }
}

SweepTable readSweepTable(const std::filesystem::path& file) {
  const h5::QuietErrors quiet;
  SweepTable t;
  t.file = file;
  try {
    const h5::Object root = h5::openReadOnly(file.string());
    for (const char* a :
         {"format", "kind", "tool_version", "command", "sweep_file", "sweep", "scenario_file",
          "scenario", "units_length", "units_mass", "units_time", "units_force", "status"})
      t.attributes[a] = stringAttribute(root, a);
    for (const char* c : {"cases", "ok", "failed", "interrupted", "not_run"})
      t.counts[c] = h5::readIntAttribute(root, c);
    const auto n = static_cast<std::size_t>(t.counts["cases"]);
    t.index = ints(root, "/cases/index", n);
    t.status = strings(root, "/cases/status", n);
    t.message = strings(root, "/cases/message", n);
    if (exists(root, "/inputs")) {
      const h5::Object inputs = openPath(root, "/inputs");
      for (const std::string& name : linksInOrder(inputs)) {
        const h5::Object d = h5::openChild(inputs, name);
        t.inputs.push_back({name, stringAttribute(d, "key"), stringAttribute(d, "kind"),
                            stringAttribute(d, "units"), doubles(root, "/inputs/" + name, n)});
      }
    }
    for (const std::string& P :
         splitOn(stringAttribute(openPath(root, "/peaks"), "datasets"), '\n')) {
      SweepPeaks p;
      p.path = P;
      const h5::Object peak = openPath(root, "/peaks" + P + "/peak");
      p.columns = splitOn(stringAttribute(peak, "columns"), ' ');
      p.units = stringAttribute(peak, "units");
      p.peak = doubles(root, "/peaks" + P + "/peak", n);
      p.signedValue = doubles(root, "/peaks" + P + "/signed", n);
      p.time = doubles(root, "/peaks" + P + "/time", n);
      if (p.columns.empty() && n > 0) // a 1-D history's single column
        for (std::size_t c = 0; c < p.peak.size() / n; ++c)
          p.columns.push_back(p.peak.size() == n ? "value" : std::to_string(c + 1));
      const std::size_t k = p.columns.size();
      if (n > 0 && p.peak.size() != n * k)
        throw ResultsReadError(file.string() + ": /peaks" + P +
                               "/peak: " + std::to_string(p.peak.size() / n) +
                               " columns, its attribute " + std::to_string(k));
      p.envelopePeak = doubles(root, "/envelope" + P + "/peak", k);
      p.envelopeSigned = doubles(root, "/envelope" + P + "/signed", k);
      p.envelopeTime = doubles(root, "/envelope" + P + "/time", k);
      p.envelopeCase = ints(root, "/envelope" + P + "/case", k);
      t.peaks.push_back(std::move(p));
    }
    t.attitudeErrorPeak = doubles(root, "/attitude_error/peak", n);
    t.attitudeErrorTime = doubles(root, "/attitude_error/time", n);
    t.attitudeErrorSource = stringAttribute(openPath(root, "/attitude_error/peak"), "source");
    t.envelopeAttitudeError = doubles(root, "/envelope/attitude_error/peak", 1)[0];
    t.envelopeAttitudeErrorTime = doubles(root, "/envelope/attitude_error/time", 1)[0];
    t.envelopeAttitudeErrorCase = ints(root, "/envelope/attitude_error/case", 1)[0];
  } catch (const synth::DatabaseError& e) {
    std::string where = e.file();
    if (!e.object().empty() && e.object() != "/") where += ": " + e.object();
    throw ResultsReadError(where + ": " + e.message());
  }
  return t;
}

} // namespace flexdyn::solve
