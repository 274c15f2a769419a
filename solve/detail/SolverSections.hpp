#pragma once
// Readers of the scenario's solver keys (docs/scenario.md "Simulation"): [simulation],
// [[force]], [initial], [[internal_loads]], and the solver keys of [station] and [[appendage]].
// Called by parseScenario before each table's unknown-key check; syntax, types and values only
// (the model-dependent checks are in solve/SimulationSetup.cpp).

#include "solve/Scenario.hpp"
#include "solve/detail/TomlTable.hpp"

namespace flexdyn::solve::detail {

/// [station] damping.
void readStationSolverKeys(TableReader& t, StationSpec& s);
/// [[appendage]] hinge_torque, damping, [[appendage.cut]].
void readAppendageSolverKeys(TableReader& t, AppendageSpec& a);
/// The top-level solver sections.
void readSolverSections(TableReader& top, Scenario& s);

/// ScenarioError at `at` for key `k` unless `spec` parses (ForceHistory grammar; CSV paths
/// relative to `base`, the scenario's folder).
void checkHistory(TableReader& t, std::string_view k, const std::string& spec,
                  const std::filesystem::path& base, const SourcePosition& at);
/// A station grid or point (exactly one of them) and where it is; `missing` when neither.
void readGridOrPoint(TableReader& t, std::optional<std::int64_t>& grid,
                     std::optional<Eigen::Vector3d>& point, SourcePosition& at,
                     const std::string& missing);

} // namespace flexdyn::solve::detail
