#pragma once
// Test support for the coupled solver: components from the project's own pipeline (uniform
// beam decks -> ComponentModeBuilder) and a synthetic lumped-mass component whose kinetic energy
// can be summed point by point (an independent reference for the invariants).

#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "solve/CoupledSystem.hpp"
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

/// A free-floating flexible station (free-free beam, modes 6-9) with two hinged flexible
/// appendages (a 1-axis hinge at grid 11, a 2-axis gimbal at grid 1; 3 cantilever modes each), no
/// damping, no force, and a state with position, attitude, body rates, hinge angles and rates and
/// modal initial conditions (FORMULATION.md "Invariants the tests rely on").
struct FloatingStation {
  std::unique_ptr<solve::CoupledSystem> system;
  Eigen::VectorXd y0;
};

/// That station's core: a free-free beam (20 ft, 60 slug, f1 0.08 Hz), elastic modes 6-9.
inline synth::StationModel floatingCore() {
  synth::StationModel st;
  st.name = "core";
  st.component = beamComponent("core", beamSpec(false, 0.08, 60.0, 20.0, 1.5), 10);
  st.modes = {6, 7, 8, 9};
  return st;
}

/// Its wings' component: a cantilever beam (8 ft, 6 slug, f1 0.25 Hz), 3 modes.
inline ComponentPtr floatingWing() {
  return beamComponent("wing", beamSpec(true, 0.25, 6.0, 8.0, 1.5), 3);
}

inline FloatingStation floatingStation(bool motionDependent) {
  const auto wing = floatingWing();
  const synth::StationModel st = floatingCore();
  const Eigen::Matrix3d toY =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const synth::AppendageModel right{"right", wing, {0, 1, 2}, 11, Eigen::Vector3d::Zero(), toY};
  const synth::AppendageModel left{"left",         wing, {0, 1, 2}, 1, Eigen::Vector3d::Zero(),
                                   toY.transpose()};
  std::vector<solve::AppendageInput> in{{right, {{1, 0, 0}}, std::nullopt, {}},
                                        {left, {{0, 0, 1}, {1, 0, 0}}, std::nullopt, {}}};
  solve::CoupledOptions o;
  o.motionDependentTerms = motionDependent;
  FloatingStation out;
  out.system =
      std::make_unique<solve::CoupledSystem>(st, in, std::vector<solve::StationForce>{},
                                             std::vector<std::vector<solve::ForceHistory>>{}, o);
  const solve::CoupledSystem& sys = *out.system;
  Eigen::VectorXd y = sys.restState();
  const Eigen::Index nq = sys.nq();
  y.head<3>() << 1.0, -2.0, 0.5;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -1, 2).normalized()));
  y.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  y.segment<3>(nq) << 0.05, -0.02, 0.01;     // v_o
  y.segment<3>(nq + 3) << 0.02, -0.03, 0.05; // omega_o
  for (Eigen::Index i = 0; i < 4; ++i) {     // station modes
    y[7 + i] = 0.02 * static_cast<double>(i + 1);
    y[nq + 6 + i] = -0.01 * static_cast<double>(i + 1);
  }
  for (std::size_t j = 0; j < 2; ++j) {
    for (Eigen::Index k = 0; k < sys.hingeCount(j); ++k) {
      y[sys.hingeOffset(j) + 1 + k] = 0.3 * static_cast<double>(k + 1);
      y[nq + sys.hingeOffset(j) + k] = (j == 0 ? 0.1 : -0.15) * static_cast<double>(k + 1);
    }
    for (Eigen::Index k = 0; k < sys.modeCount(j); ++k) {
      y[sys.modeOffset(j) + 1 + k] = 0.03 / static_cast<double>(k + 1);
      y[nq + sys.modeOffset(j) + k] = 0.02 * static_cast<double>(j + 1);
    }
  }
  out.y0 = y;
  return out;
}

} // namespace flexdyn::test
