#include "control/OnOffArrayDrive.hpp"

#include <cmath>

namespace flexdyn::control {

namespace {

void require(bool ok, const char* name, const char* range, double value) {
  if (!ok)
    throw OnOffArrayDriveError("on-off array drive: " + std::string(name) + " = " +
                               std::to_string(value) + " must be " + range);
}

int sign(double v) {
  return (v > 0) - (v < 0);
}

} // namespace

OnOffArrayDrive::OnOffArrayDrive(const OnOffDriveParameters& p) : p_(p) {
  require(std::isfinite(p.K_M) && p.K_M > 0, "K_M", "finite and > 0", p.K_M);
  require(std::isfinite(p.K_F) && p.K_F >= 0, "K_F", "finite and >= 0", p.K_F);
  require(std::isfinite(p.thetaEps) && p.thetaEps > 0, "theta_eps", "finite and > 0", p.thetaEps);
  require(std::isfinite(p.T_L) && p.T_L >= 0, "T_L", "finite and >= 0", p.T_L);
}

std::vector<std::string> OnOffArrayDrive::stateNames() const {
  if (p_.T_L > 0) return {"lagged_motor_torque"};
  return {};
}

std::vector<std::string> OnOffArrayDrive::outputNames() const {
  return {"array_torque", "motor_torque", "friction_torque", "locked"};
}

int OnOffArrayDrive::stickOrSlip(const double* x, const double* u) const {
  const double hold = frictionToHold(x, u);
  return std::abs(hold) <= p_.K_F ? 0 : -sign(hold);
}

void OnOffArrayDrive::initialize(double /*t0*/, const double* u, double* x) {
  const double e = u[ThetaCommand] - u[Theta];
  motor_ = std::abs(e) > p_.thetaEps ? sign(e) : 0;
  if (p_.T_L > 0) x[0] = p_.K_M * motor_;
  slip_ = u[ThetaRate] != 0 ? sign(u[ThetaRate]) : stickOrSlip(x, u);
}

void OnOffArrayDrive::derivatives(double /*t*/, const double* x, const double* /*u*/,
                                  double* xdot) const {
  if (p_.T_L > 0) xdot[0] = (p_.K_M * motor_ - x[0]) / p_.T_L;
}

void OnOffArrayDrive::outputs(double /*t*/, const double* x, const double* u, double* y) const {
  const double motor = motorTorque(x);
  // Figure 8's friction: -K_F sign(theta_dot) slipping, whatever holds when stuck.
  const double friction = slip_ != 0 ? -p_.K_F * slip_ : frictionToHold(x, u);
  y[ArrayTorque] = motor + friction;
  y[MotorTorque] = motor;
  y[FrictionTorque] = friction;
  y[Locked] = slip_ == 0 ? 1 : 0;
}

void OnOffArrayDrive::switching(double /*t*/, const double* x, const double* u, double* g) const {
  const double e = u[ThetaCommand] - u[Theta];
  g[0] = motor_ == 0 ? std::abs(e) - p_.thetaEps : motor_ * e;
  g[1] = slip_ == 0 ? p_.K_F - std::abs(frictionToHold(x, u)) : slip_ * u[ThetaRate];
}

void OnOffArrayDrive::onEvent(double /*t*/, double* x, const double* u,
                              const std::vector<int>& crossed) {
  if (motor_ == 0 && crossed[0] > 0)
    motor_ = sign(u[ThetaCommand] - u[Theta]);
  else if (motor_ != 0 && crossed[0] < 0)
    motor_ = 0; // the null
  if (slip_ == 0) {
    // Breakaway located (|T_h - T_m| at K_F, to round-off), or, without a lag, a motor torque
    // that stepped past what friction holds.
    const double hold = frictionToHold(x, u);
    slip_ = crossed[1] < 0 ? -sign(hold) : stickOrSlip(x, u);
  } else if (crossed[1] < 0) {
    slip_ = stickOrSlip(x, u); // the rate crossed 0: stop, or reverse
  }
}

} // namespace flexdyn::control
