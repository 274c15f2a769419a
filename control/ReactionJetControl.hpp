#pragma once
// Reaction jet attitude control (the report's RCS, eq. 26-27): constant-thrust jets fired on
// and off by a deadband on an equivalent attitude/rate error, one channel per station axis.
//
// Channel i (axis x, y or z), inputs theta_i (attitude error = command - attitude, rad) and
// omega_i (the station's rate about the axis, rad/s):
//   e_i = K1 (K2 theta_i - omega_i)                                               (eq. 27)
// with K1 in s and K2 in 1/s, so e_i is an angle. The report's theta_o is the error, so a
// positive error calls for a positive torque, and the rate term opposes the motion: with
// theta_i = -attitude the law is negative feedback on attitude and rate. Eq. 26's unit step,
// applied on both sides: the channel's firing state s_i is
//   +1 from e_i rising through +theta_DB,  -1 from e_i falling through -theta_DB,
// and returns to 0 when e_i falls back through +(theta_DB - h) (from +1), or rises back through
// -(theta_DB - h) (from -1), h being the hysteresis (0 <= h <= theta_DB; h = 0 is eq. 26). With
// a minimum on-time tau_min > 0 a firing lasts at least tau_min: a crossing of the off line
// before t_on + tau_min is ignored, and at t_on + tau_min the channel is off if e_i is inside
// the off line, still on if outside it, or fires the other way if e_i is beyond the other
// side's on line.
//
// Jets: any number, each on one channel's axis with a sign (+1: fires while s_i = +1, -1:
// while s_i = -1) and a thrust (N or lbf; where a jet sits and points is solve's geometry).
//
// Signals. Inputs: (theta_i, omega_i) per channel, in channel order. Outputs: each jet's on
// state (0 or 1) in jet order, then each channel's s_i (-1, 0, +1). States (optional): each
// jet's total impulse, integral of thrust * on dt (propellant use). Switching functions, three
// per channel, smooth (affine in e_i or t) within a mode:
//   g_up  = e_i - a_up,   a_up  = theta_DB - h while s_i = +1, theta_DB otherwise,
//   g_low = e_i + a_low,  a_low = theta_DB - h while s_i = -1, theta_DB otherwise,
//   g_min = t - (t_on + tau_min) while a minimum on-time holds, 1 otherwise.
//
// Rigid single axis I theta'' = T s (T: the channel's torque), limit cycles (docs/theory.md,
// "Control systems: reaction jets and the simplified CMG"): with h > 0 the firings last
// h / (K1 a), a = T / I, and the period is 2 h / (K1 a) + 4 (2 theta_DB - h) / (K2 h); with
// h = 0 and tau_min = 0 a trajectory reaching e = +-theta_DB with |K2 omega| < a slides along
// the line (chattering without end): give h or tau_min for a limit cycle.

#include "control/ControlBlock.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::control {

/// A bad reaction-jet parameter (the message names it).
class ReactionJetError : public std::invalid_argument {
public:
  explicit ReactionJetError(const std::string& what) : std::invalid_argument(what) {}
};

/// One controlled station axis (eq. 27's constants and the deadband logic).
struct JetChannel {
  int axis = 0;             ///< 0 = x, 1 = y, 2 = z (station axes)
  double k1 = 1;            ///< K1, s (> 0)
  double k2 = 1;            ///< K2, 1/s (> 0)
  double deadband = 0;      ///< theta_DB, rad (> 0)
  double hysteresis = 0;    ///< h, rad (0 <= h <= theta_DB): off at e = +-(theta_DB - h)
  double minimumOnTime = 0; ///< tau_min, s (>= 0)
};

/// One constant-thrust jet.
struct ReactionJet {
  int axis = 0;      ///< the channel's axis (0, 1, 2)
  int sign = 1;      ///< +1: on while the channel fires +1; -1: while it fires -1
  double thrust = 0; ///< N or lbf (> 0)
};

struct ReactionJetParameters {
  std::vector<JetChannel> channels; ///< one per controlled axis, each axis once
  std::vector<ReactionJet> jets;    ///< at least one per channel and sign
  bool impulseStates = true;        ///< carry each jet's total impulse as a state
};

class ReactionJetControl : public ControlBlock {
public:
  /// Throws ReactionJetError naming the first bad parameter.
  explicit ReactionJetControl(ReactionJetParameters parameters);

  const ReactionJetParameters& parameters() const { return p_; }

  int stateCount() const override;
  int inputCount() const override { return 2 * channelCount(); }
  int outputCount() const override { return jetCount() + channelCount(); }
  int switchCount() const override { return 3 * channelCount(); }
  std::vector<std::string> stateNames() const override;
  std::vector<std::string> outputNames() const override;

  void initialize(double t0, const double* u, double* x) override;
  void derivatives(double t, const double* x, const double* u, double* xdot) const override;
  void outputs(double t, const double* x, const double* u, double* y) const override;
  void switching(double t, const double* x, const double* u, double* g) const override;
  void onEvent(double t, double* x, const double* u, const std::vector<int>& crossed) override;
  /// Per channel: s_i, the firing's start t_on and whether the minimum on-time holds (0 or 1).
  int discreteSize() const override { return 3 * channelCount(); }
  void saveDiscrete(double* d) const override;
  void restoreDiscrete(const double* d) override;

  /// e_i of channel c from the inputs (eq. 27).
  double equivalentError(int c, const double* u) const;
  /// The firing state s_i of channel c (-1, 0, +1).
  int firing(int c) const { return mode_[c].firing; }

private:
  struct ChannelMode {
    int firing = 0;    // s_i
    double tOn = 0;    // start of the present firing
    bool held = false; // within the minimum on-time
  };

  int channelCount() const { return static_cast<int>(p_.channels.size()); }
  int jetCount() const { return static_cast<int>(p_.jets.size()); }
  bool jetOn(int j) const;
  void fire(int c, int s, double t);

  ReactionJetParameters p_;
  std::vector<int> jetChannel_; // the channel of each jet
  std::vector<ChannelMode> mode_;
};

} // namespace flexdyn::control
