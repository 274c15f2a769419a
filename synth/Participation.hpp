#pragma once
// Interface participation of a component's modes (report eq. 30-31, 39, Table 2, Figure 16).
//
// With D_r the six rigid-body vectors about the interface point r (ModalInvariants.hpp):
//   L = Phi^T M D_r        row i = [V_i (force, 3) | M_i (moment about r, 3)], component axes
//   M_eq,i = phi_i^T M phi_i
//   effective mass  m_ij = L_ij^2 / M_eq,i                  (Table 2 column V_i^2 / M_eq,i)
//   MPF_ij = m_ij / R_j,  R = diag(M_rr) = [M_J, M_J, M_J, I_r,xx, I_r,yy, I_r,zz]
//   residual after modes 1..k:  R_j - sum_{i<=k} m_ij       (Table 2 "Residual")
//   beta_i L = M_i / V_i   for a planar force/moment pair  (eq. 39)
// Over every mode of a discrete model, sum_i m_ij = y_j^T M_aa^-1 y_j with y_j = (M D_r)_j on
// the unconstrained DOFs: R_j less the mass the interface grid itself carries (its Schur
// complement), so each MPF column sums to 1 when the interface grid carries no mass and tends
// to 1 as a mesh is refined (docs/theory.md "Modal participation and mode selection").

#include "synth/ComponentModes.hpp"
#include "synth/ModalInvariants.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::synth {

/// Bad participation or selection input: unknown grid, direction, mode, or an unusable model.
class ParticipationError : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

/// Columns of L: translations x, y, z (V_i) and rotations rx, ry, rz (M_i), component axes.
enum class Direction { X = 0, Y, Z, RX, RY, RZ };

constexpr std::array<std::string_view, 6> kDirectionNames{"x", "y", "z", "rx", "ry", "rz"};
inline std::string_view toString(Direction d) {
  return kDirectionNames[static_cast<int>(d)];
}
inline int index(Direction d) {
  return static_cast<int>(d);
}

/// "x,y,rz" (or "all", or "translations" / "rotations") to directions, in the given order
/// without repeats. Throws ParticipationError naming an unknown entry.
std::vector<Direction> parseDirections(std::string_view list);

using MatrixX6 = Eigen::Matrix<double, Eigen::Dynamic, 6>;
using MatrixX3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/// The modes that may be ranked and selected (isElasticMode, synth/ComponentModes.hpp): 0-based
/// columns of `shapes`, in mode order.
std::vector<std::int64_t> elasticModes(const ComponentModes& c);

/// Participation of every stored mode about one interface grid (rows in mode order).
struct InterfaceParticipation {
  std::string component;
  Boundary boundary = Boundary::FreeFree;
  std::vector<std::int64_t> elasticModes; // the rankable modes (elasticModes of the component)
  std::int64_t interfaceGrid = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); // position of the interface grid, basic
  Matrix6 rigidMass = Matrix6::Zero();             // M_rr about r
  Vector6 rigidTotal = Vector6::Zero();            // diag(M_rr): MPF denominators
  Eigen::VectorXd frequencyHz;
  Eigen::VectorXd generalizedMass; // M_eq,i = phi_i^T M phi_i
  MatrixX6 L;                      // [V_i | M_i]
  MatrixX6 effectiveMass;          // L_ij^2 / M_eq,i
  MatrixX6 mpf;                    // effective mass / rigidTotal (0 where rigidTotal is 0)
  MatrixX6 cumulativeMpf;          // sum over modes 1..i, in mode order
  MatrixX6 residualMass;           // rigidTotal - cumulative effective mass, after mode i
  MatrixX3 leverArm; // V x M / |V|^2: the point of the modal force's line of action nearest r

  Eigen::Index modes() const { return L.rows(); }
  /// Modal force (j = 0..2) or moment (j = 3..5) coefficient of mode i.
  double coefficient(Eigen::Index i, Direction d) const { return L(i, index(d)); }
  /// sum over `modes` (0-based) of the effective mass in d.
  double effectiveMassOf(const std::vector<std::int64_t>& modes, Direction d) const;
  /// sum over `modes` of MPF in d.
  double mpfOf(const std::vector<std::int64_t>& modes, Direction d) const;
  /// Rigid mass in d left out of `modes`: rigidTotal - their effective mass (Table 2 residual).
  double residualOf(const std::vector<std::int64_t>& modes, Direction d) const;
  /// The schema's participation/ datasets.
  Participation toSchema() const;
};

/// Participation of all modes of `c` about grid `interfaceGrid`. Throws ParticipationError if
/// the grid is not in the component, or if `c` is a cantilever clamped at another grid (its
/// interface reactions exist only at the clamp), or if a generalized mass is not positive.
InterfaceParticipation interfaceParticipation(const ComponentModes& c, std::int64_t interfaceGrid);

/// beta_i L = M_i / V_i (eq. 39) for the moment direction `moment` paired with the force
/// direction `force` (e.g. Y with RZ for a beam along x bending in the x-y plane). Throws
/// ParticipationError if `force` is not a translation, `moment` not a rotation, or V_i is 0
/// (at round-off of the largest V in that direction).
double betaL(const InterfaceParticipation& p, Eigen::Index mode, Direction force, Direction moment);

/// Directions in which the component has rigid mass and its modes together reach an MPF above
/// 1e-6 (a planar model's out-of-plane columns are empty): the columns shown in a table.
std::vector<Direction> participatingDirections(const InterfaceParticipation& p);

/// Sum of MPF in `d` over the elastic modes (p.elasticModes).
double elasticMpf(const InterfaceParticipation& p, Direction d);

/// Directions in which the component has rigid mass and its elastic modes together reach an MPF
/// above 1e-6: the default for an MPF ranking. Empty for a free-free component, and for a planar
/// one, whose rigid-body modes carry all of its interface mass.
std::vector<Direction> elasticDirections(const InterfaceParticipation& p);

} // namespace flexdyn::synth
