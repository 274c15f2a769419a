#pragma once
// From a scenario (solve/Scenario.hpp) to a ready-to-run coupled simulation: opens the
// databases through buildStructure (units, components, grids, modes), then checks the solver
// keys against the model (force grids, damping and initial-condition sizes, cut grids, locked
// rigid speeds, eq. 25 matrix shapes). Every error is a ScenarioError naming file:line:column
// and the key.

#include "solve/ArtificialGravitySystem.hpp"
#include "solve/ControlLoop.hpp"
#include "solve/CoupledSystem.hpp"
#include "solve/InteractionLoads.hpp"
#include "solve/Scenario.hpp"
#include "solve/Simulation.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// A scenario with [spin] builds the artificial-G case (solve/ArtificialGravitySystem.hpp):
/// `spinning` is set and `system` is null; the rigid station, fixed appendages with complex modes
/// at the spin, forces at station points, the steady spin (plus [spin]
/// initial_rate_perturbation) as the initial state, CVODE only. A zero-G scenario with [orbit],
/// [attitude_reference] or [control] closes `loop` around `system` (docs/scenario.md "Control
/// systems"); `initialState` is then the structure's, the controllers' come from the loop.
struct SimulationSetup {
  std::unique_ptr<CoupledSystem> system;             // zero G
  std::unique_ptr<ControlLoop> loop;                 // zero G with control systems
  std::unique_ptr<ArtificialGravitySystem> spinning; // artificial G ([spin])
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();    // artificial G: omega_n, S axes
  Eigen::VectorXd initialState;
  SimulationOptions options;
  double summaryInterval = 0;
  std::vector<InternalLoadModel> internalLoads;
  std::vector<std::string> forceLabels; // "force1 (grid 21, station axes, triangle:10:1)"
  synth::Units units;
  std::vector<std::string> databases;
  std::vector<CacheEntry> cache; // the deck-based components, built or reused (ComponentCache)
  /// What will run but may not be what was meant (a fixed step that does not resolve a kept
  /// mode), one line each, for stderr.
  std::vector<std::string> warnings;
};

/// Throws ScenarioError. Needs a [simulation] table (duration). With [spin], the artificial-G
/// case: every key that the spinning station does not take is an error naming it.
SimulationSetup buildSimulation(const Scenario& scenario);

/// Runs a set-up: the spinning station, the control loop (from loop->initialState(0,
/// initialState): the results' states carry the controllers' after the structure's) or the
/// structure alone.
SimulationResult simulate(SimulationSetup& setup);

} // namespace flexdyn::solve
