#pragma once
// Readers of the scenario's control sections (docs/scenario.md "Control systems"): [orbit],
// [attitude_reference] and [control] with its reaction jets, CMGs, sun trackers and array
// drives. Called by parseScenario after the solver sections; syntax, types, values and the
// names of appendages and trackers (grids and the structure's inertia are the set-up's).

#include "solve/Scenario.hpp"
#include "solve/detail/TomlTable.hpp"

namespace flexdyn::solve::detail {

void readControlSections(TableReader& top, Scenario& s);

} // namespace flexdyn::solve::detail
