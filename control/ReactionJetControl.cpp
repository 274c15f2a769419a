#include "control/ReactionJetControl.hpp"

#include <cmath>
#include <utility>

namespace flexdyn::control {

namespace {

constexpr const char* kAxisName[3] = {"x", "y", "z"};

void require(bool ok, const std::string& what) {
  if (!ok) throw ReactionJetError("reaction jets: " + what);
}

bool positive(double v) {
  return std::isfinite(v) && v > 0;
}

std::string channelKey(int c, const char* key) {
  return "channels[" + std::to_string(c) + "]." + key;
}

} // namespace

ReactionJetControl::ReactionJetControl(ReactionJetParameters parameters)
    : p_(std::move(parameters)) {
  require(!p_.channels.empty(), "channels must name at least one axis");
  int channelOfAxis[3] = {-1, -1, -1};
  for (int c = 0; c < channelCount(); ++c) {
    const JetChannel& ch = p_.channels[c];
    require(ch.axis >= 0 && ch.axis <= 2, channelKey(c, "axis") + " must be 0, 1 or 2 (x, y, z)");
    require(channelOfAxis[ch.axis] < 0,
            channelKey(c, "axis") + " repeats axis " + kAxisName[ch.axis]);
    channelOfAxis[ch.axis] = c;
    require(positive(ch.k1), channelKey(c, "k1") + " must be finite and > 0");
    require(positive(ch.k2), channelKey(c, "k2") + " must be finite and > 0");
    require(positive(ch.deadband), channelKey(c, "deadband") + " must be finite and > 0");
    require(std::isfinite(ch.hysteresis) && ch.hysteresis >= 0 && ch.hysteresis <= ch.deadband,
            channelKey(c, "hysteresis") + " must lie in [0, deadband]");
    require(std::isfinite(ch.minimumOnTime) && ch.minimumOnTime >= 0,
            channelKey(c, "minimumOnTime") + " must be finite and >= 0");
  }
  require(!p_.jets.empty(), "jets must list at least one jet");
  std::vector<int> plus(channelCount(), 0), minus(channelCount(), 0);
  for (int j = 0; j < jetCount(); ++j) {
    const ReactionJet& jet = p_.jets[j];
    const std::string key = "jets[" + std::to_string(j) + "].";
    require(jet.axis >= 0 && jet.axis <= 2 && channelOfAxis[jet.axis] >= 0,
            key + "axis must be the axis of a channel");
    require(jet.sign == 1 || jet.sign == -1, key + "sign must be +1 or -1");
    require(positive(jet.thrust), key + "thrust must be finite and > 0");
    const int c = channelOfAxis[jet.axis];
    jetChannel_.push_back(c);
    ++(jet.sign > 0 ? plus : minus)[c];
  }
  for (int c = 0; c < channelCount(); ++c)
    require(plus[c] > 0 && minus[c] > 0, "jets must give axis " +
                                             std::string(kAxisName[p_.channels[c].axis]) +
                                             " at least one jet of each sign");
  mode_.resize(channelCount());
}

int ReactionJetControl::stateCount() const {
  return p_.impulseStates ? jetCount() : 0;
}

std::vector<std::string> ReactionJetControl::stateNames() const {
  std::vector<std::string> names;
  if (p_.impulseStates)
    for (int j = 0; j < jetCount(); ++j) names.push_back("jet" + std::to_string(j) + "_impulse");
  return names;
}

std::vector<std::string> ReactionJetControl::outputNames() const {
  std::vector<std::string> names;
  for (int j = 0; j < jetCount(); ++j) names.push_back("jet" + std::to_string(j) + "_on");
  for (const JetChannel& ch : p_.channels)
    names.push_back(std::string("firing_") + kAxisName[ch.axis]);
  return names;
}

double ReactionJetControl::equivalentError(int c, const double* u) const {
  const JetChannel& ch = p_.channels[c];
  return ch.k1 * (ch.k2 * u[2 * c] - u[2 * c + 1]); // eq. 27
}

bool ReactionJetControl::jetOn(int j) const {
  return mode_[jetChannel_[j]].firing == p_.jets[j].sign;
}

void ReactionJetControl::fire(int c, int s, double t) {
  mode_[c] = {s, t, s != 0 && p_.channels[c].minimumOnTime > 0};
}

void ReactionJetControl::initialize(double t0, const double* u, double* x) {
  for (int c = 0; c < channelCount(); ++c) {
    const double e = equivalentError(c, u);
    const double db = p_.channels[c].deadband;
    fire(c, e > db ? 1 : (e < -db ? -1 : 0), t0); // eq. 26 on both sides
  }
  for (int i = 0; i < stateCount(); ++i) x[i] = 0;
}

void ReactionJetControl::derivatives(double, const double*, const double*, double* xdot) const {
  if (!p_.impulseStates) return;
  for (int j = 0; j < jetCount(); ++j) xdot[j] = jetOn(j) ? p_.jets[j].thrust : 0;
}

void ReactionJetControl::outputs(double, const double*, const double*, double* y) const {
  for (int j = 0; j < jetCount(); ++j) y[j] = jetOn(j) ? 1 : 0;
  for (int c = 0; c < channelCount(); ++c) y[jetCount() + c] = mode_[c].firing;
}

void ReactionJetControl::switching(double t, const double*, const double* u, double* g) const {
  for (int c = 0; c < channelCount(); ++c) {
    const JetChannel& ch = p_.channels[c];
    const ChannelMode& m = mode_[c];
    const double e = equivalentError(c, u);
    const double off = ch.deadband - ch.hysteresis;
    g[3 * c] = e - (m.firing == 1 ? off : ch.deadband);
    g[3 * c + 1] = e + (m.firing == -1 ? off : ch.deadband);
    g[3 * c + 2] = m.held ? t - (m.tOn + ch.minimumOnTime) : 1;
  }
}

void ReactionJetControl::onEvent(double t, double*, const double* u,
                                 const std::vector<int>& crossed) {
  for (int c = 0; c < channelCount(); ++c) {
    const JetChannel& ch = p_.channels[c];
    ChannelMode& m = mode_[c];
    const int up = crossed[3 * c], low = crossed[3 * c + 1], timed = crossed[3 * c + 2];
    if (m.firing != 0 && timed == 1) {
      // End of the minimum on-time: decide from where e is now.
      const double e = m.firing * equivalentError(c, u); // along the firing direction
      m.held = false;
      if (e <= ch.deadband - ch.hysteresis) fire(c, e < -ch.deadband ? -m.firing : 0, t);
      continue;
    }
    if (m.held) continue;
    if ((m.firing == 1 && up == -1) || (m.firing == -1 && low == 1)) fire(c, 0, t);
    if (m.firing == 0) {
      if (up == 1)
        fire(c, 1, t);
      else if (low == -1)
        fire(c, -1, t);
    }
  }
}

void ReactionJetControl::saveDiscrete(double* d) const {
  for (const ChannelMode& m : mode_) {
    *d++ = m.firing;
    *d++ = m.tOn;
    *d++ = m.held ? 1 : 0;
  }
}

void ReactionJetControl::restoreDiscrete(const double* d) {
  for (ChannelMode& m : mode_) {
    const int firing = savedMode(d[0], -1, 1, "jet channel firing");
    if (!std::isfinite(d[1])) throw DiscreteStateError("saved jet firing start is not finite");
    m = {firing, d[1], savedMode(d[2], 0, 1, "jet channel hold") == 1};
    d += 3;
  }
}

} // namespace flexdyn::control
