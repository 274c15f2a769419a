#pragma once
// Modal geometric-stiffness invariants of a cantilever component for unit inertial loads
// (docs/theory.md "Spin stiffening in the zero-G solver"): the zero-G solver adds
// sum_p lambda_p(t) K_hat_p xi to an appendage's modal stiffness, lambda = (frame acceleration,
// angular acceleration, products of the angular velocity), so that a spinning appendage keeps
// its centrifugal tension (synth::GeometricStiffness in ComponentModes.hpp).

#include "fem/ConstrainedSystem.hpp"
#include "fem/Model.hpp"
#include "fem/StructuralMatrices.hpp"
#include "synth/ComponentModes.hpp"

namespace flexdyn::synth {

struct GeometricStiffnessReport {
  double seconds = 0;                        // wall time of the whole computation
  double maxTension = 0, maxCompression = 0; // largest |axial force| of any unit load
};

/// The invariants of `c` (cantilever modes of `model`, c.shapes over g's DOFs in basic axes, as
/// extractComponentModes writes them) from the clamped a-set `a` the modes were solved on: one
/// Cholesky factorisation of K (+ the deck's K_G), 12 right-hand sides, then fem::axialForces
/// and fem::geometricStiffness of each, projected on every stored mode. Throws
/// ModeExtractionError for a component that is not a cantilever with an interface grid, or
/// when K is not positive definite (the clamped structure is not stable statically).
GeometricStiffness geometricStiffnessInvariants(const fem::Model& model,
                                                const fem::StructuralMatrices& g,
                                                const fem::ConstrainedSystem& a,
                                                const ComponentModes& c,
                                                GeometricStiffnessReport* report = nullptr);

} // namespace flexdyn::synth
