#pragma once
// The g-set's DOFs (each grid's CD frame) to basic axes: u_basic = B u_cd, B = blockdiag(R_cd).

#include "fem/Model.hpp"
#include "fem/StructuralMatrices.hpp"

namespace flexdyn::synth::detail {

Eigen::SparseMatrix<double> toBasic(const fem::Model& model, const fem::DofMap& dofs);

} // namespace flexdyn::synth::detail
