#include "synth/ModalGain.hpp"

#include <algorithm>
#include <cmath>

namespace flexdyn::synth {

namespace {

/// Row of (grid, component) in the shapes, or -1 when the DOF is not stored (zero motion).
Eigen::Index dofRow(const ComponentModes& c, std::int64_t grid, int component) {
  for (size_t k = 0; k < c.dofs.size(); ++k)
    if (c.dofs[k].grid == grid && c.dofs[k].component == component)
      return static_cast<Eigen::Index>(k);
  return -1;
}

void requireGrid(const ComponentModes& c, std::int64_t grid, const char* role) {
  if (std::find(c.nodes.id.begin(), c.nodes.id.end(), grid) == c.nodes.id.end())
    throw ParticipationError(std::string(role) + " grid " + std::to_string(grid) +
                             " is not in component '" + c.name + "'");
}

} // namespace

ModalGain modalGain(const ComponentModes& c, const ModalGainRequest& request) {
  if (c.boundary == Boundary::Cantilever)
    throw ParticipationError(
        "component '" + c.name + "' is a cantilever" +
        (c.interfaceGrid ? " clamped at grid " + std::to_string(*c.interfaceGrid) : "") +
        ": the modal gain ranks the elastic modes of a free station (free-free, or constrained "
        "with rigid-body modes); rank a cantilever by MPF at its clamped grid");
  if (c.boundary == Boundary::Constrained && c.rigidBodyModes <= 0)
    throw ParticipationError(
        "component '" + c.name +
        "' is constrained without rigid-body modes: its constraints hold it like a clamp, so "
        "its modes are not a free station's and the modal gain does not rank them; rank it by "
        "MPF at its interface grid");
  requireGrid(c, request.forcingGrid, "forcing");
  requireGrid(c, request.attachGrid, "attachment");
  if (request.forcing.empty() || request.attach.empty())
    throw ParticipationError("modal gain needs at least one forcing and one attachment direction");

  ModalGain g;
  g.component = c.name;
  g.request = request;
  g.modes = elasticModes(c);
  if (g.modes.empty())
    throw ParticipationError("component '" + c.name + "' has no elastic modes to rank");

  std::vector<Eigen::Index> rowsA, rowsF;
  for (const Direction d : request.attach)
    rowsA.push_back(dofRow(c, request.attachGrid, index(d) + 1));
  for (const Direction d : request.forcing)
    rowsF.push_back(dofRow(c, request.forcingGrid, index(d) + 1));
  for (const Direction a : request.attach)
    for (const Direction f : request.forcing)
      g.pairLabels.push_back(std::string(toString(a)) + "/" + std::string(toString(f)));

  const auto n = static_cast<Eigen::Index>(g.modes.size());
  const auto np = static_cast<Eigen::Index>(rowsA.size() * rowsF.size());
  g.frequencyHz.resize(n);
  g.gain.resize(n, np);
  // Scale of each pair: the mode's largest translation or rotation anywhere, so that a pair no
  // mode couples (|G| at round-off) is recognised in its own units.
  Eigen::VectorXd scale = Eigen::VectorXd::Zero(np);
  const double twoPi = 2.0 * 3.14159265358979323846;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index i = g.modes[static_cast<size_t>(k)];
    const Eigen::VectorXd phi = c.shapes.col(i);
    const double meq = phi.dot(c.mass * phi);
    if (!(meq > 0))
      throw ParticipationError("component '" + c.name + "': mode " + std::to_string(i + 1) +
                               " has generalized mass " + std::to_string(meq) + " (must be > 0)");
    const double w2 = std::pow(twoPi * c.frequencyHz[i], 2);
    g.frequencyHz[k] = c.frequencyHz[i];
    double largest[2] = {0, 0}; // translations, rotations
    for (size_t r = 0; r < c.dofs.size(); ++r) {
      const int kind = c.dofs[r].component <= 3 ? 0 : 1;
      largest[kind] = std::max(largest[kind], std::abs(phi[static_cast<Eigen::Index>(r)]));
    }
    for (size_t p = 0; p < rowsA.size(); ++p)
      for (size_t q = 0; q < rowsF.size(); ++q) {
        const double pa = rowsA[p] >= 0 ? phi[rowsA[p]] : 0.0;
        const double pf = rowsF[q] >= 0 ? phi[rowsF[q]] : 0.0;
        const auto j = static_cast<Eigen::Index>(p * rowsF.size() + q);
        g.gain(k, j) = pa * pf / (meq * w2); // modal flexibility of the pair
        scale[j] += largest[index(request.attach[p]) > 2] * largest[index(request.forcing[q]) > 2] /
                    (meq * w2);
      }
  }
  g.fraction = Eigen::MatrixXd::Zero(n, np);
  for (Eigen::Index j = 0; j < np; ++j) {
    const double total = g.gain.col(j).cwiseAbs().sum();
    if (total > 1e-10 * scale[j]) g.fraction.col(j) = g.gain.col(j).cwiseAbs() / total;
  }
  g.score = g.fraction.rowwise().maxCoeff();
  return g;
}

} // namespace flexdyn::synth
