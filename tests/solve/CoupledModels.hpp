#pragma once
// Test support for the coupled solver: components from the project's own pipeline (uniform
// beam decks -> ComponentModeBuilder) and a synthetic lumped-mass component whose kinetic energy
// can be summed point by point (an independent reference for the invariants).

#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/ComponentModes.hpp"

#include <Eigen/Dense>
#include <memory>
#include <random>
#include <string>

namespace flexdyn::test {

using ComponentPtr = std::shared_ptr<const synth::ComponentModes>;

/// A 10-element uniform beam: cantilever (f1 its cantilever fundamental) or free-free, with
/// I2 = ratioI2 I1 so that the two bending planes do not share frequencies.
inline fem::UniformBeamSpec beamSpec(bool cantilever, double f1, double mass, double length,
                                     double ratioI2) {
  fem::UniformBeamSpec s;
  s.elements = 10;
  s.boundary = cantilever ? fem::UniformBeamSpec::Boundary::Cantilever
                          : fem::UniformBeamSpec::Boundary::Free;
  s.cantileverF1 = f1;
  s.mass = mass;
  s.length = length;
  s.ratioI2 = ratioI2;
  return s;
}

/// Uniform beam along x (grids 1..elements+1), cantilever at grid 1 or free-free.
inline ComponentPtr beamComponent(const std::string& name, fem::UniformBeamSpec spec, int nmodes,
                                  const std::string& normalization = "mass") {
  synth::ModeExtractionOptions o;
  o.component = name;
  o.nmodes = nmodes;
  if (spec.boundary == fem::UniformBeamSpec::Boundary::Cantilever) o.interfaceGrid = 1;
  o.normalization = normalization;
  return std::make_shared<const synth::ComponentModes>(synth::extractComponentModes(
      fem::readDeckText(fem::uniformBeamDeck(spec), name + ".bdf"), o));
}

/// The report's Table 2/3 cantilever: 5 slug, 10 ft, f1 = 2 Hz, x-y bending only (grids keep
/// T2 and R3), tip-normalised, 40 elements.
inline ComponentPtr reportCantilever(int nmodes) {
  fem::UniformBeamSpec s;
  s.elements = 40;
  s.boundary = fem::UniformBeamSpec::Boundary::Free;
  s.planar = true;
  std::string deck = fem::uniformBeamDeck(s);
  for (std::size_t p = 0; (p = deck.find(",,345\n", p)) != std::string::npos; p += 7)
    deck.replace(p, 6, ",,1345\n");
  synth::ModeExtractionOptions o;
  o.component = "cantilever";
  o.nmodes = nmodes;
  o.interfaceGrid = 1;
  o.normalization = "grid:41,2";
  return std::make_shared<const synth::ComponentModes>(
      synth::extractComponentModes(fem::readDeckText(deck, "cantilever.bdf"), o));
}

/// Point masses (translational DOFs only, diagonal mass) at random positions, grid 1 at the
/// origin as the interface (zero shapes there), arbitrary shapes and frequencies: the kinetic
/// energy of such a body is an explicit sum over its points.
inline synth::ComponentModes lumpedComponent(const std::string& name, int points, int modes,
                                             unsigned seed, bool cantilever) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  synth::ComponentModes c;
  c.name = name;
  c.boundary = cantilever ? synth::Boundary::Cantilever : synth::Boundary::FreeFree;
  if (cantilever) c.interfaceGrid = 1;
  c.units = {"ft", "slug", "s", "lbf"};
  c.nodes.xyz.resize(points, 3);
  for (int i = 0; i < points; ++i) {
    c.nodes.id.push_back(i + 1);
    c.nodes.xyz.row(i) = i == 0 && cantilever ? Eigen::RowVector3d::Zero()
                                              : Eigen::RowVector3d(3 + 2 * U(rng), U(rng), U(rng));
    for (int k = 1; k <= 3; ++k) c.dofs.push_back({i + 1, k});
  }
  const int n = 3 * points;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < points; ++i) {
    const double m = 0.5 + 0.5 * (1 + U(rng)); // a point mass: the same in x, y and z
    for (int k = 0; k < 3; ++k) t.emplace_back(3 * i + k, 3 * i + k, m);
  }
  c.mass.resize(n, n);
  c.mass.setFromTriplets(t.begin(), t.end());
  c.shapes = Eigen::MatrixXd::Zero(n, modes);
  for (int r = cantilever ? 3 : 0; r < n; ++r)
    for (int j = 0; j < modes; ++j) c.shapes(r, j) = 0.3 * U(rng);
  c.frequencyHz.resize(modes);
  c.generalizedMass.resize(modes);
  c.damping = Eigen::VectorXd::Zero(modes);
  for (int j = 0; j < modes; ++j) {
    c.frequencyHz[j] = 0.5 + j;
    c.generalizedMass[j] = c.shapes.col(j).dot(c.mass * c.shapes.col(j));
  }
  c.rigid = synth::rigidBodyProperties(c.mass, c.dofs, c.nodes);
  return c;
}

} // namespace flexdyn::test
