#include "control/SimplifiedCmg.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace flexdyn::control {

namespace {

constexpr const char* kAxisName[3] = {"x", "y", "z"};

void require(bool ok, const std::string& what) {
  if (!ok) throw CmgError("simplified CMG: " + what);
}

bool positive(double v) {
  return std::isfinite(v) && v > 0;
}

std::string channelKey(int c, const char* key) {
  return "channels[" + std::to_string(c) + "]." + key;
}

} // namespace

SimplifiedCmg::SimplifiedCmg(SimplifiedCmgParameters parameters) : p_(std::move(parameters)) {
  require(!p_.channels.empty(), "channels must name at least one axis");
  bool seen[3] = {false, false, false};
  for (int c = 0; c < channelCount(); ++c) {
    const CmgChannel& ch = p_.channels[c];
    require(ch.axis >= 0 && ch.axis <= 2, channelKey(c, "axis") + " must be 0, 1 or 2 (x, y, z)");
    require(!seen[ch.axis], channelKey(c, "axis") + " repeats axis " + kAxisName[ch.axis]);
    seen[ch.axis] = true;
    require(positive(ch.inertia), channelKey(c, "inertia") + " must be finite and > 0");
    require(positive(ch.gain), channelKey(c, "gain") + " must be finite and > 0");
    require(std::isfinite(ch.leadTime) && ch.leadTime >= 0,
            channelKey(c, "leadTime") + " must be finite and >= 0");
    require(positive(ch.lagTime), channelKey(c, "lagTime") + " must be finite and > 0");
    require(ch.torqueLimit > 0, channelKey(c, "torqueLimit") + " must be > 0 (or infinity)");
  }
  if (p_.cmgLoop) {
    require(positive(p_.naturalFrequency), "naturalFrequency must be finite and > 0");
    require(positive(p_.dampingRatio), "dampingRatio must be finite and > 0");
    require(p_.initialMomentum.allFinite(), "initialMomentum must be finite");
  }
  omegaN_ = 2 * std::numbers::pi * p_.naturalFrequency;
  saturation_.assign(channelCount(), 0);
}

std::vector<std::string> SimplifiedCmg::stateNames() const {
  std::vector<std::string> names;
  for (const CmgChannel& ch : p_.channels)
    names.push_back(std::string("leadlag_") + kAxisName[ch.axis]);
  if (!p_.cmgLoop) return names;
  for (const CmgChannel& ch : p_.channels) {
    names.push_back(std::string("cmg_torque_") + kAxisName[ch.axis]);
    names.push_back(std::string("cmg_torque_rate_") + kAxisName[ch.axis]);
  }
  for (const char* a : kAxisName) names.push_back(std::string("cmg_momentum_") + a);
  return names;
}

std::vector<std::string> SimplifiedCmg::outputNames() const {
  std::vector<std::string> names;
  for (const char* a : kAxisName) names.push_back(std::string("torque_") + a);
  for (const CmgChannel& ch : p_.channels)
    names.push_back(std::string("commanded_torque_") + kAxisName[ch.axis]);
  return names;
}

double SimplifiedCmg::command(int c, const double* x, const double* u) const {
  const CmgChannel& ch = p_.channels[c];
  const double r = ch.leadTime / ch.lagTime;
  const double y = r * u[c] + (1 - r) * x[c]; // lead-lag (Figure 9)
  return ch.gain * ch.inertia * y;
}

double SimplifiedCmg::limited(int c, const double* x, const double* u) const {
  return saturation_[c] == 0 ? command(c, x, u) : saturation_[c] * p_.channels[c].torqueLimit;
}

void SimplifiedCmg::initialize(double, const double* u, double* x) {
  for (int i = 0; i < stateCount(); ++i) x[i] = 0;
  if (p_.cmgLoop)
    for (int k = 0; k < 3; ++k) x[momentumIndex() + k] = p_.initialMomentum[k];
  for (int c = 0; c < channelCount(); ++c) {
    const double cmd = command(c, x, u);
    saturation_[c] = std::abs(cmd) > p_.channels[c].torqueLimit ? (cmd > 0 ? 1 : -1) : 0;
  }
}

void SimplifiedCmg::derivatives(double, const double* x, const double* u, double* xdot) const {
  const int n = channelCount();
  for (int c = 0; c < n; ++c) xdot[c] = (u[c] - x[c]) / p_.channels[c].lagTime;
  if (!p_.cmgLoop) return;
  const double zeta = p_.dampingRatio;
  double* hdot = xdot + momentumIndex();
  hdot[0] = hdot[1] = hdot[2] = 0;
  for (int c = 0; c < n; ++c) {
    const double tg = x[n + 2 * c], tgRate = x[n + 2 * c + 1];
    xdot[n + 2 * c] = tgRate;
    xdot[n + 2 * c + 1] = omegaN_ * omegaN_ * (limited(c, x, u) - tg) - 2 * zeta * omegaN_ * tgRate;
    hdot[p_.channels[c].axis] = -tg; // the CMG absorbs the reaction of its output torque
  }
}

void SimplifiedCmg::outputs(double, const double* x, const double* u, double* y) const {
  const int n = channelCount();
  y[0] = y[1] = y[2] = 0;
  for (int c = 0; c < n; ++c) {
    y[3 + c] = limited(c, x, u);
    y[p_.channels[c].axis] = p_.cmgLoop ? x[n + 2 * c] : y[3 + c];
  }
  if (!p_.cmgLoop) return;
  const Eigen::Map<const Eigen::Vector3d> h(x + momentumIndex()), omega(u + n);
  Eigen::Map<Eigen::Vector3d>(y) -= omega.cross(h); // gyroscopic reaction on the station
}

void SimplifiedCmg::switching(double, const double* x, const double* u, double* g) const {
  for (int c = 0; c < channelCount(); ++c)
    g[c] = std::abs(command(c, x, u)) - p_.channels[c].torqueLimit;
}

void SimplifiedCmg::onEvent(double, double* x, const double* u, const std::vector<int>& crossed) {
  for (int c = 0; c < channelCount(); ++c) {
    if (crossed[c] == 1) saturation_[c] = command(c, x, u) > 0 ? 1 : -1;
    if (crossed[c] == -1) saturation_[c] = 0;
  }
}

void SimplifiedCmg::saveDiscrete(double* d) const {
  std::copy(saturation_.begin(), saturation_.end(), d);
}

void SimplifiedCmg::restoreDiscrete(const double* d) {
  for (int c = 0; c < channelCount(); ++c) saturation_[c] = savedMode(d[c], -1, 1, "CMG limiter");
}

} // namespace flexdyn::control
