#pragma once
// Interface coefficients of a spinning cantilever's complex modes (synth::ComplexInterface), what
// the artificial-G solver needs besides the shapes and the mass matrix: the Coriolis and
// softening loads of each pair on the interface, D^T G x_k and D^T K_c x_k, the load each pair
// puts on the support through the clamp, -(K + K_G) x_k at the interface grid (the modal
// displacement method), and the steady pull D^T f_c; with G, K_c and the steady force over every
// DOF, for section loads.

#include "fem/ConstrainedSystem.hpp"
#include "synth/SpinningSystem.hpp"

namespace flexdyn::synth {

/// `x` holds the pairs (shapes over every grid's six DOFs in basic axes, as stored). Throws
/// std::invalid_argument if `interfaceGrid` is not in the model.
ComplexInterface complexInterface(const fem::Model& model, const fem::StructuralMatrices& g,
                                  const SpinOptions& options, const SpinningSystem& system,
                                  const ComplexModes& x, std::int64_t interfaceGrid);

} // namespace flexdyn::synth
