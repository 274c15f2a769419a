#pragma once
// Modal invariants the coupled solver needs (FORMULATION.md "Equations"), computed once per
// component from its mass matrix and shapes, so that no step loops over mass points.
//
// For a body whose frame moves with origin velocity a and angular velocity b (both in body
// axes) and whose points move elastically by Psi xi, the kinetic energy is
//   T = 1/2 z^T Mz z,   z = [a; b; xi'],
//   Mz = [D^T M D, D^T M Psi; Psi^T M D, Psi^T M Psi]
// with D the rigid-body vectors about the origin (synth::rigidBodyVectors). Its blocks are the
// invariants of the report: M_J, sum m rho (first moment), sum m rho~^T rho~ + point rotary
// inertias, L = sum m Psi (V_i, Table 2), sum m rho~ Psi (modal moments M_i) and Psi^T M Psi.
// Mz is exact at the undeformed geometry for a lumped or a consistent mass matrix.

#include "fem/CrossProductMatrix.hpp"
#include "synth/ComponentModes.hpp"

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace flexdyn::solve {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Kinetic-energy invariants Mz ((6 + n) x (6 + n)) of a body about a point (body axes).
struct BodyInvariants {
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); // origin of D, component axes
  Eigen::MatrixXd Mz;                              // [M_rr, L^T; L, Psi^T M Psi]
  Eigen::Index modeCount() const { return Mz.rows() - 6; }
  Matrix6d rigid() const { return Mz.topLeftCorner<6, 6>(); }
  double mass() const { return Mz(0, 0); }
};

/// [Phi_t; Phi_r] (6 x n) of a grid for 0-based modes; a grid without some DOF gives zero rows.
/// Throws std::invalid_argument if the grid is not in the component.
Eigen::MatrixXd gridModeShapes(const synth::ComponentModes& c, std::int64_t grid,
                               const std::vector<std::int64_t>& modes);

/// Invariants about `point` of the whole component for the modes `modes` (0-based).
BodyInvariants bodyInvariants(const synth::ComponentModes& c, const Eigen::Vector3d& point,
                              const std::vector<std::int64_t>& modes);

/// S M: the rows of the mass matrix of the DOFs on `grids` (every column), zero elsewhere.
/// Throws std::invalid_argument for a grid that is not in the component.
Eigen::SparseMatrix<double> partMass(const synth::ComponentModes& c,
                                     const std::vector<std::int64_t>& grids);

/// Invariants about `point` of the points on `grids` only (the part outboard of a section
/// cut): [D Psi]^T S M [D Psi] with S selecting the rows of those grids, so that its first six
/// rows give the inertial wrench of the part, M(part, :) a, exactly for a lumped or a
/// consistent mass (the coupling across the cut included). Not symmetric for a consistent mass.
/// Throws std::invalid_argument for a grid that is not in the component.
BodyInvariants partInvariants(const synth::ComponentModes& c, const Eigen::Vector3d& point,
                              const std::vector<std::int64_t>& modes,
                              const std::vector<std::int64_t>& grids);

/// Modal stiffness and damping of retained modes (eq. 12-13): K = omega^2 M_eq, D = g omega
/// M_eq, with M_eq = diag(Psi^T M Psi) and g the structural damping per mode.
struct ModalProperties {
  Eigen::VectorXd omega;     // rad per unit time
  Eigen::VectorXd modalMass; // M_eq
  Eigen::VectorXd damping;   // g
  Eigen::VectorXd stiffness() const;
  Eigen::VectorXd viscous() const;
};

/// Properties of the modes `modes` of a component; M_eq from Mz's modal block.
ModalProperties modalProperties(const synth::ComponentModes& c,
                                const std::vector<std::int64_t>& modes, const BodyInvariants& inv);

using fem::skew; // the cross-product matrix, fem/CrossProductMatrix.hpp

} // namespace flexdyn::solve
