#pragma once
// From element (basic axes, 6 DOFs per element grid) to the g-set (each grid's CD axes) and back.

#include "fem/StructuralMatrices.hpp"

#include <Eigen/Dense>
#include <vector>

namespace flexdyn::fem::detail {

using Triplets = std::vector<Eigen::Triplet<double>>;

/// u_basic = T u_global over the element's grids, T = diag(R_a, R_a, R_b, R_b, ...) with R the
/// grids' CD axes, and the g-set index of each element DOF.
struct ElementFrame {
  Eigen::MatrixXd T;
  std::vector<int> index;
};

inline ElementFrame elementFrame(const Model& model, const DofMap& dofs,
                                 const std::vector<int>& grids) {
  const int n = static_cast<int>(6 * grids.size());
  ElementFrame f{Eigen::MatrixXd::Zero(n, n), std::vector<int>(n)};
  for (size_t a = 0; a < grids.size(); ++a) {
    const Mat3 R = model.displacementAxes(grids[a]);
    f.T.block<3, 3>(6 * a, 6 * a) = R;
    f.T.block<3, 3>(6 * a + 3, 6 * a + 3) = R;
    for (int c = 0; c < 6; ++c) f.index[6 * a + c] = dofs.index(grids[a], c + 1);
  }
  return f;
}

/// Rotates a basic-axes element matrix into the grids' CD systems (T^T A T) and scatters it.
inline void scatter(const Model& model, const DofMap& dofs, const std::vector<int>& grids,
                    const Eigen::MatrixXd& basic, Triplets& out) {
  if (basic.size() == 0 || basic.isZero(0.0)) return;
  const ElementFrame f = elementFrame(model, dofs, grids);
  const int n = static_cast<int>(f.index.size());
  const Eigen::MatrixXd global = f.T.transpose() * basic * f.T;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (global(i, j) != 0.0) out.emplace_back(f.index[i], f.index[j], global(i, j));
}

/// Adds a basic-axes element load vector to the g-set vector `out` (T^T f).
inline void scatter(const Model& model, const DofMap& dofs, const std::vector<int>& grids,
                    const Eigen::VectorXd& basic, Eigen::VectorXd& out) {
  const ElementFrame f = elementFrame(model, dofs, grids);
  const Eigen::VectorXd global = f.T.transpose() * basic;
  for (int i = 0; i < static_cast<int>(f.index.size()); ++i) out[f.index[i]] += global[i];
}

/// The element's DOF values of the g-set vector u, in basic axes (T u_global).
inline Eigen::VectorXd gather(const Model& model, const DofMap& dofs, const std::vector<int>& grids,
                              const Eigen::VectorXd& u) {
  const ElementFrame f = elementFrame(model, dofs, grids);
  Eigen::VectorXd local(f.index.size());
  for (int i = 0; i < static_cast<int>(f.index.size()); ++i) local[i] = u[f.index[i]];
  return f.T * local;
}

} // namespace flexdyn::fem::detail
