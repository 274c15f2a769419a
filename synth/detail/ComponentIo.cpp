#include "synth/detail/ComponentIo.hpp"

#include "synth/ConsistencyChecks.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <regex>
#include <set>
#include <unordered_set>
#include <utility>

namespace flexdyn::synth::detail {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// "%.17g" of v: enough digits to show a value exactly.
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// "entry [i, j] is nan" for the first non-finite entry in storage (row-major) order.
template <class Derived> std::string firstNonFinite(const Eigen::DenseBase<Derived>& m) {
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      if (!std::isfinite(m(i, j)))
        return "entry [" + std::to_string(i) +
               (Derived::ColsAtCompileTime == 1 ? "" : ", " + std::to_string(j)) + "] is " +
               number(m(i, j));
  return "";
}

/// Throws ComponentError naming the file and the object (a dataset, or "@attribute").
struct Checker {
  Where at;
  void require(bool ok, const std::string& what) const {
    if (!ok) throw ComponentError(at.file, at.object, what);
  }
  void size(Eigen::Index actual, Eigen::Index expected, const std::string& what) const {
    require(actual == expected, "has " + std::to_string(actual) + " " + what + ", expected " +
                                    std::to_string(expected));
  }
  template <class Derived> void finite(const Eigen::DenseBase<Derived>& m) const {
    if (!m.derived().allFinite()) require(false, firstNonFinite(m) + "; values must be finite");
  }
  /// The checker of a dataset below this object ("name"), or of an attribute ("@name").
  Checker in(const std::string& name) const {
    return {{at.file, at.object + (name.starts_with("@") ? " " : "/") + name}};
  }
};

bool validName(const std::string& name) {
  static const std::regex re("[A-Za-z0-9_+\\-][A-Za-z0-9_.+\\-]*");
  return std::regex_match(name, re);
}

bool validNormalization(const std::string& s) {
  static const std::regex re("mass|max|grid:[0-9]+,[1-6]");
  return s.empty() || std::regex_match(s, re);
}

std::string utcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Units attributes, built from the file's unit names. "shape" stands for the units of one
// entry of modes/shapes (the DOF's units per unit modal coordinate).
struct UnitNames {
  std::string L, M, T, F;
  std::string frequency() const { return T == "s" ? "Hz" : "1/" + T; }
  std::string shape() const {
    return L + " (components 1-3), rad (components 4-6), per unit modal coordinate";
  }
  std::string inertia() const { return M + "*" + L + "^2"; }
  std::string massMatrix() const {
    return M + " (T-T), " + M + "*" + L + " (T-R), " + inertia() + " (R-R)";
  }
  std::string sixDirections() const { return M + " (1-3), " + inertia() + " (4-6)"; }
};

template <class Derived>
void writeMatrix(const Object& g, const std::string& name, const Eigen::MatrixBase<Derived>& m,
                 const std::string& units) {
  const RowMatrix rm = m; // HDF5 stores row-major
  writeChecksummedDataset(g, name, rm.data(),
                          {static_cast<hsize_t>(rm.rows()), static_cast<hsize_t>(rm.cols())},
                          units);
}

void writeVector(const Object& g, const std::string& name, const Eigen::VectorXd& v,
                 const std::string& units) {
  writeChecksummedDataset(g, name, v.data(), {static_cast<hsize_t>(v.size())}, units);
}

void writeInts(const Object& g, const std::string& name, const std::vector<std::int64_t>& v) {
  writeChecksummedDataset(g, name, v.data(), {static_cast<hsize_t>(v.size())});
}

/// A sparse matrix as the group `name` with CSC data, indices, indptr and shape (SciPy's layout).
void writeCsc(const Object& parent, const std::string& name, Eigen::SparseMatrix<double> m,
              const std::string& units) {
  m.makeCompressed(); // column-major: compressed storage is CSC
  const auto n = static_cast<std::size_t>(m.cols());
  const auto nnz = static_cast<std::size_t>(m.nonZeros());
  const std::vector<std::int64_t> indptr(m.outerIndexPtr(), m.outerIndexPtr() + n + 1);
  const std::vector<std::int64_t> indices(m.innerIndexPtr(), m.innerIndexPtr() + nnz);
  const std::vector<std::int64_t> shape{m.rows(), m.cols()};
  Object g = createGroup(parent, name);
  writeChecksummedDataset(g, "data", m.valuePtr(), {nnz}, units);
  writeInts(g, "indices", indices);
  writeInts(g, "indptr", indptr);
  writeInts(g, "shape", shape);
  g.h.close(g.at);
}

std::string shapeText(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + "]";
}

/// FormatError unless a has exactly `dims` (an empty `dims` accepts a scalar or [1]);
/// `meaning` names the dimensions, e.g. "[n_dof, n_modes]".
template <class T>
void expectDims(const Array<T>& a, const std::vector<hsize_t>& dims,
                const std::string& meaning = "") {
  const bool scalarOk = dims.empty() && a.values.size() == 1 && a.dims.size() <= 1;
  if (!scalarOk && a.dims != dims)
    fail<FormatError>(a.at, "has shape " + shapeText(a.dims) + ", expected " +
                                (dims.empty() ? "a scalar" : shapeText(dims)) +
                                (meaning.empty() ? "" : " " + meaning));
}

template <class T> hsize_t length(const Array<T>& a) {
  if (a.dims.size() != 1) fail<FormatError>(a.at, "is not one-dimensional");
  return a.dims[0];
}

template <class T> hsize_t rowsWithCols(const Array<T>& a, hsize_t cols) {
  if (a.dims.size() != 2 || a.dims[1] != cols)
    fail<FormatError>(a.at, "has shape " + shapeText(a.dims) + ", expected [n, " +
                                std::to_string(cols) + "]");
  return a.dims[0];
}

template <int Cols> Eigen::Matrix<double, Eigen::Dynamic, Cols> toMatrix(const Array<double>& a) {
  return Eigen::Map<const RowMatrix>(a.values.data(), static_cast<Eigen::Index>(a.dims[0]),
                                     static_cast<Eigen::Index>(a.dims[1]));
}

Eigen::VectorXd toVector(const Array<double>& a) {
  return Eigen::Map<const Eigen::VectorXd>(a.values.data(),
                                           static_cast<Eigen::Index>(a.values.size()));
}

template <int Cols>
Eigen::Matrix<double, Eigen::Dynamic, Cols>
readRows(const Object& g, const std::string& name, hsize_t rows, const std::string& meaning = "") {
  const Array<double> a = readFloat64(g, name);
  expectDims(a, {rows, static_cast<hsize_t>(Cols)}, meaning);
  return toMatrix<Cols>(a);
}

Eigen::VectorXd readVector(const Object& g, const std::string& name, hsize_t n,
                           const std::string& meaning = "") {
  const Array<double> a = readFloat64(g, name);
  expectDims(a, {n}, meaning);
  return toVector(a);
}

Eigen::SparseMatrix<double> readCsc(const Object& g, hsize_t n) {
  const Array<std::int64_t> shape = readInt64(g, "shape");
  expectDims(shape, {2});
  if (shape.values[0] != static_cast<std::int64_t>(n) ||
      shape.values[1] != static_cast<std::int64_t>(n))
    fail<FormatError>(shape.at, "is [" + std::to_string(shape.values[0]) + ", " +
                                    std::to_string(shape.values[1]) + "], expected [" +
                                    std::to_string(n) + ", " + std::to_string(n) + "] (n_dof)");
  const Array<std::int64_t> indptr = readInt64(g, "indptr");
  expectDims(indptr, {n + 1}, "[n_dof + 1]");
  const Array<double> data = readFloat64(g, "data");
  const Array<std::int64_t> indices = readInt64(g, "indices");
  const hsize_t nnz = length(data);
  expectDims(indices, {nnz}, "[nnz] (as data)");
  const auto& p = indptr.values;
  if (p[0] != 0 || p[n] != static_cast<std::int64_t>(nnz))
    fail<FormatError>(indptr.at, "must start at 0 and end at nnz = " + std::to_string(nnz) +
                                     " (it runs from " + std::to_string(p[0]) + " to " +
                                     std::to_string(p[n]) + ")");
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(nnz);
  std::vector<hsize_t> lastColumn(n, n); // the column that last used each row: duplicates
  for (hsize_t j = 0; j < n; ++j) {
    if (p[j + 1] < p[j] || p[j + 1] > p[n])
      fail<FormatError>(indptr.at, "entry [" + std::to_string(j + 1) +
                                       "] = " + std::to_string(p[j + 1]) +
                                       " is not within indptr[j]..nnz (must be non-decreasing)");
    for (auto k = p[j]; k < p[j + 1]; ++k) {
      const std::int64_t i = indices.values[static_cast<std::size_t>(k)];
      const std::string where = "entry [" + std::to_string(k) + "] (column " + std::to_string(j) +
                                ") has row index " + std::to_string(i);
      if (i < 0 || i >= static_cast<std::int64_t>(n))
        fail<FormatError>(indices.at, where + " outside 0.." + std::to_string(n - 1));
      if (std::exchange(lastColumn[static_cast<std::size_t>(i)], j) == j)
        fail<FormatError>(indices.at, where + " twice in that column");
      t.emplace_back(static_cast<int>(i), static_cast<int>(j),
                     data.values[static_cast<std::size_t>(k)]);
    }
  }
  Eigen::SparseMatrix<double> m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

std::string optionalString(const Object& g, const std::string& name) {
  return hasAttribute(g, name) ? readStringAttribute(g, name) : "";
}

void writeComplexMatrix(const Object& g, const std::string& name, const Eigen::MatrixXcd& m,
                        const std::string& units) {
  writeMatrix(g, name + "_real", m.real(), units);
  writeMatrix(g, name + "_imag", m.imag(), units);
}

Eigen::MatrixXcd readComplexMatrix(const Object& g, const std::string& name, hsize_t rows,
                                   hsize_t cols) {
  const Array<double> re = readFloat64(g, name + "_real"), im = readFloat64(g, name + "_imag");
  expectDims(re, {rows, cols});
  expectDims(im, {rows, cols});
  Eigen::MatrixXcd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  m.real() = toMatrix<Eigen::Dynamic>(re);
  m.imag() = toMatrix<Eigen::Dynamic>(im);
  return m;
}

void writeComplexModes(const Object& parent, const ComplexModes& x, const UnitNames& u) {
  Object g = createGroup(parent, "complex_modes");
  writeAttribute(g, "spin_rate", x.spinRate);
  writeAttribute(g, "coriolis", std::int64_t{x.coriolis});
  writeAttribute(g, "softening", std::int64_t{x.softening});
  writeAttribute(g, "stiffening", std::int64_t{x.stiffening});
  if (x.sturmCount) {
    writeAttribute(g, "sturm_count", *x.sturmCount);
    writeAttribute(g, "sturm_frequency_hz", x.sturmFrequencyHz);
  }
  writeChecksummedDataset(g, "spin_axis", x.spinAxis.data(), {3}, "1");
  writeChecksummedDataset(g, "spin_point", x.spinPoint.data(), {3}, u.L);
  writeVector(g, "frequency_hz", x.frequencyHz, u.frequency());
  writeMatrix(g, "eigenvalues", x.eigenvalues, "rad/" + u.T);
  writeVector(g, "damping", x.damping, "1");
  writeInts(g, "signature", x.signature);
  const std::string shapeUnits =
      u.L + " (components 1-3), rad (components 4-6), per unit complex modal coordinate";
  writeComplexMatrix(g, "shapes", x.shapes, shapeUnits);
  writeComplexMatrix(g, "left_shapes", x.leftShapes, shapeUnits);
  if (x.interface) {
    Object i = createGroup(g, "interface");
    writeAttribute(i, "grid", *x.interfaceGrid);
    const std::string per = " per unit complex modal coordinate";
    const std::string loads = u.F + " (1-3), " + u.F + "*" + u.L + " (4-6)";
    writeComplexMatrix(i, "gyroscopic", x.interface->gyroscopic, loads + " * " + u.T + per);
    writeComplexMatrix(i, "softening", x.interface->softening, loads + per);
    writeComplexMatrix(i, "reaction", x.interface->reaction, loads + per);
    writeChecksummedDataset(i, "steady_load", x.interface->steadyLoad.data(), {6}, loads);
    const ComplexInterface& ci = *x.interface;
    if (ci.steadyForce.size() > 0) { // G, K_c and f_c - K_c u_s, for section loads
      if (x.coriolis)
        writeCsc(i, "coriolis_matrix", ci.coriolisMatrix, u.massMatrix() + " /" + u.T);
      if (x.softening)
        writeCsc(i, "softening_matrix", ci.softeningMatrix, u.massMatrix() + " /" + u.T + "^2");
      writeVector(i, "steady_force", ci.steadyForce,
                  u.F + " (components 1-3), " + u.F + "*" + u.L + " (components 4-6)");
      writeVector(i, "steady_displacement", ci.steadyDisplacement,
                  u.L + " (components 1-3), rad (components 4-6)");
    }
    i.h.close(i.at);
  }
  g.h.close(g.at);
}

ComplexModes readComplexModes(const Object& parent, hsize_t nDof) {
  const Object g = openChild(parent, "complex_modes");
  ComplexModes x;
  x.spinRate = readDoubleAttribute(g, "spin_rate");
  x.coriolis = readIntAttribute(g, "coriolis") != 0;
  x.softening = readIntAttribute(g, "softening") != 0;
  x.stiffening = readIntAttribute(g, "stiffening") != 0;
  if (hasAttribute(g, "sturm_count")) {
    x.sturmCount = readIntAttribute(g, "sturm_count");
    x.sturmFrequencyHz = readDoubleAttribute(g, "sturm_frequency_hz");
  }
  x.spinAxis = readVector(g, "spin_axis", 3);
  x.spinPoint = readVector(g, "spin_point", 3);
  const Array<double> f = readFloat64(g, "frequency_hz");
  const hsize_t n = length(f);
  x.frequencyHz = toVector(f);
  x.eigenvalues = readRows<2>(g, "eigenvalues", n);
  x.damping = readVector(g, "damping", n);
  const Array<std::int64_t> sig = readInt64(g, "signature");
  expectDims(sig, {n});
  x.signature = sig.values;
  x.shapes = readComplexMatrix(g, "shapes", nDof, n);
  x.leftShapes = readComplexMatrix(g, "left_shapes", nDof, n);
  if (hasLink(g, "interface")) {
    const Object i = openChild(g, "interface");
    x.interfaceGrid = readIntAttribute(i, "grid");
    ComplexInterface ci;
    ci.gyroscopic = readComplexMatrix(i, "gyroscopic", 6, n);
    ci.softening = readComplexMatrix(i, "softening", 6, n);
    ci.reaction = readComplexMatrix(i, "reaction", 6, n);
    ci.steadyLoad = readVector(i, "steady_load", 6);
    if (hasLink(i, "steady_force")) {
      ci.steadyForce = readVector(i, "steady_force", nDof);
      ci.steadyDisplacement = readVector(i, "steady_displacement", nDof);
      const auto nd = static_cast<Eigen::Index>(nDof);
      ci.coriolisMatrix.resize(nd, nd);
      ci.softeningMatrix.resize(nd, nd);
      if (x.coriolis) ci.coriolisMatrix = readCsc(openChild(i, "coriolis_matrix"), nDof);
      if (x.softening) ci.softeningMatrix = readCsc(openChild(i, "softening_matrix"), nDof);
    }
    x.interface = std::move(ci);
  }
  return x;
}

/// The loads attribute: the 12 names in storage order, comma-separated.
std::string geometricLoadList() {
  std::string names;
  for (const std::string& n : geometricLoadNames()) names += (names.empty() ? "" : ",") + n;
  return names;
}

void writeGeometricStiffness(const Object& parent, const GeometricStiffness& k,
                             const UnitNames& u) {
  Object g = createGroup(parent, "geometric_stiffness");
  writeAttribute(g, "loads", geometricLoadList());
  const auto n = static_cast<hsize_t>(k.modalLoads.rows());
  std::vector<double> v;
  v.reserve(GeometricStiffness::kLoads * n * n);
  for (const Eigen::MatrixXd& m : k.invariants)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) v.push_back(m(i, j));
  const std::string per = " per unit lambda_p: lambda in " + u.L + "/" + u.T +
                          "^2 (accel_*), rad/" + u.T + "^2 (alpha_*), rad^2/" + u.T +
                          "^2 (products)";
  writeChecksummedDataset(g, "invariants", v.data(), {GeometricStiffness::kLoads, n, n},
                          u.M + "*shape^2/" + u.T + "^2" + per);
  writeMatrix(g, "modal_loads", k.modalLoads, u.M + "*" + u.L + "*shape/" + u.T + "^2" + per);
  if (!k.reactions.empty()) {
    std::vector<double> r;
    for (const Eigen::MatrixXd& m : k.reactions)
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    writeChecksummedDataset(g, "reactions", r.data(), {GeometricStiffness::kLoads, 6, n},
                            u.F + " (1-3), " + u.F + "*" + u.L + " (4-6) per unit shape" + per);
  }
  writeChecksummedDataset(g, "point", k.point.data(), {3}, u.L);
  g.h.close(g.at);
}

GeometricStiffness readGeometricStiffness(const Object& parent, hsize_t nModes) {
  const Object g = openChild(parent, "geometric_stiffness");
  const std::string expected = geometricLoadList();
  const std::string names = readStringAttribute(g, "loads");
  if (names != expected)
    fail<FormatError>(g.at,
                      "loads '" + names + "' are not the 12 loads in the order '" + expected + "'");
  GeometricStiffness k;
  constexpr auto P = static_cast<hsize_t>(GeometricStiffness::kLoads);
  const Array<double> inv = readFloat64(g, "invariants");
  expectDims(inv, {P, nModes, nModes});
  const auto n = static_cast<Eigen::Index>(nModes);
  for (hsize_t p = 0; p < P; ++p)
    k.invariants.push_back(
        Eigen::Map<const RowMatrix>(inv.values.data() + p * nModes * nModes, n, n));
  k.modalLoads = readRows<GeometricStiffness::kLoads>(g, "modal_loads", nModes);
  if (hasLink(g, "reactions")) { // older files have none: the reaction then lacks K_G's part
    const Array<double> r = readFloat64(g, "reactions");
    expectDims(r, {P, 6, nModes});
    for (hsize_t p = 0; p < P; ++p)
      k.reactions.push_back(Eigen::Map<const RowMatrix>(r.values.data() + p * 6 * nModes, 6, n));
  }
  k.point = readVector(g, "point", 3);
  return k;
}

void validateComplexModes(const Checker& ck, const ComplexModes& x, Eigen::Index nDof,
                          const std::unordered_set<std::int64_t>& ids) {
  const Eigen::Index n = x.frequencyHz.size();
  ck.in("@spin_rate")
      .require(std::isfinite(x.spinRate) && x.spinRate >= 0,
               "spin_rate must be finite and non-negative");
  ck.in("spin_axis")
      .require(x.spinAxis.allFinite() && std::abs(x.spinAxis.norm() - 1) < 1e-9,
               "must be a unit vector");
  ck.in("spin_point").finite(x.spinPoint);
  const Checker freq = ck.in("frequency_hz");
  freq.finite(x.frequencyHz);
  for (Eigen::Index i = 0; i < n; ++i) {
    freq.require(x.frequencyHz[i] > 0, "entry [" + std::to_string(i) + "] is not positive");
    if (i > 0)
      freq.require(x.frequencyHz[i] >= x.frequencyHz[i - 1],
                   "not ascending at pair " + std::to_string(i));
  }
  ck.in("eigenvalues").size(x.eigenvalues.rows(), n, "rows (n_pairs)");
  for (const char* s : {"shapes", "left_shapes"}) {
    const Eigen::MatrixXcd& m = s == std::string("shapes") ? x.shapes : x.leftShapes;
    ck.in(std::string(s) + "_real").size(m.rows(), nDof, "rows (n_dof)");
    ck.in(std::string(s) + "_real").size(m.cols(), n, "columns (n_pairs)");
    ck.in(std::string(s) + "_real").finite(m.real());
    ck.in(std::string(s) + "_imag").finite(m.imag());
  }
  ck.in("eigenvalues").finite(x.eigenvalues);
  ck.in("damping").size(x.damping.size(), n, "entries (n_pairs)");
  ck.in("damping").finite(x.damping);
  ck.in("damping").require((x.damping.array() >= 0).all(), "must be non-negative");
  ck.in("signature").size(static_cast<Eigen::Index>(x.signature.size()), n, "entries (n_pairs)");
  for (std::int64_t sg : x.signature)
    ck.in("signature").require(sg == 1 || sg == -1, "entries must be +1 or -1");
  if (x.sturmCount) ck.in("@sturm_count").require(*x.sturmCount >= 0, "sturm_count is negative");
  const auto& i = x.interface;
  if (!i) return;
  const Checker f = ck.in("interface");
  f.in("@grid").require(x.interfaceGrid && ids.count(*x.interfaceGrid) == 1,
                        "the interface grid is not in nodes/id");
  for (const auto& [name, m] : {std::pair{"gyroscopic", &i->gyroscopic},
                                {"softening", &i->softening},
                                {"reaction", &i->reaction}}) {
    f.in(std::string(name) + "_real").size(m->cols(), n, "columns (n_pairs)");
    f.in(std::string(name) + "_real").finite(m->real());
    f.in(std::string(name) + "_imag").finite(m->imag());
  }
  f.in("steady_load").finite(i->steadyLoad);
  if (i->steadyForce.size() == 0) return;
  f.in("steady_force").size(i->steadyForce.size(), nDof, "entries (n_dof)");
  f.in("steady_displacement").size(i->steadyDisplacement.size(), nDof, "entries (n_dof)");
  f.in("steady_force").finite(i->steadyForce);
  f.in("steady_displacement").finite(i->steadyDisplacement);
  for (const auto& [name, a] : {std::pair{"coriolis_matrix", &i->coriolisMatrix},
                                {"softening_matrix", &i->softeningMatrix}}) {
    const Checker m = f.in(std::string(name) + "/data");
    m.size(a->rows(), nDof, "rows (n_dof)");
    m.size(a->cols(), nDof, "columns (n_dof)");
    for (int k = 0; k < a->outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(*a, k); it; ++it)
        m.require(std::isfinite(it.value()), "has non-finite values");
  }
}

} // namespace

void validate(const ComponentModes& c, const std::string& file) {
  const Checker ck{{file, "/components/" + c.name}};
  ck.require(validName(c.name), "component name '" + c.name +
                                    "' must use letters, digits, _ - . + and not start with '.'");
  for (const std::string* u : {&c.units.length, &c.units.mass, &c.units.time, &c.units.force})
    ck.require(!u->empty(), "units must all be named (length, mass, time, force)");

  const auto nNodes = static_cast<Eigen::Index>(c.nodes.id.size());
  const auto nDof = static_cast<Eigen::Index>(c.dofs.size());
  const Eigen::Index nModes = c.frequencyHz.size();
  ck.in("nodes/xyz").size(c.nodes.xyz.rows(), nNodes, "rows (n_nodes)");
  ck.in("nodes/xyz").finite(c.nodes.xyz);
  std::unordered_set<std::int64_t> ids;
  for (std::size_t i = 0; i < c.nodes.id.size(); ++i)
    ck.in("nodes/id")
        .require(ids.insert(c.nodes.id[i]).second, "entry [" + std::to_string(i) + "]: grid " +
                                                       std::to_string(c.nodes.id[i]) +
                                                       " is listed twice");

  std::set<std::pair<std::int64_t, int>> seen;
  const Checker dofs = ck.in("dofs");
  for (std::size_t i = 0; i < c.dofs.size(); ++i) {
    const Dof& d = c.dofs[i];
    const std::string what = "row " + std::to_string(i) + ": dof (" + std::to_string(d.grid) +
                             ", " + std::to_string(d.component) + ")";
    dofs.require(d.component >= 0 && d.component <= 6, what + ": component is not 0..6");
    if (d.component == 0) // a scalar point: an id that is not a node
      dofs.require(ids.count(d.grid) == 0,
                   what + ": scalar point id is also a node (a grid in nodes/id)");
    else
      dofs.require(ids.count(d.grid) == 1, what + ": grid is not among the nodes (nodes/id)");
    dofs.require(seen.emplace(d.grid, d.component).second, what + " is listed twice");
  }

  ck.in("modes/generalized_mass").size(c.generalizedMass.size(), nModes, "entries (n_modes)");
  ck.in("modes/damping").size(c.damping.size(), nModes, "entries (n_modes)");
  ck.in("modes/shapes").size(c.shapes.rows(), nDof, "rows (n_dof)");
  ck.in("modes/shapes").size(c.shapes.cols(), nModes, "columns (n_modes)");
  if (c.viscousDamping) {
    const Checker b = ck.in("modes/viscous_damping");
    b.size(c.viscousDamping->rows(), nModes, "rows (n_modes)");
    b.size(c.viscousDamping->cols(), nModes, "columns (n_modes)");
    b.finite(*c.viscousDamping);
  }
  const Checker freq = ck.in("modes/frequency_hz");
  freq.finite(c.frequencyHz);
  for (Eigen::Index i = 1; i < nModes; ++i)
    freq.require(c.frequencyHz[i] >= c.frequencyHz[i - 1],
                 "not ascending at entry [" + std::to_string(i) + "]");
  const Checker gm = ck.in("modes/generalized_mass");
  gm.finite(c.generalizedMass);
  for (Eigen::Index i = 0; i < nModes; ++i)
    gm.require(c.generalizedMass[i] > 0, "entry [" + std::to_string(i) + "] is not positive");
  ck.in("modes/damping").finite(c.damping);
  for (Eigen::Index i = 0; i < nModes; ++i)
    ck.in("modes/damping")
        .require(c.damping[i] >= 0, "entry [" + std::to_string(i) + "] is negative");
  ck.in("modes/shapes").finite(c.shapes);

  const Checker mass = ck.in("mass/data");
  ck.in("mass/shape").size(c.mass.rows(), nDof, "rows (n_dof)");
  ck.in("mass/shape").size(c.mass.cols(), nDof, "columns (n_dof)");
  for (int k = 0; k < c.mass.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(c.mass, k); it; ++it)
      mass.require(std::isfinite(it.value()), "the entry of row " + std::to_string(it.row()) +
                                                  ", column " + std::to_string(it.col()) + " is " +
                                                  std::to_string(it.value()) +
                                                  "; values must be finite");
  const Worst asym = massAsymmetry(c.mass);
  if (asym.value > Tolerances::massSymmetry) {
    const auto i = asym.first, j = asym.second;
    mass.require(false, "the mass matrix is not symmetric: M[" + std::to_string(i) + ", " +
                            std::to_string(j) + "] = " + number(c.mass.coeff(i, j)) + " but M[" +
                            std::to_string(j) + ", " + std::to_string(i) +
                            "] = " + number(c.mass.coeff(j, i)) +
                            " (|M_ij - M_ji| / max|M| = " + number(asym.value) + ", tolerance " +
                            number(Tolerances::massSymmetry) + ")");
  }

  ck.in("rigid/mass")
      .require(std::isfinite(c.rigid.mass) && c.rigid.mass > 0,
               "the rigid mass " + number(c.rigid.mass) + " is not positive");
  ck.in("rigid/cg").finite(c.rigid.cg);
  ck.in("rigid/inertia").finite(c.rigid.inertia);
  ck.in("@spin_rate").require(std::isfinite(c.spinRate), "spin_rate is not finite");
  if (c.boundary == Boundary::Cantilever)
    ck.in("@interface_grid")
        .require(c.interfaceGrid.has_value(), "a cantilever component needs an interface grid");
  if (c.interfaceGrid)
    ck.in("@interface_grid")
        .require(ids.count(*c.interfaceGrid) == 1,
                 "interface grid " + std::to_string(*c.interfaceGrid) + " is not in nodes/id");
  ck.in("@normalization")
      .require(validNormalization(c.normalization),
               "normalization '" + c.normalization + "' is not mass, max or grid:G,C");
  ck.in("@rigid_body_modes")
      .require(c.rigidBodyModes >= 0 && c.rigidBodyModes <= nModes,
               "rigid_body_modes " + std::to_string(c.rigidBodyModes) +
                   " is not within 0..n_modes (" + std::to_string(nModes) + ")");
  if (c.sturmCount) ck.in("@sturm_count").require(*c.sturmCount >= 0, "sturm_count is negative");
  ck.in("@status").require(c.status == "complete" || c.status == "interrupted",
                           "status '" + c.status + "' is not complete or interrupted");

  if (const auto& p = c.participation) {
    ck.in("participation/modal_force").size(p->modalForce.rows(), nModes, "rows (n_modes)");
    ck.in("participation/modal_moment").size(p->modalMoment.rows(), nModes, "rows (n_modes)");
    ck.in("participation/effective_mass").size(p->effectiveMass.rows(), nModes, "rows (n_modes)");
    ck.in("participation/mpf").size(p->mpf.rows(), nModes, "rows (n_modes)");
    ck.in("participation/modal_force").finite(p->modalForce);
    ck.in("participation/modal_moment").finite(p->modalMoment);
    ck.in("participation/effective_mass").finite(p->effectiveMass);
    ck.in("participation/mpf").finite(p->mpf);
  }
  if (const auto& x = c.complexModes) validateComplexModes(ck.in("complex_modes"), *x, nDof, ids);
  if (const auto& k = c.geometricStiffness) {
    const Checker gs = ck.in("geometric_stiffness");
    gs.require(c.boundary == Boundary::Cantilever,
               "geometric_stiffness belongs to a cantilever component");
    gs.in("invariants")
        .size(static_cast<Eigen::Index>(k->invariants.size()), GeometricStiffness::kLoads, "loads");
    gs.in("reactions")
        .require(k->reactions.empty() ||
                     static_cast<Eigen::Index>(k->reactions.size()) == GeometricStiffness::kLoads,
                 "must have one matrix per load");
    for (const Eigen::MatrixXd& m : k->reactions) {
      gs.in("reactions").size(m.rows(), 6, "rows");
      gs.in("reactions").size(m.cols(), nModes, "columns (n_modes)");
      gs.in("reactions").finite(m);
    }
    for (const Eigen::MatrixXd& m : k->invariants) {
      gs.in("invariants").size(m.rows(), nModes, "rows (n_modes)");
      gs.in("invariants").size(m.cols(), nModes, "columns (n_modes)");
      gs.in("invariants").finite(m);
    }
    gs.in("modal_loads").size(k->modalLoads.rows(), nModes, "rows (n_modes)");
    gs.in("modal_loads").size(k->modalLoads.cols(), GeometricStiffness::kLoads, "columns");
    gs.in("modal_loads").finite(k->modalLoads);
    gs.in("point").finite(k->point);
  }
  if (const auto& t = c.campbell) {
    ck.in("campbell/frequency_hz")
        .size(t->frequencyHz.rows(), t->spinRates.size(), "rows (n_rates)");
    ck.in("campbell/spin_rate").finite(t->spinRates);
  }
  if (const auto& s = c.selection) {
    const Checker sel = ck.in("selection/modes");
    std::unordered_set<std::int64_t> picked;
    for (std::int64_t m : s->modes) {
      sel.require(m >= 0 && m < nModes,
                  "selected mode " + std::to_string(m) + " is not within 0..n_modes-1");
      sel.require(picked.insert(m).second, "mode " + std::to_string(m) + " is selected twice");
    }
    sel.require(!s->criterion.empty(), "selection criterion is empty");
    sel.require(std::isfinite(s->target) && std::isfinite(s->achieved),
                "selection target/achieved not finite");
  }
}

void writeComponentGroup(const Object& components, const ComponentModes& c) {
  const UnitNames u{c.units.length, c.units.mass, c.units.time, c.units.force};
  Object g = createGroup(components, c.name);
  writeAttribute(g, "boundary", std::string(toString(c.boundary)));
  if (c.interfaceGrid) writeAttribute(g, "interface_grid", *c.interfaceGrid);
  writeAttribute(g, "spin_rate", c.spinRate);
  writeAttribute(g, "source_deck", c.sourceDeck);
  if (!c.normalization.empty()) writeAttribute(g, "normalization", c.normalization);
  writeAttribute(g, "rigid_body_modes", static_cast<std::int64_t>(c.rigidBodyModes));
  if (c.sturmCount) writeAttribute(g, "sturm_count", *c.sturmCount);
  writeAttribute(g, "creator", c.provenance.creator);
  writeAttribute(g, "created_utc", utcNow());
  writeAttribute(g, "hdf5_version", libraryVersion());
  if (!c.provenance.cacheKey.empty()) writeAttribute(g, "cache_key", c.provenance.cacheKey);
  writeAttribute(g, "status", c.status);
  if (!c.statusMessage.empty()) writeAttribute(g, "status_message", c.statusMessage);

  {
    Object nodes = createGroup(g, "nodes");
    writeInts(nodes, "id", c.nodes.id);
    writeMatrix(nodes, "xyz", c.nodes.xyz, u.L);
    nodes.h.close(nodes.at);
  }
  {
    std::vector<std::int64_t> dofs;
    dofs.reserve(2 * c.dofs.size());
    for (const Dof& d : c.dofs) dofs.insert(dofs.end(), {d.grid, d.component});
    writeChecksummedDataset(g, "dofs", dofs.data(), {c.dofs.size(), 2});
  }
  {
    Object modes = createGroup(g, "modes");
    writeVector(modes, "frequency_hz", c.frequencyHz, u.frequency());
    writeVector(modes, "generalized_mass", c.generalizedMass, u.M + "*shape^2");
    writeVector(modes, "damping", c.damping, "1");
    writeMatrix(modes, "shapes", c.shapes, u.shape());
    if (c.viscousDamping) // optional: CDAMP dampers
      writeMatrix(modes, "viscous_damping", *c.viscousDamping, u.M + "/" + u.T + "*shape^2");
    modes.h.close(modes.at);
  }
  writeCsc(g, "mass", c.mass, u.massMatrix());
  {
    Object rigid = createGroup(g, "rigid");
    writeChecksummedDataset(rigid, "mass", &c.rigid.mass, {}, u.M);
    writeChecksummedDataset(rigid, "cg", c.rigid.cg.data(), {3}, u.L);
    writeMatrix(rigid, "inertia", c.rigid.inertia, u.inertia());
    rigid.h.close(rigid.at);
  }
  if (const auto& p = c.participation) {
    Object part = createGroup(g, "participation");
    writeMatrix(part, "modal_force", p->modalForce, u.M + "*shape");
    writeMatrix(part, "modal_moment", p->modalMoment, u.M + "*" + u.L + "*shape");
    writeMatrix(part, "effective_mass", p->effectiveMass, u.sixDirections());
    writeMatrix(part, "mpf", p->mpf, "1");
    part.h.close(part.at);
  }
  if (const auto& x = c.complexModes) writeComplexModes(g, *x, u);
  if (const auto& k = c.geometricStiffness) writeGeometricStiffness(g, *k, u);
  if (const auto& t = c.campbell) {
    Object cg = createGroup(g, "campbell");
    writeVector(cg, "spin_rate", t->spinRates, "rad/" + u.T);
    writeMatrix(cg, "frequency_hz", t->frequencyHz, u.frequency());
    cg.h.close(cg.at);
  }
  if (const auto& s = c.selection) {
    Object sel = createGroup(g, "selection");
    writeInts(sel, "modes", s->modes);
    Object modes = openChild(sel, "modes");
    writeAttribute(modes, "criterion", s->criterion);
    writeAttribute(modes, "target", s->target);
    writeAttribute(modes, "achieved", s->achieved);
    writeAttribute(modes, "index_base", std::int64_t{0});
    modes.h.close(modes.at);
    sel.h.close(sel.at);
  }
  g.h.close(g.at);
}

ComponentModes readComponentGroup(const Object& g, const std::string& name, const Units& units) {
  ComponentModes c;
  c.name = name;
  c.units = units;
  const std::string boundary = readStringAttribute(g, "boundary");
  const auto b = boundaryFromString(boundary);
  if (!b)
    fail<FormatError>(g.at, "boundary '" + boundary +
                                "' is not free-free, cantilever or "
                                "constrained");
  c.boundary = *b;
  if (hasAttribute(g, "interface_grid")) c.interfaceGrid = readIntAttribute(g, "interface_grid");
  c.spinRate = readDoubleAttribute(g, "spin_rate");
  c.sourceDeck = optionalString(g, "source_deck");
  c.normalization = optionalString(g, "normalization");
  if (hasAttribute(g, "rigid_body_modes")) {
    const std::int64_t r = readIntAttribute(g, "rigid_body_modes");
    if (r < 0 || r > std::numeric_limits<int>::max())
      fail<FormatError>({g.at.file, g.at.object + " @rigid_body_modes"},
                        std::to_string(r) + " is not a number of modes");
    c.rigidBodyModes = static_cast<int>(r);
  }
  if (hasAttribute(g, "sturm_count")) c.sturmCount = readIntAttribute(g, "sturm_count");
  c.provenance = {optionalString(g, "creator"), optionalString(g, "created_utc"),
                  optionalString(g, "hdf5_version"), optionalString(g, "cache_key")};
  if (hasAttribute(g, "status")) c.status = readStringAttribute(g, "status");
  c.statusMessage = optionalString(g, "status_message");

  {
    const Object nodes = openChild(g, "nodes");
    const Array<std::int64_t> id = readInt64(nodes, "id");
    c.nodes.id = id.values;
    c.nodes.xyz = readRows<3>(nodes, "xyz", length(id), "[n_nodes, 3] (n_nodes from nodes/id)");
  }
  const Array<std::int64_t> dofs = readInt64(g, "dofs");
  const hsize_t nDof = rowsWithCols(dofs, 2);
  for (hsize_t i = 0; i < nDof; ++i) {
    const std::int64_t component = dofs.values[2 * i + 1];
    if (component < 0 || component > 6)
      fail<FormatError>(dofs.at, "row " + std::to_string(i) + ": component " +
                                     std::to_string(component) + " is not 0..6");
    c.dofs.push_back({dofs.values[2 * i], static_cast<int>(component)});
  }

  const Object modes = openChild(g, "modes");
  const Array<double> freq = readFloat64(modes, "frequency_hz");
  const hsize_t nModes = length(freq);
  c.frequencyHz = toVector(freq);
  const std::string perMode = "[n_modes] (n_modes from modes/frequency_hz)";
  c.generalizedMass = readVector(modes, "generalized_mass", nModes, perMode);
  c.damping = readVector(modes, "damping", nModes, perMode);
  {
    const Array<double> shapes = readFloat64(modes, "shapes");
    expectDims(shapes, {nDof, nModes}, "[n_dof, n_modes] (n_dof from dofs)");
    c.shapes = toMatrix<Eigen::Dynamic>(shapes);
  }
  if (hasLink(modes, "viscous_damping")) {
    const Array<double> b = readFloat64(modes, "viscous_damping");
    expectDims(b, {nModes, nModes}, "[n_modes, n_modes]");
    c.viscousDamping = toMatrix<Eigen::Dynamic>(b);
  }
  c.mass = readCsc(openChild(g, "mass"), nDof);
  {
    const Object rigid = openChild(g, "rigid");
    const Array<double> m = readFloat64(rigid, "mass");
    expectDims(m, {});
    c.rigid.mass = m.values[0];
    c.rigid.cg = readVector(rigid, "cg", 3);
    c.rigid.inertia = readRows<3>(rigid, "inertia", 3);
  }
  if (hasLink(g, "participation")) {
    const Object part = openChild(g, "participation");
    c.participation = Participation{
        readRows<3>(part, "modal_force", nModes), readRows<3>(part, "modal_moment", nModes),
        readRows<6>(part, "effective_mass", nModes), readRows<6>(part, "mpf", nModes)};
  }
  if (hasLink(g, "complex_modes")) c.complexModes = readComplexModes(g, nDof);
  if (hasLink(g, "geometric_stiffness")) c.geometricStiffness = readGeometricStiffness(g, nModes);
  if (hasLink(g, "campbell")) {
    const Object cg = openChild(g, "campbell");
    const Array<double> rates = readFloat64(cg, "spin_rate");
    CampbellTable t;
    t.spinRates = toVector(rates);
    const Array<double> f = readFloat64(cg, "frequency_hz");
    if (f.dims.size() != 2 || f.dims[0] != length(rates))
      fail<FormatError>(f.at, "has shape " + shapeText(f.dims) + ", expected [n_rates, n]");
    t.frequencyHz = toMatrix<Eigen::Dynamic>(f);
    c.campbell = std::move(t);
  }
  if (hasLink(g, "selection")) {
    const Object sel = openChild(g, "selection");
    const Array<std::int64_t> picked = readInt64(sel, "modes");
    if (picked.dims.size() != 1) fail<FormatError>(picked.at, "is not one-dimensional");
    const Object m = openChild(sel, "modes");
    c.selection = Selection{picked.values, readStringAttribute(m, "criterion"),
                            readDoubleAttribute(m, "target"), readDoubleAttribute(m, "achieved")};
    // A writer may store 1-based mode numbers (MATLAB) if it says so.
    const std::int64_t base = hasAttribute(m, "index_base") ? readIntAttribute(m, "index_base") : 0;
    if (base != 0 && base != 1) fail<FormatError>(m.at, "index_base is neither 0 nor 1");
    for (std::int64_t& k : c.selection->modes) {
      if (k < base) // also keeps k - base from overflowing
        fail<FormatError>(picked.at, "mode " + std::to_string(k) + " is below index_base " +
                                         std::to_string(base));
      k -= base;
    }
  }
  try {
    validate(c, g.at.file);
  } catch (const ComponentError& e) {
    throw FormatError(e.file(), e.object(), e.message());
  }
  return c;
}

} // namespace flexdyn::synth::detail
