#pragma once
// The continuous-drive orientation control system of one solar-array hinge axis (report
// Figure 7, text p. "A continuous-type drive system ..."): a DC torque motor continuously
// correcting the array's angle error.
//
//   theta_c -->(+)-- e --[ 1/(1+T_F s) ]-- e_f --[ A ]-->(+)-- v --[ 1/(1+T_M s) ]-- m --[ G ]--[
//   K_G ]--> T_A
//              (-)                                       (-) (limit)
//   theta ------'                          theta_dot --[ K_B ]--'
//
//   e_f' = (e - e_f) / T_F,  e = theta_c - theta            filtered error (rad)
//   m'   = (A e_f - K_B theta_dot - m) / T_M                 motor drive after the lag
//   T_A  = K_G G m, clamped to +-torqueLimit                 torque on the array
//
// The report's text fixes the order (error, filter, back-EMF "added negatively to the filtered
// error signal", a first-order lag); its constant list names A and T_M the bus voltage
// generator's gain and time constant, K_B the back-EMF coefficient, G the motor coefficient and
// K_G the gear ratio. Figure 7 itself is not in the text, so these are assumptions:
//   - the filter is a unit-gain first-order lag with time constant T_F (not named in the
//     report's list);
//   - A scales the filtered error only and K_B theta_dot is subtracted after it, both in the
//     drive signal's units (volts): A in V/rad, K_B in V s/rad;
//   - K_B multiplies the ARRAY rate (the text: "array angular rate is multiplied by the back EMF
//     coefficient"): a motor-side constant k_b (per motor rad/s) enters as K_B = k_b K_G;
//   - G is the motor torque per unit drive (N m/V) and K_G multiplies the motor torque into the
//     array torque (the motor turns K_G times faster than the array);
//   - the optional limit clamps the array torque; the lag state is not held at the limit.
// With the station fixed and a rigid array J theta'' = T_A the loop is type 1: a command step
// leaves no error, a command ramp omega_c the error K_B omega_c / A (docs/theory.md, "Control
// systems: array drives"). The station gets -T_A (solve/).
//
// Signals. Inputs: theta_c, theta, theta_dot (rad, rad/s, about the hinge axis, relative to the
// station). Outputs: array_torque (T_A), motor_torque (T_A / K_G), error (e). States:
// filtered_error (e_f), motor_drive (m). With a finite limit, two switching functions
// K_G G m -+ torqueLimit mark entering and leaving saturation.

#include "control/ControlBlock.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace flexdyn::control {

/// A bad drive parameter; what() names it.
class ContinuousArrayDriveError : public std::invalid_argument {
public:
  explicit ContinuousArrayDriveError(const std::string& what) : std::invalid_argument(what) {}
};

/// Figure 7's constants (no defaults: the report's values are in its Reference 2).
struct ContinuousDriveParameters {
  double A = 0;   ///< amplifier (bus voltage generator) gain, V/rad, > 0
  double K_B = 0; ///< back-EMF coefficient on the array rate, V s/rad, >= 0
  double T_F = 0; ///< error filter time constant, s, > 0
  double T_M = 0; ///< motor (bus voltage generator) lag time constant, s, > 0
  double G = 0;   ///< motor coefficient, torque per volt, > 0
  double K_G = 0; ///< gear ratio, array torque per motor torque, > 0
  double torqueLimit = std::numeric_limits<double>::infinity(); ///< on the array, > 0
};

class ContinuousArrayDrive : public ControlBlock {
public:
  enum Input { ThetaCommand, Theta, ThetaRate, InputCount };
  enum Output { ArrayTorque, MotorTorque, Error, OutputCount };
  enum State { FilteredError, MotorDrive, StateCount };
  /// The mode: the array torque at -torqueLimit, unclamped, or at +torqueLimit.
  enum class Saturation { Low = -1, Linear = 0, High = 1 };

  /// Throws ContinuousArrayDriveError naming a non-finite or out-of-range parameter.
  explicit ContinuousArrayDrive(const ContinuousDriveParameters& p);

  const ContinuousDriveParameters& parameters() const { return p_; }
  Saturation saturation() const { return saturation_; }

  int stateCount() const override { return StateCount; }
  int inputCount() const override { return InputCount; }
  int outputCount() const override { return OutputCount; }
  int switchCount() const override { return limited() ? 2 : 0; }
  std::vector<std::string> stateNames() const override;
  std::vector<std::string> outputNames() const override;

  /// Equilibrium with the inputs at t0 (the drive has been running with them): e_f = e,
  /// m = A e - K_B theta_dot; the saturation from the unclamped torque.
  void initialize(double t0, const double* u, double* x) override;
  void derivatives(double t, const double* x, const double* u, double* xdot) const override;
  void outputs(double t, const double* x, const double* u, double* y) const override;
  /// g0 = K_G G m - limit, g1 = K_G G m + limit (none without a limit).
  void switching(double t, const double* x, const double* u, double* g) const override;
  void onEvent(double t, double* x, const double* u, const std::vector<int>& crossed) override;
  /// The saturation.
  int discreteSize() const override { return 1; }
  void saveDiscrete(double* d) const override { d[0] = static_cast<int>(saturation_); }
  void restoreDiscrete(const double* d) override {
    saturation_ = static_cast<Saturation>(savedMode(d[0], -1, 1, "drive saturation"));
  }

private:
  bool limited() const { return p_.torqueLimit < std::numeric_limits<double>::infinity(); }
  double unclampedTorque(const double* x) const { return p_.K_G * p_.G * x[MotorDrive]; }

  ContinuousDriveParameters p_;
  Saturation saturation_ = Saturation::Linear;
};

} // namespace flexdyn::control
