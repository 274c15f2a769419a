#pragma once
// Mode selection by participation (DESIGN.md "Participation"; report Table 6, Figure 16, and
// the forcing-frequency rule of the Figure 31-33 discussion). A Ranking gives each candidate
// mode a share per column that sums to at most 1 over all modes: MPF in chosen directions for
// a cantilever (Table 2), the modal-gain fraction per grid pair for a free-free component or a
// constrained one with rigid-body modes (a planar station). The candidates are the elastic
// modes only (elasticModes, Participation.hpp): the leading `rigidBodyModes` are never ranked
// or selected, whatever the boundary.
//
//   mpf / gain   per column, the fewest modes (largest share first) whose cumulative share
//                reaches the target; the selection is the union over the columns.
//                achieved = the smallest cumulative share over the columns.
//   threshold    every mode whose share in some column is >= the threshold ("modes with the
//                highest modal participation of interaction load", Table 6).
//                achieved = the smallest such per-mode share among the retained modes.
//   fmax         every candidate with f <= fmax. The report: with a forcing pulse of period T,
//                retain modes up to and beyond 1/T unless their participation is very small.
//                achieved = the highest retained frequency.
//   list         the given modes.                  achieved = number retained
//   nmodes       the lowest N candidates.          achieved = N
// Selected modes are stored in ascending order (0-based columns of `shapes`).

#include "synth/ComponentModes.hpp"
#include "synth/ModalGain.hpp"
#include "synth/Participation.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::synth {

/// A criterion that the model cannot meet; what() says what is achievable.
class SelectionError : public ParticipationError {
public:
  using ParticipationError::ParticipationError;
};

enum class Criterion { Target, Threshold, Fmax, List, NModes };

/// "mpf" (and "gain", the same rule on a gain ranking) | "threshold" | "fmax" | "list" |
/// "nmodes"; std::nullopt for other text.
std::optional<Criterion> criterionFromString(std::string_view s);

struct Ranking {
  std::string measure;              // "mpf" | "gain" | "frequency"
  std::vector<std::int64_t> modes;  // candidates (elastic modes): 0-based columns, mode order
  Eigen::VectorXd frequencyHz;      // of the candidates
  Eigen::MatrixXd share;            // candidates x columns
  std::vector<std::string> columns; // "y", "rz" (mpf); "ry/z" (gain); none (frequency)
};

/// MPF ranking of the elastic modes (p.elasticModes) in `directions` (empty:
/// elasticDirections(p)). Throws ParticipationError if no direction has participation, or if
/// the component's rigid-body modes carry all of its interface mass in a direction (free-free,
/// planar): MPF does not rank its elastic modes there; the modal gain does.
Ranking mpfRanking(const InterfaceParticipation& p, std::vector<Direction> directions = {});

/// The elastic modes without shares, for the fmax, list and nmodes criteria (any boundary).
Ranking frequencyRanking(const InterfaceParticipation& p);

/// Gain ranking of a station's elastic modes (ModalGain.hpp).
Ranking gainRanking(const ModalGain& g);

struct SelectionRequest {
  Criterion criterion = Criterion::Target;
  double target = 0.9;             // Target: cumulative share in (0, 1]; Threshold: share
                                   // in (0, 1]; Fmax: Hz
  int nmodes = 0;                  // NModes
  std::vector<std::int64_t> modes; // List: 0-based columns of shapes
};

/// Applies the criterion. Throws SelectionError when it cannot be met (target above the share
/// all candidates reach, no mode above the threshold or below fmax, more modes than the
/// component has, a listed mode that is not a candidate, e.g. a rigid-body mode) and
/// ParticipationError for bad values or a target or threshold on a ranking without shares.
/// Selection::criterion is "<criterion> <measure> <columns>", e.g. "mpf y,rz",
/// "threshold mpf y", "fmax", "gain ry/z,y/z".
Selection selectModes(const Ranking& ranking, const SelectionRequest& request);

/// Cumulative share of `modes` in each ranking column (modes that are not candidates add 0).
Eigen::VectorXd cumulativeShare(const Ranking& ranking, const std::vector<std::int64_t>& modes);

} // namespace flexdyn::synth
