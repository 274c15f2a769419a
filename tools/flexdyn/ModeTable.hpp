#pragma once
// Text tables of a component's modes, shared by `modes` and `inspect`.

#include "synth/ComponentModes.hpp"

#include <ostream>

namespace flexdyn::cli {

/// mode, frequency, generalized mass, damping; rigid-body modes marked.
void printModeTable(std::ostream& out, const synth::ComponentModes& c);

/// The spinning component's complex modes (spin, effects, Sturm count, pairs) and its Campbell
/// table, when it has them.
void printComplexModeTable(std::ostream& out, const synth::ComponentModes& c);

} // namespace flexdyn::cli
