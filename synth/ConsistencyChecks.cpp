#include "synth/ConsistencyChecks.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace flexdyn::synth {
namespace {

void keepWorst(Worst& w, double value, Eigen::Index first, Eigen::Index second = -1) {
  if (value > w.value || w.first < 0) w = {value, first, second};
}

/// Row of (grid, component) among the DOFs, -1 if absent.
Eigen::Index dofRow(const std::vector<Dof>& dofs, std::int64_t grid, int component) {
  for (std::size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i] == Dof{grid, component}) return static_cast<Eigen::Index>(i);
  return -1;
}

Worst normalizationError(const ComponentModes& c, const Eigen::VectorXd& g) {
  Worst w;
  const std::string& how = c.normalization;
  Eigen::Index unitRow = -1;
  if (how.starts_with("grid:")) { // grid:G,C
    std::int64_t grid = 0;
    int component = 0;
    const char* end = how.data() + how.size();
    const auto [p, e1] = std::from_chars(how.data() + 5, end, grid);
    if (e1 == std::errc() && p < end && *p == ',') std::from_chars(p + 1, end, component);
    unitRow = dofRow(c.dofs, grid, component);
    if (unitRow < 0) return {std::numeric_limits<double>::infinity(), -1, -1};
  } else if (how != "mass" && how != "max") {
    return w; // no normalisation stated: nothing to measure
  }
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    const double massError = std::abs(g[i] - 1);
    double e = massError;
    if (how == "max") {
      Eigen::Index k = 0;
      if (c.shapes.rows() > 0) c.shapes.col(i).cwiseAbs().maxCoeff(&k);
      e = c.shapes.rows() > 0 ? std::abs(c.shapes(k, i) - 1) : 1; // no entry can be 1
    } else if (unitRow >= 0) {
      e = std::min(std::abs(c.shapes(unitRow, i) - 1), massError);
    }
    keepWorst(w, e, i);
  }
  return w;
}

} // namespace

Worst massAsymmetry(const Eigen::SparseMatrix<double>& m) {
  Worst w{0, -1, -1};
  double largest = 0;
  for (int k = 0; k < m.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, k); it; ++it)
      largest = std::max(largest, std::abs(it.value()));
  if (largest == 0) return w;
  const Eigen::SparseMatrix<double> d = m - Eigen::SparseMatrix<double>(m.transpose());
  for (int k = 0; k < d.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d, k); it; ++it)
      keepWorst(w, std::abs(it.value()) / largest, it.row(), it.col());
  if (w.first >= 0 && !(w.value > 0)) w = {w.value, -1, -1}; // exactly symmetric
  return w;
}

ModalMassMeasures modalMassMeasures(const ComponentModes& c) {
  constexpr Eigen::Index kBlock = 64;
  const Eigen::Index n = c.shapes.cols();
  Eigen::MatrixXd G(n, n);
  for (Eigen::Index b = 0; b < n; b += kBlock) {
    const Eigen::Index w = std::min(kBlock, n - b);
    const Eigen::MatrixXd mPhi = c.mass * c.shapes.middleCols(b, w);
    G.middleCols(b, w).noalias() = c.shapes.transpose() * mPhi;
  }
  ModalMassMeasures out;
  const Eigen::VectorXd g = G.diagonal();
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(g[i] > 0)) {
      out.nonPositiveMode = i;
      return out;
    }
  for (Eigen::Index i = 0; i < n; ++i) {
    keepWorst(out.generalizedMass, std::abs(g[i] - c.generalizedMass[i]) / g[i], i);
    for (Eigen::Index j = i + 1; j < n; ++j)
      keepWorst(out.orthogonality, std::abs(0.5 * (G(i, j) + G(j, i))) / std::sqrt(g[i] * g[j]), i,
                j);
  }
  out.normalization = normalizationError(c, g);
  return out;
}

double rigidPropertiesError(const ComponentModes& c) {
  const RigidProperties r = rigidBodyProperties(c.mass, c.dofs, c.nodes);
  const RigidProperties& s = c.rigid;
  const double inertia = r.inertia.norm();
  const double gyration = std::sqrt(inertia / r.mass);
  const auto relative = [](double diff, double scale) { return scale > 0 ? diff / scale : diff; };
  return std::max({relative(std::abs(s.mass - r.mass), r.mass),
                   relative((s.cg - r.cg).norm(), std::max(r.cg.norm(), gyration)),
                   relative((s.inertia - r.inertia).norm(), inertia)});
}

} // namespace flexdyn::synth
