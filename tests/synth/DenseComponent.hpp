#pragma once
// Test support: a deck's component with *every* finite-frequency mode, by a dense generalized
// eigensolve of the constrained system (small models only), expanded to the g-set like the
// component mode builder's output. Independent of the production builder, so participation is
// checked against a reference of its own.

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "fem/StructuralMatrices.hpp"
#include "synth/ComponentModes.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace flexdyn::test {

struct DenseComponentOptions {
  std::string name = "beam";
  std::optional<int> clampGrid;               // cantilever interface (added to the deck's SPC)
  std::optional<std::pair<int, int>> unitDof; // (grid, component): phi = +1 there
  int keep = -1;                              // lowest modes kept (-1: all)
};

inline synth::ComponentModes denseComponent(const fem::Model& model,
                                            const DenseComponentOptions& o) {
  const fem::StructuralMatrices g = fem::assemble(model);
  fem::ConstraintOptions co;
  if (o.clampGrid) co.clampedGrids.push_back(*o.clampGrid);
  const fem::ConstrainedSystem a = fem::applyConstraints(model, g, co);
  const Eigen::MatrixXd K(a.K), M(a.M);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  if (es.info() != Eigen::Success) throw std::runtime_error("dense eigensolve failed");
  const Eigen::Index n = o.keep < 0 ? K.rows() : std::min<Eigen::Index>(o.keep, K.rows());
  Eigen::MatrixXd shapes = a.expand(es.eigenvectors().leftCols(n));

  synth::ComponentModes c;
  c.name = o.name;
  c.boundary = o.clampGrid ? synth::Boundary::Cantilever : synth::Boundary::FreeFree;
  if (o.clampGrid) c.interfaceGrid = *o.clampGrid;
  c.units = {"ft", "slug", "s", "lbf"};
  for (const auto& [id, grid] : model.grids) {
    c.nodes.id.push_back(id);
    c.nodes.xyz.conservativeResize(static_cast<Eigen::Index>(c.nodes.id.size()), 3);
    c.nodes.xyz.row(c.nodes.xyz.rows() - 1) = grid.position.transpose();
  }
  for (int k = 0; k < g.dofs.size(); ++k)
    c.dofs.push_back({g.dofs.dof(k).grid, g.dofs.dof(k).component});
  c.mass = g.M;
  if (o.unitDof) {
    const int row = g.dofs.index(o.unitDof->first, o.unitDof->second);
    for (Eigen::Index j = 0; j < n; ++j) shapes.col(j) /= shapes(row, j);
    c.normalization =
        "grid:" + std::to_string(o.unitDof->first) + "," + std::to_string(o.unitDof->second);
  }
  c.shapes = shapes;
  c.frequencyHz.resize(n);
  c.generalizedMass.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    c.frequencyHz[j] = std::sqrt(std::max(0.0, es.eigenvalues()[j])) / (2 * M_PI);
    c.generalizedMass[j] = shapes.col(j).dot(g.M * shapes.col(j));
  }
  c.damping = Eigen::VectorXd::Zero(n);
  // Rigid-body modes: eigenvalues at round-off of the largest one.
  const double top = es.eigenvalues().cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j)
    if (std::abs(es.eigenvalues()[j]) < 1e-10 * top) ++c.rigidBodyModes;
  c.rigid = synth::rigidBodyProperties(c.mass, c.dofs, c.nodes);
  c.sourceDeck = "test";
  c.provenance.creator = "flexdyn tests";
  return c;
}

inline synth::ComponentModes denseComponent(const std::string& deckPath,
                                            const DenseComponentOptions& o) {
  return denseComponent(fem::readDeck(deckPath), o);
}

/// The planar free-free uniform beam (generator defaults, 20 elements, x-y bending only: 3
/// rigid-body modes), its `keep` lowest modes (-1: all).
inline synth::ComponentModes planarFreeBeam(const std::string& name, int keep = -1) {
  fem::UniformBeamSpec s;
  s.elements = 20;
  s.planar = true;
  s.boundary = fem::UniformBeamSpec::Boundary::Free;
  return denseComponent(fem::readDeckText(fem::uniformBeamDeck(s), "free.bdf"),
                        {name, std::nullopt, std::nullopt, keep});
}

} // namespace flexdyn::test
