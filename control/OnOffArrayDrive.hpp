#pragma once
// The non-linear (on-off) orientation control system of one solar-array hinge axis with
// Coulomb friction in the drive (report Figure 8 and its text: "When the array error exceeds
// some preselected threshold value, the motor is turned on until the array is driven to a null
// position at which point the motor is switched off").
//
//                   +--- on when |e| > theta_eps (direction sign e) ---+
//   theta_c -->(+)--| off when e reaches the null (e crosses 0)        |--[ K_M ]--[1/(1+T_L s)]--
//   T_m theta -----(-)  +--------------------------------------------------+
//
//   friction:  SLIP (theta_dot != 0, direction s):  T_f = -K_F s,   T_A = T_m + T_f
//              STICK (hinge locked by solve):        T_f = T_h - T_m (what holds), T_A = T_h
//
// Motor. Off, or on towards the error's sign at switch-on with torque magnitude K_M on the
// array (the report's "torque to solar array": the gear is inside K_M); optionally through a
// first-order lag T_L (a state; T_L = 0: no lag, the torque steps). The report lists theta_eps
// as a "scale factor"; here it is the threshold of its text. Between the threshold and the null
// the motor keeps its mode (the hysteresis that makes it on-off); at t0 it starts on only if
// |e| > theta_eps, with the lag at its on (or off) value.
//
// Friction (the report's text: at rest, a motor torque below the friction torque drives
// nothing; rotating, the torque on the array is the motor torque less the friction). A stuck
// hinge is a constraint in the structure, not a stiff spring: while STICK the block outputs
// locked = 1 and solve holds theta_dot = 0. The block then needs the holding torque input T_h:
// the torque about the hinge axis, on the array (its reaction on the station), positive in the
// sense of theta, that the hinge must transmit in total to keep the relative acceleration zero
// in the present state (for a rigid array and a fixed station with no other load, 0). T_h does
// not depend on how the hinge torque is split between motor and friction, so the friction's
// share T_h - T_m is the block's to compute and no output feeds back into an input. Events:
//   STICK -> SLIP  when |T_h - T_m| exceeds K_F; the array slips towards s = -sign(T_h - T_m)
//                  (the hinge transmits less than T_h by that much) with friction +K_F sign(.);
//   SLIP  -> STICK when theta_dot crosses 0 against s and |T_h - T_m| <= K_F; otherwise it
//                  slips on in the new direction -sign(T_h - T_m) (a reversal).
// T_h is read while stuck and at events; solve may pass anything elsewhere. The friction power
// T_f theta_dot is zero while stuck, so the friction work integral is the slipping part only.
//
// Signals. Inputs: theta_c, theta, theta_dot (rad, rad/s, relative to the station), T_h
// (torque). Outputs: array_torque (T_A = T_m + T_f), motor_torque (T_m), friction_torque (T_f),
// locked (1 stuck, 0 slipping). States: lagged_motor_torque (only with T_L > 0). Switching
// functions:
//   g0 = |e| - theta_eps (motor off; rising: on)  or  d e (motor on towards d; falling: off),
//   g1 = K_F - |T_h - T_m| (stuck; falling: slip) or  s theta_dot (slipping; falling: stop).

#include "control/ControlBlock.hpp"

#include <stdexcept>
#include <string>

namespace flexdyn::control {

/// A bad drive parameter; what() names it.
class OnOffArrayDriveError : public std::invalid_argument {
public:
  explicit OnOffArrayDriveError(const std::string& what) : std::invalid_argument(what) {}
};

/// Figure 8's constants (no defaults: the report's values are in its Reference 2).
struct OnOffDriveParameters {
  double K_M = 0;      ///< motor torque on the array when on, > 0
  double K_F = 0;      ///< Coulomb friction torque magnitude, >= 0
  double thetaEps = 0; ///< switch-on threshold theta_eps, rad, > 0
  double T_L = 0;      ///< motor torque lag time constant, s, >= 0 (0: none)
};

class OnOffArrayDrive : public ControlBlock {
public:
  enum Input { ThetaCommand, Theta, ThetaRate, HoldingTorque, InputCount };
  enum Output { ArrayTorque, MotorTorque, FrictionTorque, Locked, OutputCount };

  /// Throws OnOffArrayDriveError naming a non-finite or out-of-range parameter.
  explicit OnOffArrayDrive(const OnOffDriveParameters& p);

  const OnOffDriveParameters& parameters() const { return p_; }
  /// The motor's mode: 0 off, +-1 on towards +-theta.
  int motorDirection() const { return motor_; }
  /// The friction's mode: 0 stuck, +-1 slipping towards +-theta.
  int slipDirection() const { return slip_; }

  int stateCount() const override { return p_.T_L > 0 ? 1 : 0; }
  int inputCount() const override { return InputCount; }
  int outputCount() const override { return OutputCount; }
  int switchCount() const override { return 2; }
  std::vector<std::string> stateNames() const override;
  std::vector<std::string> outputNames() const override;

  /// Motor on if |e| > theta_eps; slipping towards sign(theta_dot) if theta_dot != 0, else
  /// stuck unless |T_h - T_m| > K_F.
  void initialize(double t0, const double* u, double* x) override;
  void derivatives(double t, const double* x, const double* u, double* xdot) const override;
  void outputs(double t, const double* x, const double* u, double* y) const override;
  void switching(double t, const double* x, const double* u, double* g) const override;
  /// The motor first (g0), then the friction against the new motor torque (g1, and a stuck
  /// hinge that a motor switch-on breaks loose).
  void onEvent(double t, double* x, const double* u, const std::vector<int>& crossed) override;
  /// The motor's and the friction's modes.
  int discreteSize() const override { return 2; }
  void saveDiscrete(double* d) const override {
    d[0] = motor_;
    d[1] = slip_;
  }
  void restoreDiscrete(const double* d) override {
    motor_ = savedMode(d[0], -1, 1, "drive motor");
    slip_ = savedMode(d[1], -1, 1, "drive slip");
  }

private:
  double motorTorque(const double* x) const { return p_.T_L > 0 ? x[0] : p_.K_M * motor_; }
  // The friction's share of the holding torque, T_h - T_m.
  double frictionToHold(const double* x, const double* u) const {
    return u[HoldingTorque] - motorTorque(x);
  }
  // Stuck, or slipping the way the hinge gives if friction cannot hold.
  int stickOrSlip(const double* x, const double* u) const;

  OnOffDriveParameters p_;
  int motor_ = 0;
  int slip_ = 0;
};

} // namespace flexdyn::control
