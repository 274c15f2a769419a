#include "ReportListing.hpp"

#include "Command.hpp"

#include "solve/SimulationSetup.hpp"
#include "solve/SummaryListing.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace flexdyn::cli {

namespace {

/// The rows of a results file's series, each read once.
class Rows {
public:
  explicit Rows(const solve::ResultsReader& r) : r_(r) {}

  bool has(const std::string& path) const { return r_.hasDataset(path); }

  /// Row k of the [nt, n] series at `path` (n = `n` checked).
  Eigen::VectorXd row(const std::string& path, std::size_t k, Eigen::Index n) {
    auto it = cache_.find(path);
    if (it == cache_.end()) {
      if (!r_.hasDataset(path))
        throw std::runtime_error(r_.file().string() + ": " + path +
                                 ": is missing (the summary listing needs it)");
      it = cache_.emplace(path, r_.read(path)).first;
    }
    const solve::ResultsSeries& s = it->second;
    const std::uint64_t width = s.dims.size() == 2 ? s.dims[1] : 1;
    if (s.dims.empty() || s.dims[0] != r_.time().size() || width != static_cast<std::uint64_t>(n))
      throw std::runtime_error(r_.file().string() + ": " + path + ": expected " +
                               std::to_string(r_.time().size()) + " rows of " + std::to_string(n) +
                               " columns (the scenario's model)");
    return Eigen::Map<const Eigen::VectorXd>(s.values.data() + k * width, n);
  }

  solve::Wrench wrench(const std::string& group, std::size_t k) {
    return {row(group + "/force", k, 3), row(group + "/moment", k, 3)};
  }

private:
  const solve::ResultsReader& r_;
  std::map<std::string, solve::ResultsSeries> cache_;
};

/// Interface and section loads of appendage `name` (cuts `cuts`) at output k.
void readLoads(Rows& rows, const std::string& name, const std::vector<solve::SectionCut>& cuts,
               std::size_t k, solve::Snapshot& s) {
  const std::string base = "/loads/" + name;
  s.modalAcceleration.push_back(rows.wrench(base + "/modal_acceleration", k));
  s.modalDisplacement.push_back(rows.wrench(base + "/modal_displacement", k));
  auto& ma = s.sections.emplace_back();
  auto& md = s.sectionsModalDisplacement.emplace_back();
  for (const solve::SectionCut& c : cuts) {
    ma.push_back(rows.wrench(base + "/sections/" + c.name, k));
    md.push_back(rows.wrench(base + "/sections/" + c.name + "/modal_displacement", k));
  }
}

/// y and the snapshot of a zero-G run's output k (y = [R_o, q, xi_s, {theta, xi}_J, u]).
void readZeroG(Rows& rows, const solve::SimulationSetup& setup, std::size_t k, Eigen::VectorXd& y,
               solve::Snapshot& s) {
  const solve::CoupledSystem& sys = *setup.system;
  const Eigen::Index nq = sys.nq();
  y = Eigen::VectorXd::Zero(sys.stateSize());
  s.acceleration = Eigen::VectorXd::Zero(sys.nu());
  y.head<3>() = rows.row("/states/position", k, 3);
  y.segment<4>(3) = rows.row("/states/attitude", k, 4);
  y.segment<3>(nq) = rows.row("/states/velocity", k, 3);
  y.segment<3>(nq + 3) = rows.row("/states/rate", k, 3);
  s.acceleration.head<3>() = rows.row("/accelerations/linear", k, 3);
  s.acceleration.segment<3>(3) = rows.row("/accelerations/angular", k, 3);
  // q holds one more coordinate than u (the quaternion): offsets in u, +1 in q.
  const auto coordinates = [&](const std::string& body, const std::string& states,
                               const std::string& rates, const std::string& accelerations,
                               Eigen::Index off, Eigen::Index n) {
    if (n == 0) return;
    y.segment(off + 1, n) = rows.row("/states/" + body + "/" + states, k, n);
    y.segment(nq + off, n) = rows.row("/states/" + body + "/" + rates, k, n);
    s.acceleration.segment(off, n) = rows.row("/accelerations/" + body + "/" + accelerations, k, n);
  };
  coordinates(sys.stationName(), "modes", "mode_rates", "modes", 6, sys.stationModeCount());
  for (std::size_t j = 0; j < sys.appendageCount(); ++j) {
    const std::string& name = sys.appendageName(j);
    const Eigen::Index nh = sys.hingeCount(j);
    coordinates(name, "hinge_angles", "hinge_rates", "hinge", sys.hingeOffset(j), nh);
    coordinates(name, "modes", "mode_rates", "modes", sys.modeOffset(j), sys.modeCount(j));
    s.hingeTorques.push_back(nh > 0 ? rows.row("/loads/" + name + "/hinge_torque", k, nh)
                                    : Eigen::VectorXd());
    readLoads(rows, name, sys.cuts(j), k, s);
  }
  for (std::size_t f = 0; f < sys.forceCount(); ++f)
    s.forces.push_back(rows.wrench("/forces/" + std::to_string(f + 1), k));
  if (setup.loop) s.controlTorque = rows.row("/control/torque", k, 3);
}

/// y and the snapshot of an artificial-G run's output k (y = [R_o, q, v_o, omega, {Z1, Z2}_J]).
void readSpinning(Rows& rows, const solve::SimulationSetup& setup, std::size_t k,
                  Eigen::VectorXd& y, solve::Snapshot& s) {
  const solve::ArtificialGravitySystem& sys = *setup.spinning;
  y = Eigen::VectorXd::Zero(sys.stateSize());
  s.acceleration = Eigen::VectorXd::Zero(6);
  y.head<3>() = rows.row("/states/position", k, 3);
  y.segment<4>(3) = rows.row("/states/attitude", k, 4);
  y.segment<3>(7) = rows.row("/states/velocity", k, 3);
  y.segment<3>(10) = rows.row("/states/rate", k, 3);
  s.acceleration.head<3>() = rows.row("/accelerations/linear", k, 3);
  s.acceleration.tail<3>() = rows.row("/accelerations/angular", k, 3);
  for (std::size_t j = 0; j < sys.appendageCount(); ++j) {
    const std::string& name = sys.appendageName(j);
    const Eigen::Index off = sys.modalOffset(j), n = sys.pairCount(j);
    if (n > 0) {
      y.segment(off, n) = rows.row("/states/" + name + "/modal_z1", k, n);
      y.segment(off + n, n) = rows.row("/states/" + name + "/modal_z2", k, n);
    }
    readLoads(rows, name, sys.cuts(j), k, s);
  }
  if (const Eigen::Index d = sys.damperOffset(); d >= 0) {
    y[d] = rows.row("/control/wobble_damper/gimbal_angle", k, 1)[0];
    y[d + 1] = rows.row("/control/wobble_damper/gimbal_rate", k, 1)[0];
    s.controlTorque = rows.row("/control/wobble_damper/torque", k, 3);
  }
  for (std::size_t f = 0; f < setup.forceLabels.size(); ++f)
    s.forces.push_back(rows.wrench("/forces/" + std::to_string(f + 1), k));
}

} // namespace

std::string summaryListing(const solve::ResultsReader& r, const solve::Scenario& scenario,
                           const std::vector<std::size_t>& rows) {
  const solve::SimulationSetup setup = solve::buildSimulation(scenario);
  Rows series(r);
  std::ostringstream out;
  for (std::size_t k : rows) {
    solve::SimulationResult one; // this output alone
    one.time.push_back(r.time().at(k));
    one.states.emplace_back();
    one.snapshots.emplace_back();
    if (setup.spinning)
      readSpinning(series, setup, k, one.states.back(), one.snapshots.back());
    else
      readZeroG(series, setup, k, one.states.back(), one.snapshots.back());
    // A listing interval of t itself lists the block at t (summaryListed: t is its multiple).
    solve::writeSummaryListing(out, setup, one, one.time.back());
  }
  return out.str();
}

std::vector<double> parseListingTimes(const std::string& list) {
  std::vector<double> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    std::size_t used = 0;
    double t = 0;
    try {
      t = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" ", used) != std::string::npos || !std::isfinite(t))
      throw UsageError{"--listing-times: '" + item + "' is not a time"};
    out.push_back(t);
  }
  if (out.empty()) throw UsageError{"--listing-times: empty list"};
  return out;
}

} // namespace flexdyn::cli
