#pragma once
// Numerical consistency of a component: the symmetry of its mass matrix, the generalized
// masses, M-orthogonality and normalisation of its shapes, and its rigid-body properties, with
// the tolerances the modal database holds them to (docs/schema.md "Validation").

#include "synth/ComponentModes.hpp"

namespace flexdyn::synth {

struct Tolerances {
  static constexpr double massSymmetry = 1e-10;   // max|M_ij - M_ji| / max|M_ij|
  static constexpr double generalizedMass = 1e-8; // |phi_i^T M phi_i - stored_i| / phi_i^T M phi_i
  static constexpr double orthogonality = 1e-6;   // max |phi_i^T M phi_j| / sqrt(g_i g_j), i != j
  static constexpr double normalization = 1e-6;   // |g_i - 1| (mass), |phi_ki - 1| (max, grid)
  static constexpr double rigidProperties = 1e-8; // stored mass, cg, inertia against M's
};

/// The worst value of a measure and where it occurs (indices -1 when there is none).
struct Worst {
  double value = 0;
  Eigen::Index first = -1, second = -1;
};

/// max|M_ij - M_ji| / max|M_ij| at (first, second) = (i, j); O(nnz).
Worst massAsymmetry(const Eigen::SparseMatrix<double>& m);

/// The measures of G = Phi^T M Phi, g = diag(G). Cost: M Phi in blocks of 64 columns
/// (O(nnz n_modes) for the products, O(n_dof n_modes^2) for Phi^T (M Phi), memory n_dof x 64
/// and n_modes x n_modes).
struct ModalMassMeasures {
  Worst generalizedMass; // |g_i - stored_i| / g_i at mode i
  Worst orthogonality;   // |G_ij| / sqrt(g_i g_j) at modes (i, j), i < j
  Worst normalization;   // mass: |g_i - 1|; max: |phi_ki - 1| at the first largest |phi_ki|;
                         // grid:G,C: |phi_ki - 1| at that DOF, or |g_i - 1| (a mode with a
                         // node there is mass-normalised instead)
  Eigen::Index nonPositiveMode = -1; // the first mode with g_i <= 0 (then the others are not
                                     // measured)
};
ModalMassMeasures modalMassMeasures(const ComponentModes& c);

/// The largest relative difference between c.rigid and rigidBodyProperties(c.mass, ...): mass
/// over the mass, cg over max(|cg|, radius of gyration), inertia over its Frobenius norm.
/// Throws std::invalid_argument as rigidBodyProperties does.
double rigidPropertiesError(const ComponentModes& c);

} // namespace flexdyn::synth
