#include "control/ContinuousArrayDrive.hpp"

#include <cmath>

namespace flexdyn::control {

namespace {

void require(bool ok, const char* name, const char* range, double value) {
  if (!ok)
    throw ContinuousArrayDriveError("continuous array drive: " + std::string(name) + " = " +
                                    std::to_string(value) + " must be " + range);
}

} // namespace

ContinuousArrayDrive::ContinuousArrayDrive(const ContinuousDriveParameters& p) : p_(p) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  require(positive(p.A), "A", "finite and > 0", p.A);
  require(std::isfinite(p.K_B) && p.K_B >= 0, "K_B", "finite and >= 0", p.K_B);
  require(positive(p.T_F), "T_F", "finite and > 0", p.T_F);
  require(positive(p.T_M), "T_M", "finite and > 0", p.T_M);
  require(positive(p.G), "G", "finite and > 0", p.G);
  require(positive(p.K_G), "K_G", "finite and > 0", p.K_G);
  require(!std::isnan(p.torqueLimit) && p.torqueLimit > 0, "torqueLimit", "> 0 (or infinite)",
          p.torqueLimit);
}

std::vector<std::string> ContinuousArrayDrive::stateNames() const {
  return {"filtered_error", "motor_drive"};
}

std::vector<std::string> ContinuousArrayDrive::outputNames() const {
  return {"array_torque", "motor_torque", "error"};
}

void ContinuousArrayDrive::initialize(double /*t0*/, const double* u, double* x) {
  x[FilteredError] = u[ThetaCommand] - u[Theta];
  x[MotorDrive] = p_.A * x[FilteredError] - p_.K_B * u[ThetaRate];
  const double torque = unclampedTorque(x);
  saturation_ = torque > p_.torqueLimit    ? Saturation::High
                : torque < -p_.torqueLimit ? Saturation::Low
                                           : Saturation::Linear;
}

void ContinuousArrayDrive::derivatives(double /*t*/, const double* x, const double* u,
                                       double* xdot) const {
  const double e = u[ThetaCommand] - u[Theta];
  xdot[FilteredError] = (e - x[FilteredError]) / p_.T_F;
  xdot[MotorDrive] = (p_.A * x[FilteredError] - p_.K_B * u[ThetaRate] - x[MotorDrive]) / p_.T_M;
}

void ContinuousArrayDrive::outputs(double /*t*/, const double* x, const double* u,
                                   double* y) const {
  // Within a mode the torque is smooth: the limit by the mode, not by comparison.
  const double torque = saturation_ == Saturation::Linear
                            ? unclampedTorque(x)
                            : static_cast<int>(saturation_) * p_.torqueLimit;
  y[ArrayTorque] = torque;
  y[MotorTorque] = torque / p_.K_G;
  y[Error] = u[ThetaCommand] - u[Theta];
}

void ContinuousArrayDrive::switching(double /*t*/, const double* x, const double* /*u*/,
                                     double* g) const {
  if (!limited()) return;
  const double torque = unclampedTorque(x);
  g[0] = torque - p_.torqueLimit;
  g[1] = torque + p_.torqueLimit;
}

void ContinuousArrayDrive::onEvent(double /*t*/, double* /*x*/, const double* /*u*/,
                                   const std::vector<int>& crossed) {
  if (!limited()) return;
  if (crossed[0] > 0)
    saturation_ = Saturation::High;
  else if (crossed[0] < 0 && saturation_ == Saturation::High)
    saturation_ = Saturation::Linear;
  if (crossed[1] < 0)
    saturation_ = Saturation::Low;
  else if (crossed[1] > 0 && saturation_ == Saturation::Low)
    saturation_ = Saturation::Linear;
}

} // namespace flexdyn::control
