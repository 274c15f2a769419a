#pragma once
// A control-system block (array drive, CMG, reaction jets): a hybrid system with continuous
// states x, a discrete mode held by the block (jets on or off, motor on or off, stuck or
// slipping), inputs u (sensor signals: angles, rates, commands, a holding torque) and outputs y
// (actuator commands: torques, forces, jet states):
//   x' = f(t, x, u; mode),   y = h(t, x, u; mode),
// and switching functions g_i(t, x, u; mode) whose zero crossings are the events. Within one
// mode f, h and g are smooth; the integrator locates each crossing (CVODE's root-finding, or a
// fixed step split at it) and calls onEvent there, which changes the mode. A block may instead
// be discrete: it samples its inputs every samplePeriod() and holds its outputs in between (a
// zero-order hold), its sample times being breakpoints of the integration.
//
// Outputs depend on the inputs, never on the structure's accelerations, so a block adds no
// algebraic loop. Signals, their order and units are each block's (its header). f, h and g
// allocate nothing. Solve wires sensors to inputs and outputs to actuators (solve/).
//
// Checkpoints. Everything a block holds outside x (its mode, a firing's start, held samples) is
// its discrete state: discreteSize() numbers that saveDiscrete writes and restoreDiscrete takes
// back, so that a run continued from them goes on exactly as the one that saved them.

#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::control {

/// A saved discrete-state value that is not a mode the block can be in.
class DiscreteStateError : public std::invalid_argument {
public:
  explicit DiscreteStateError(const std::string& what) : std::invalid_argument(what) {}
};

/// A saved mode value: an integer in [lo, hi], or a DiscreteStateError naming `what`.
int savedMode(double v, int lo, int hi, const char* what);

class ControlBlock {
public:
  virtual ~ControlBlock() = default;

  virtual int stateCount() const { return 0; }
  virtual int inputCount() const = 0;
  virtual int outputCount() const = 0;
  virtual int switchCount() const { return 0; }
  /// Names for results and the listing, one per state and per output ("motor_torque").
  virtual std::vector<std::string> stateNames() const { return {}; }
  virtual std::vector<std::string> outputNames() const = 0;

  /// The states and the mode at t0 from the inputs there (jets already firing if outside the
  /// deadband, say).
  virtual void initialize(double t0, const double* u, double* x) = 0;
  /// x' (stateCount values).
  virtual void derivatives(double /*t*/, const double* /*x*/, const double* /*u*/,
                           double* /*xdot*/) const {}
  /// y (outputCount values).
  virtual void outputs(double t, const double* x, const double* u, double* y) const = 0;
  /// g (switchCount values); an event where one crosses zero.
  virtual void switching(double /*t*/, const double* /*x*/, const double* /*u*/,
                         double* /*g*/) const {}
  /// At an event: crossed[i] is +1 (g_i rising through zero), -1 (falling) or 0. Changes the
  /// mode, and may reset x.
  virtual void onEvent(double /*t*/, double* /*x*/, const double* /*u*/,
                       const std::vector<int>& /*crossed*/) {}

  /// A discrete block's sample period (> 0); 0 for a continuous block.
  virtual double samplePeriod() const { return 0; }
  /// At a sample time: read u, update the held outputs (and x).
  virtual void sample(double /*t*/, double* /*x*/, const double* /*u*/) {}

  /// The discrete state's size, its values, and the block set back to them (DiscreteStateError
  /// for a value that is not one of its modes).
  virtual int discreteSize() const { return 0; }
  virtual void saveDiscrete(double* /*d*/) const {}
  virtual void restoreDiscrete(const double* /*d*/) {}
};

} // namespace flexdyn::control
