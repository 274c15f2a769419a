#pragma once
// Ranking of a station's elastic modes by modal gain between a forcing grid f and an attachment
// grid a (the station carrying an appendage). The quasi-static response at a to a force at f is
// the modal flexibility sum
//   G(a, f) = sum_i phi_i(a) phi_i(f)^T / (M_eq,i omega_i^2)
// (eq. 12-13 with xi_i = phi_i(f)^T F / (M_eq,i omega_i^2)); phi_i(a) holds the deflection and
// slope of mode i at a, phi_i(f) its deflection at f. Each mode's share of every (attach
// direction, forcing direction) pair, |G_i| / sum_k |G_k|, is unit-free, so deflections and
// slopes rank together. Rigid-body modes are left out: the station's rigid coordinates carry
// them (FORMULATION.md).
//
// The sum runs over elastic modes of a free body, whose rigid motion the rigid coordinates
// carry. A free-free component has all six rigid-body modes. A constrained one with rigid-body
// modes (a planar deck: tx, ty, rz) is the free body of its restricted problem: its elastic
// modes are the free-free modes in that plane, its rigid modes span exactly the rigid motions
// that problem has, so G is the in-plane part of the free-free beam's (the pairs out of the
// plane are empty). A cantilever, or a constrained component without rigid-body modes, is held
// by its constraints: its modes are not a free station's, and the gain is refused.

#include "synth/ComponentModes.hpp"
#include "synth/Participation.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace flexdyn::synth {

struct ModalGainRequest {
  std::int64_t forcingGrid = 0;
  std::int64_t attachGrid = 0;
  std::vector<Direction> forcing{Direction::X, Direction::Y, Direction::Z}; // force (or torque)
  std::vector<Direction> attach{Direction::X,  Direction::Y,  Direction::Z,
                                Direction::RX, Direction::RY, Direction::RZ}; // deflection, slope
};

struct ModalGain {
  std::string component;
  ModalGainRequest request;
  std::vector<std::int64_t> modes; // elastic modes (0-based columns of shapes), in mode order
  Eigen::VectorXd frequencyHz;     // of `modes`
  /// modes x (attach x forcing) pairs, column p * forcing.size() + q:
  /// phi_i(a, attach[p]) phi_i(f, forcing[q]) / (M_eq,i omega_i^2)
  Eigen::MatrixXd gain;
  Eigen::MatrixXd fraction;            // |gain| / column sum of |gain| (0 for an empty pair)
  Eigen::VectorXd score;               // largest fraction of each mode over the pairs
  std::vector<std::string> pairLabels; // "ry/z": slope ry at a per force z at f
};

/// Throws ParticipationError if the component is a cantilever or constrained without
/// rigid-body modes, a grid is not in the component, a direction list is empty, or the
/// component has no elastic modes. The candidates are elasticModes(c) (Participation.hpp).
ModalGain modalGain(const ComponentModes& c, const ModalGainRequest& request);

} // namespace flexdyn::synth
