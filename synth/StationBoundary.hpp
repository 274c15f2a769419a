#pragma once
// Whether a component can be the flexible station for a given set of retained rigid coordinates.
//
// Free-free modes always can. Constrained modes (SPC or PS, e.g. a planar deck) can when the
// constraints remove only rigid motions the scenario locks: every retained rigid-body vector R_k
// lies in the M-span of the component's own rigid-body modes Phi_r, so its elastic modes are the
// free-free modes of the restricted problem (NASA CR-112118 eq. 30-36, the planar free-free beam).
// Cantilever modes never can.

#include "synth/ComponentModes.hpp"

#include <array>
#include <optional>
#include <string>

namespace flexdyn::synth {

/// Relative M-norm residual of R_k off the span of Phi_r below which a rigid motion is allowed.
constexpr double kRigidSpanTolerance = 1e-6;

/// Why `c` cannot be the station when the rigid coordinates `rigidDofs` (tx ty tz rx ry rz) are
/// kept, e.g. "component core has constrained modes whose constraints block the rigid motion tz
/// kept by the scenario; ...", or nothing when it can. Uses only the stored shapes and mass.
std::optional<std::string> stationBoundaryProblem(const ComponentModes& c,
                                                  const std::array<bool, 6>& rigidDofs);

} // namespace flexdyn::synth
