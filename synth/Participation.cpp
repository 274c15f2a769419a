#include "synth/Participation.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace flexdyn::synth {

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

void addUnique(std::vector<Direction>& out, Direction d) {
  if (std::find(out.begin(), out.end(), d) == out.end()) out.push_back(d);
}

} // namespace

std::vector<Direction> parseDirections(std::string_view list) {
  std::vector<Direction> out;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    std::string item = trim(list.substr(start, comma - start));
    std::transform(item.begin(), item.end(), item.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (item == "all" || item == "translations")
      for (int j = 0; j < 3; ++j) addUnique(out, static_cast<Direction>(j));
    if (item == "all" || item == "rotations")
      for (int j = 3; j < 6; ++j) addUnique(out, static_cast<Direction>(j));
    if (item != "all" && item != "translations" && item != "rotations") {
      const auto it = std::find(kDirectionNames.begin(), kDirectionNames.end(), item);
      if (it == kDirectionNames.end())
        throw ParticipationError("unknown direction '" + item +
                                 "' (x, y, z, rx, ry, rz, translations, rotations, all)");
      addUnique(out, static_cast<Direction>(it - kDirectionNames.begin()));
    }
    start = comma + 1;
  }
  return out;
}

double InterfaceParticipation::effectiveMassOf(const std::vector<std::int64_t>& modes,
                                               Direction d) const {
  double s = 0;
  for (const std::int64_t i : modes) s += effectiveMass(i, index(d));
  return s;
}

double InterfaceParticipation::mpfOf(const std::vector<std::int64_t>& modes, Direction d) const {
  double s = 0;
  for (const std::int64_t i : modes) s += mpf(i, index(d));
  return s;
}

double InterfaceParticipation::residualOf(const std::vector<std::int64_t>& modes,
                                          Direction d) const {
  return rigidTotal[index(d)] - effectiveMassOf(modes, d);
}

Participation InterfaceParticipation::toSchema() const {
  Participation p;
  p.modalForce = L.leftCols<3>();
  p.modalMoment = L.rightCols<3>();
  p.effectiveMass = effectiveMass;
  p.mpf = mpf;
  return p;
}

std::vector<std::int64_t> elasticModes(const ComponentModes& c) {
  std::vector<std::int64_t> out;
  for (Eigen::Index i = 0; i < c.shapes.cols(); ++i)
    if (isElasticMode(c, i)) out.push_back(i);
  return out;
}

InterfaceParticipation interfaceParticipation(const ComponentModes& c, std::int64_t interfaceGrid) {
  if (std::find(c.nodes.id.begin(), c.nodes.id.end(), interfaceGrid) == c.nodes.id.end())
    throw ParticipationError("grid " + std::to_string(interfaceGrid) + " is not in component '" +
                             c.name + "'");
  if (c.boundary == Boundary::Cantilever && c.interfaceGrid && *c.interfaceGrid != interfaceGrid)
    throw ParticipationError("component '" + c.name + "' is a cantilever clamped at grid " +
                             std::to_string(*c.interfaceGrid) +
                             ": its interface participation is about that grid, not grid " +
                             std::to_string(interfaceGrid));
  if (c.shapes.cols() == 0) throw ParticipationError("component '" + c.name + "' has no modes");

  InterfaceParticipation p;
  p.component = c.name;
  p.interfaceGrid = interfaceGrid;
  p.boundary = c.boundary;
  p.elasticModes = elasticModes(c);
  p.point = gridPosition(c, interfaceGrid);
  const ModalInvariants inv = modalInvariants(c, p.point);
  p.rigidMass = inv.rigidMass;
  p.rigidTotal = inv.rigidMass.diagonal();
  p.frequencyHz = c.frequencyHz;
  p.generalizedMass = inv.generalizedMass.diagonal();
  p.L = inv.L; // eq. 31: V_i, and M_i about r

  const Eigen::Index n = p.L.rows();
  p.effectiveMass.resize(n, 6);
  p.mpf.resize(n, 6);
  p.cumulativeMpf.resize(n, 6);
  p.residualMass.resize(n, 6);
  p.leverArm.resize(n, 3);
  Vector6 cumMass = Vector6::Zero(), cumMpf = Vector6::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double meq = p.generalizedMass[i];
    if (!(meq > 0))
      throw ParticipationError("component '" + c.name + "': mode " + std::to_string(i + 1) +
                               " has generalized mass " + std::to_string(meq) + " (must be > 0)");
    for (int j = 0; j < 6; ++j) {
      const double m = p.L(i, j) * p.L(i, j) / meq; // Table 2: V_i^2 / M_eq,i
      p.effectiveMass(i, j) = m;
      p.mpf(i, j) = p.rigidTotal[j] > 0 ? m / p.rigidTotal[j] : 0.0; // Table 2: MPF_i
      cumMass[j] += m;
      cumMpf[j] += p.mpf(i, j);
    }
    p.cumulativeMpf.row(i) = cumMpf.transpose();
    p.residualMass.row(i) = (p.rigidTotal - cumMass).transpose(); // Table 2 "Residual"
    const Eigen::Vector3d V = p.L.row(i).head<3>().transpose();
    const Eigen::Vector3d M = p.L.row(i).tail<3>().transpose();
    const double v2 = V.squaredNorm();
    const Eigen::Vector3d arm = v2 > 0 ? Eigen::Vector3d(V.cross(M) / v2) : Eigen::Vector3d::Zero();
    p.leverArm.row(i) = arm.transpose();
  }
  return p;
}

double betaL(const InterfaceParticipation& p, Eigen::Index mode, Direction force,
             Direction moment) {
  if (index(force) > 2 || index(moment) < 3)
    throw ParticipationError("beta L pairs a force direction (x, y, z) with a moment direction "
                             "(rx, ry, rz)");
  if (mode < 0 || mode >= p.modes())
    throw ParticipationError("mode " + std::to_string(mode + 1) + " is not in component '" +
                             p.component + "'");
  const double V = p.L(mode, index(force));
  // A mode without force in this direction (at round-off of the largest) has no lever arm.
  if (std::abs(V) <= 1e-10 * p.L.col(index(force)).cwiseAbs().maxCoeff())
    throw ParticipationError("mode " + std::to_string(mode + 1) + " has no modal force in " +
                             std::string(toString(force)));
  return p.L(mode, index(moment)) / V; // eq. 39
}

std::vector<Direction> participatingDirections(const InterfaceParticipation& p) {
  std::vector<Direction> out;
  for (int j = 0; j < 6; ++j)
    if (p.rigidTotal[j] > 0 && p.mpf.col(j).sum() > 1e-6) out.push_back(static_cast<Direction>(j));
  return out;
}

double elasticMpf(const InterfaceParticipation& p, Direction d) {
  return p.mpfOf(p.elasticModes, d);
}

std::vector<Direction> elasticDirections(const InterfaceParticipation& p) {
  std::vector<Direction> out;
  for (int j = 0; j < 6; ++j)
    if (p.rigidTotal[j] > 0 && elasticMpf(p, static_cast<Direction>(j)) > 1e-6)
      out.push_back(static_cast<Direction>(j));
  return out;
}

} // namespace flexdyn::synth
