#include "synth/ModeSelection.hpp"

#include <algorithm>
#include <charconv>
#include <numeric>
#include <set>
#include <sstream>

namespace flexdyn::synth {

namespace {

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (size_t k = 0; k < items.size(); ++k) s += (k ? "," : "") + items[k];
  return s;
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

/// A value the user gave, exactly as it reads back (0.99999999, not 1).
std::string asGiven(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// Position of mode `m` among the candidates, or -1.
Eigen::Index candidate(const Ranking& r, std::int64_t m) {
  const auto it = std::find(r.modes.begin(), r.modes.end(), m);
  return it == r.modes.end() ? -1 : static_cast<Eigen::Index>(it - r.modes.begin());
}

void requireShare(double v, const char* what) {
  if (!(v > 0 && v <= 1))
    throw ParticipationError(std::string(what) + " must be in (0, 1], got " + number(v));
}

void requireShares(const Ranking& r, const char* what) {
  if (r.share.cols() == 0)
    throw ParticipationError(std::string(what) + " needs a ranking by MPF or modal gain, not by " +
                             r.measure);
}

/// A ranking of p's elastic modes with one share column per direction.
Ranking elasticRanking(const InterfaceParticipation& p, const std::string& measure,
                       const std::vector<Direction>& directions) {
  Ranking r;
  r.measure = measure;
  r.modes = p.elasticModes;
  const auto n = static_cast<Eigen::Index>(r.modes.size());
  r.frequencyHz.resize(n);
  r.share.resize(n, static_cast<Eigen::Index>(directions.size()));
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<Eigen::Index>(r.modes[static_cast<size_t>(k)]);
    r.frequencyHz[k] = p.frequencyHz[i];
    for (size_t j = 0; j < directions.size(); ++j)
      r.share(k, static_cast<Eigen::Index>(j)) = p.mpf(i, index(directions[j]));
  }
  for (const Direction d : directions) r.columns.emplace_back(toString(d));
  return r;
}

std::string directionList(const std::vector<Direction>& ds) {
  std::string s;
  for (const Direction d : ds) s += (s.empty() ? "" : ", ") + std::string(toString(d));
  return s;
}

} // namespace

std::optional<Criterion> criterionFromString(std::string_view s) {
  if (s == "mpf" || s == "gain") return Criterion::Target;
  if (s == "threshold") return Criterion::Threshold;
  if (s == "fmax") return Criterion::Fmax;
  if (s == "list") return Criterion::List;
  if (s == "nmodes") return Criterion::NModes;
  return std::nullopt;
}

Ranking mpfRanking(const InterfaceParticipation& p, std::vector<Direction> directions) {
  // Directions whose rigid mass the rigid-body modes carry, leaving the elastic modes none.
  std::vector<Direction> rigidOnly;
  for (int j = 0; j < 6; ++j) {
    const auto d = static_cast<Direction>(j);
    const double elastic = elasticMpf(p, d);
    if (p.rigidTotal[j] > 0 && p.mpf.col(j).sum() - elastic > 1e-6 && elastic <= 1e-6)
      rigidOnly.push_back(d);
  }
  std::vector<Direction> refused;
  if (directions.empty()) {
    directions = elasticDirections(p);
    if (directions.empty()) refused = rigidOnly;
  } else {
    for (const Direction d : directions)
      if (std::find(rigidOnly.begin(), rigidOnly.end(), d) != rigidOnly.end()) refused.push_back(d);
  }
  if (!refused.empty())
    throw ParticipationError(
        "component '" + p.component + "' is " + std::string(toString(p.boundary)) + ": its " +
        std::to_string(p.modes() - static_cast<Eigen::Index>(p.elasticModes.size())) +
        " rigid-body modes carry all of its interface mass in " + directionList(refused) +
        " at grid " + std::to_string(p.interfaceGrid) +
        ", so MPF does not rank its elastic modes there; rank them by modal gain between a "
        "forcing and an attachment grid (or by frequency or number)");
  if (directions.empty())
    throw ParticipationError("component '" + p.component +
                             "': no direction has modal participation at grid " +
                             std::to_string(p.interfaceGrid));
  if (p.elasticModes.empty())
    throw ParticipationError("component '" + p.component + "' has no elastic modes to rank");
  return elasticRanking(p, "mpf", directions);
}

Ranking frequencyRanking(const InterfaceParticipation& p) {
  if (p.elasticModes.empty())
    throw ParticipationError("component '" + p.component + "' has no elastic modes to select");
  return elasticRanking(p, "frequency", {});
}

Ranking gainRanking(const ModalGain& g) {
  Ranking r;
  r.measure = "gain";
  r.modes = g.modes;
  r.frequencyHz = g.frequencyHz;
  // Pairs that no mode couples carry no share and are left out of the ranking.
  std::vector<Eigen::Index> used;
  for (Eigen::Index j = 0; j < g.fraction.cols(); ++j)
    if (g.fraction.col(j).sum() > 0) used.push_back(j);
  if (used.empty())
    throw ParticipationError("component '" + g.component + "': no flexible mode couples grid " +
                             std::to_string(g.request.forcingGrid) + " to grid " +
                             std::to_string(g.request.attachGrid));
  r.share.resize(g.fraction.rows(), static_cast<Eigen::Index>(used.size()));
  for (size_t k = 0; k < used.size(); ++k) {
    r.share.col(static_cast<Eigen::Index>(k)) = g.fraction.col(used[k]);
    r.columns.push_back(g.pairLabels[static_cast<size_t>(used[k])]);
  }
  return r;
}

Eigen::VectorXd cumulativeShare(const Ranking& r, const std::vector<std::int64_t>& modes) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(r.share.cols());
  for (const std::int64_t m : modes)
    if (const Eigen::Index k = candidate(r, m); k >= 0) s += r.share.row(k).transpose();
  return s;
}

Selection selectModes(const Ranking& r, const SelectionRequest& q) {
  const auto n = static_cast<Eigen::Index>(r.modes.size());
  if (n == 0) throw SelectionError("there are no candidate modes to select from");
  Selection sel;
  std::set<std::int64_t> chosen;
  const std::string cols = joined(r.columns);

  switch (q.criterion) {
  case Criterion::Target: {
    requireShare(q.target, "the target");
    requireShares(r, "a target");
    const Eigen::VectorXd all = r.share.colwise().sum().transpose();
    Eigen::Index worst = 0;
    all.minCoeff(&worst);
    // Round-off in sums of shares near 1: a target of 1.0 is met by a share of 1 - 1e-12.
    if (all[worst] < q.target - 1e-12)
      throw SelectionError("target " + asGiven(q.target) + " is unreachable in " +
                           r.columns[static_cast<size_t>(worst)] + ": all " + std::to_string(n) +
                           " modes give " + number(all[worst]) +
                           " (achievable: " + number(all.minCoeff()) + ")");
    for (Eigen::Index j = 0; j < r.share.cols(); ++j) {
      std::vector<Eigen::Index> order(static_cast<size_t>(n));
      std::iota(order.begin(), order.end(), Eigen::Index{0});
      // Largest share first; equal shares by frequency (mode order).
      std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
        return r.share(a, j) > r.share(b, j);
      });
      double cum = 0;
      for (const Eigen::Index k : order) {
        if (cum >= q.target - 1e-12) break;
        cum += r.share(k, j);
        chosen.insert(r.modes[static_cast<size_t>(k)]);
      }
    }
    sel.criterion = r.measure + " " + cols;
    sel.target = q.target;
    break;
  }
  case Criterion::Threshold: {
    requireShare(q.target, "the threshold");
    requireShares(r, "a threshold");
    const Eigen::VectorXd best = r.share.rowwise().maxCoeff();
    for (Eigen::Index k = 0; k < n; ++k)
      if (best[k] >= q.target) chosen.insert(r.modes[static_cast<size_t>(k)]);
    if (chosen.empty())
      throw SelectionError("no mode has a " + r.measure + " share of " + asGiven(q.target) +
                           " in " + cols + " (the largest is " + number(best.maxCoeff()) + ")");
    sel.criterion = "threshold " + r.measure + " " + cols;
    sel.target = q.target;
    break;
  }
  case Criterion::Fmax: {
    if (!(q.target > 0)) throw ParticipationError("fmax must be > 0 Hz, got " + number(q.target));
    for (Eigen::Index k = 0; k < n; ++k)
      if (r.frequencyHz[k] <= q.target) chosen.insert(r.modes[static_cast<size_t>(k)]);
    if (chosen.empty())
      throw SelectionError("no mode at or below fmax " + number(q.target) + " Hz (the lowest is " +
                           number(r.frequencyHz.minCoeff()) + " Hz)");
    sel.criterion = "fmax";
    sel.target = q.target;
    break;
  }
  case Criterion::List: {
    if (q.modes.empty()) throw ParticipationError("the mode list is empty");
    for (const std::int64_t m : q.modes) {
      if (candidate(r, m) < 0)
        throw SelectionError("mode " + std::to_string(m + 1) + " is not selectable (modes " +
                             std::to_string(r.modes.front() + 1) + ".." +
                             std::to_string(r.modes.back() + 1) +
                             (r.modes.front() > 0 ? ", rigid-body modes excluded)" : ")"));
      if (!chosen.insert(m).second)
        throw ParticipationError("mode " + std::to_string(m + 1) + " is listed twice");
    }
    sel.criterion = "list";
    sel.target = static_cast<double>(q.modes.size());
    break;
  }
  case Criterion::NModes: {
    if (q.nmodes < 1)
      throw ParticipationError("nmodes must be >= 1, got " + std::to_string(q.nmodes));
    if (q.nmodes > n)
      throw SelectionError("asked for " + std::to_string(q.nmodes) + " modes; " +
                           std::to_string(n) + " are available");
    std::vector<Eigen::Index> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return r.frequencyHz[a] < r.frequencyHz[b];
    });
    for (int k = 0; k < q.nmodes; ++k) chosen.insert(r.modes[static_cast<size_t>(order[k])]);
    sel.criterion = "nmodes";
    sel.target = q.nmodes;
    break;
  }
  }

  sel.modes.assign(chosen.begin(), chosen.end());
  switch (q.criterion) {
  case Criterion::Target:
    sel.achieved = cumulativeShare(r, sel.modes).minCoeff();
    break;
  case Criterion::Threshold: {
    double smallest = 1;
    for (const std::int64_t m : sel.modes)
      smallest = std::min(smallest, r.share.row(candidate(r, m)).maxCoeff());
    sel.achieved = smallest;
    break;
  }
  case Criterion::Fmax: {
    double top = 0;
    for (const std::int64_t m : sel.modes) top = std::max(top, r.frequencyHz[candidate(r, m)]);
    sel.achieved = top;
    break;
  }
  case Criterion::List:
  case Criterion::NModes:
    sel.achieved = static_cast<double>(sel.modes.size());
    break;
  }
  return sel;
}

} // namespace flexdyn::synth
