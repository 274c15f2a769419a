#include "solve/AppendageInvariants.hpp"

#include "synth/ModalInvariants.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace flexdyn::solve {

namespace {

Eigen::MatrixXd columns(const synth::ComponentModes& c, const std::vector<std::int64_t>& modes) {
  Eigen::MatrixXd P(c.shapes.rows(), static_cast<Eigen::Index>(modes.size()));
  for (std::size_t j = 0; j < modes.size(); ++j) {
    if (modes[j] < 0 || modes[j] >= c.shapes.cols())
      throw std::invalid_argument("component " + c.name + ": mode " + std::to_string(modes[j] + 1) +
                                  " is not stored");
    P.col(static_cast<Eigen::Index>(j)) = c.shapes.col(modes[j]);
  }
  return P;
}

/// [D Psi]^T M [D Psi]; symmetrised unless M is only some rows of the mass matrix (a part).
BodyInvariants assemble(const Eigen::MatrixXd& D, const Eigen::MatrixXd& Psi,
                        const Eigen::SparseMatrix<double>& M, const Eigen::Vector3d& point,
                        bool symmetric = true) {
  const Eigen::Index n = Psi.cols();
  Eigen::MatrixXd G(D.rows(), 6 + n); // [D Psi]
  G << D, Psi;
  BodyInvariants inv;
  inv.point = point;
  inv.Mz = G.transpose() * (M * G);
  if (symmetric) inv.Mz = 0.5 * (inv.Mz + inv.Mz.transpose()).eval();
  return inv;
}

} // namespace

Eigen::MatrixXd gridModeShapes(const synth::ComponentModes& c, std::int64_t grid,
                               const std::vector<std::int64_t>& modes) {
  synth::gridPosition(c, grid); // throws for an unknown grid
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, static_cast<Eigen::Index>(modes.size()));
  for (std::size_t k = 0; k < c.dofs.size(); ++k) {
    const synth::Dof& d = c.dofs[k];
    if (d.grid != grid || d.component < 1 || d.component > 6) continue;
    for (std::size_t j = 0; j < modes.size(); ++j)
      P(d.component - 1, static_cast<Eigen::Index>(j)) =
          c.shapes(static_cast<Eigen::Index>(k), modes[j]);
  }
  return P;
}

BodyInvariants bodyInvariants(const synth::ComponentModes& c, const Eigen::Vector3d& point,
                              const std::vector<std::int64_t>& modes) {
  return assemble(synth::rigidBodyVectors(c, point), columns(c, modes), c.mass, point);
}

Eigen::SparseMatrix<double> partMass(const synth::ComponentModes& c,
                                     const std::vector<std::int64_t>& grids) {
  std::unordered_set<std::int64_t> keep;
  for (std::int64_t g : grids) {
    synth::gridPosition(c, g);
    keep.insert(g);
  }
  // The part's rows of the mass matrix, every column: S M with S the 0/1 row selection. The
  // inertial force on the part's DOFs, M(part, :) a, includes the coupling of a consistent mass
  // to the accelerations across the cut.
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < c.mass.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(c.mass, k); it; ++it)
      if (keep.count(c.dofs[static_cast<std::size_t>(it.row())].grid))
        t.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
  Eigen::SparseMatrix<double> Mp(c.mass.rows(), c.mass.cols());
  Mp.setFromTriplets(t.begin(), t.end());
  return Mp;
}

BodyInvariants partInvariants(const synth::ComponentModes& c, const Eigen::Vector3d& point,
                              const std::vector<std::int64_t>& modes,
                              const std::vector<std::int64_t>& grids) {
  return assemble(synth::rigidBodyVectors(c, point), columns(c, modes), partMass(c, grids), point,
                  false);
}

Eigen::VectorXd ModalProperties::stiffness() const {
  return (omega.array().square() * modalMass.array()).matrix();
}

Eigen::VectorXd ModalProperties::viscous() const {
  return (damping.array() * omega.array() * modalMass.array()).matrix();
}

ModalProperties modalProperties(const synth::ComponentModes& c,
                                const std::vector<std::int64_t>& modes, const BodyInvariants& inv) {
  ModalProperties p;
  const auto n = static_cast<Eigen::Index>(modes.size());
  p.omega.resize(n);
  p.damping.resize(n);
  p.modalMass = inv.Mz.diagonal().tail(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const std::int64_t m = modes[static_cast<std::size_t>(j)];
    p.omega[j] = 2.0 * M_PI * c.frequencyHz[m];
    p.damping[j] = m < c.damping.size() ? c.damping[m] : 0.0;
  }
  return p;
}

} // namespace flexdyn::solve
