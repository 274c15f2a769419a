#pragma once
// The simplified control-moment-gyro attitude control of the report's Figure 9: per station
// axis, the attitude error through a lead-lag compensator, times a gain and the structure's
// inertia about the axis, through a torque limiter; optionally the CMG's own second-order loop
// (Reference 11's 1.414 Hz, 0.707) with its stored momentum and gyroscopic reaction.
//
// Channel i (axis x, y or z), input theta_i = attitude error (command - attitude, rad):
//   lead-lag   y_i = (1 + tau_lead s) / (1 + tau_lag s) theta_i, realised as
//              w_i' = (theta_i - w_i) / tau_lag,  y_i = r theta_i + (1 - r) w_i,
//              r = tau_lead / tau_lag
//   command    c_i = K I_ii y_i                                             (K in 1/s^2)
//   limiter    T_i = c_i while |c_i| <= T_max, +-T_max beyond (a mode per channel); switching
//              function g_i = |c_i| - T_max (saturation on rising, off falling), so T_i is
//              smooth within a mode.
// A positive error commands a positive torque: with theta_i = -attitude the loop is negative
// feedback, I theta'' = -K I (lead-lag of theta) on a rigid axis.
//
// Without the CMG loop the output is T_i itself: the torque on the station about axis i.
// With it, T_i drives the CMG's output torque T_g,i through
//   T_g,i'' = w_n^2 (T_i - T_g,i) - 2 zeta w_n T_g,i'                     (w_n = 2 pi f_n)
// and the CMG's momentum H (station axes, 3 states) takes the reaction:
//   H' = -T_g           (the station-axis derivative; T_g is zero about uncontrolled axes)
//   torque on the station = T_g - omega x H,
// omega being the station's rate (3 more inputs, station axes, rad/s). Then H' + omega x H is
// the inertial rate of the CMG's momentum and equals minus the torque on the station, so
// station plus CMG conserve angular momentum.
//
// Start (initialize): every dynamic state at rest, w = 0, T_g = T_g' = 0, H = H0: the control
// is switched on at t0, so an error present then acts as a step (y(t0) = r theta(t0)); the
// limiter's mode from c(t0).
//
// Signals. Inputs: theta_i per channel, then (loop on) omega_x, omega_y, omega_z. Outputs: the
// torque on the station (x, y, z; zero about uncontrolled axes without the loop), then each
// channel's limited command T_i. States: w_i per channel, then (loop on) T_g,i and T_g,i' per
// channel, then H_x, H_y, H_z. Switching functions: g_i per channel.

#include "control/ControlBlock.hpp"

#include <Eigen/Dense>

#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::control {

/// A bad CMG parameter (the message names it).
class CmgError : public std::invalid_argument {
public:
  explicit CmgError(const std::string& what) : std::invalid_argument(what) {}
};

/// One controlled station axis.
struct CmgChannel {
  int axis = 0;           ///< 0 = x, 1 = y, 2 = z (station axes)
  double inertia = 0;     ///< I_ii, kg m^2 or slug ft^2 (> 0)
  double gain = 0;        ///< K, 1/s^2 (> 0)
  double leadTime = 0;    ///< tau_lead, s (>= 0)
  double lagTime = 1;     ///< tau_lag, s (> 0)
  double torqueLimit = 0; ///< T_max, N m or ft lbf (> 0; infinity: no limit)
};

struct SimplifiedCmgParameters {
  std::vector<CmgChannel> channels; ///< each axis once
  bool cmgLoop = false;             ///< the second-order CMG loop, momentum and reaction
  double naturalFrequency = 1.414;  ///< f_n, Hz (Reference 11 via the report)
  double dampingRatio = 0.707;      ///< zeta
  Eigen::Vector3d initialMomentum = Eigen::Vector3d::Zero(); ///< H0, station axes
};

class SimplifiedCmg : public ControlBlock {
public:
  /// Throws CmgError naming the first bad parameter.
  explicit SimplifiedCmg(SimplifiedCmgParameters parameters);

  const SimplifiedCmgParameters& parameters() const { return p_; }

  int stateCount() const override { return p_.cmgLoop ? 3 * channelCount() + 3 : channelCount(); }
  int inputCount() const override { return channelCount() + (p_.cmgLoop ? 3 : 0); }
  int outputCount() const override { return 3 + channelCount(); }
  int switchCount() const override { return channelCount(); }
  std::vector<std::string> stateNames() const override;
  std::vector<std::string> outputNames() const override;

  void initialize(double t0, const double* u, double* x) override;
  void derivatives(double t, const double* x, const double* u, double* xdot) const override;
  void outputs(double t, const double* x, const double* u, double* y) const override;
  void switching(double t, const double* x, const double* u, double* g) const override;
  void onEvent(double t, double* x, const double* u, const std::vector<int>& crossed) override;

  /// The limiters' modes, one per channel.
  int discreteSize() const override { return channelCount(); }
  void saveDiscrete(double* d) const override;
  void restoreDiscrete(const double* d) override;

  /// The limiter's mode of channel c: 0 linear, +-1 saturated at +-T_max.
  int saturation(int c) const { return saturation_[c]; }
  /// Index of H_x in the states (loop on).
  int momentumIndex() const { return 3 * channelCount(); }

private:
  int channelCount() const { return static_cast<int>(p_.channels.size()); }
  double command(int c, const double* x, const double* u) const; // c_i before the limiter
  double limited(int c, const double* x, const double* u) const; // T_i

  SimplifiedCmgParameters p_;
  double omegaN_ = 0; // rad/s
  std::vector<int> saturation_;
};

} // namespace flexdyn::control
