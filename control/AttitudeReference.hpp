#pragma once
// Station attitude references: the attitude the station's control system is told to hold,
// with its angular velocity and acceleration (the feed-forward terms), at time t.
//
// Conventions. I: the inertial axes of the orbit and the Sun (control::BrouwerLyddane,
// control::sunPosition). B: the reference (body) axes. C_BI maps I components to B
// components (v_B = C_BI v_I); its rows are B's axes in I components. The quaternion is the
// rotation that turns I's axes into B's (q.toRotationMatrix() = C_BI^T). Angular velocity
// and acceleration are of B relative to I, in B components: dC_BI/dt = -[omega x] C_BI.
//
// LVLH (local vertical, local horizontal), from the orbit's r and v:
//   z = -r / |r|            nadir
//   y = -h / |h|, h = r x v  minus the orbit normal
//   x = y x z                along the velocity for a circular orbit
// Its angular velocity is omega = (0, -|h|/r^2, -r (a . h_hat)/|h|): the orbit rate about -y
// and, about z, the rate at which an out-of-plane acceleration a turns the orbit plane.

#include "control/BrouwerLyddane.hpp"

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

namespace flexdyn::control {

/// Bad attitude input: a zero or non-finite quaternion, a matrix that is not a rotation, or
/// an LVLH state without a defined orbit plane (r = 0 or r parallel to v).
class AttitudeReferenceError : public std::invalid_argument {
public:
  explicit AttitudeReferenceError(const std::string& what) : std::invalid_argument(what) {}
};

/// Orientation and rotation of axes B relative to the inertial axes I (conventions above).
struct AttitudeState {
  Eigen::Matrix3d inertialToBody = Eigen::Matrix3d::Identity();    ///< C_BI
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity(); ///< I onto B, = C_BI^T
  Eigen::Vector3d angularVelocity = Eigen::Vector3d::Zero();       ///< rad/s, B components
  Eigen::Vector3d angularAcceleration = Eigen::Vector3d::Zero();   ///< rad/s^2, B components
};

/// A reference attitude as a function of time (s, the orbit's time since its epoch).
class AttitudeReference {
public:
  virtual ~AttitudeReference() = default;
  virtual AttitudeState at(double t) const = 0;
};

/// Inertial hold: fixed axes, zero rates.
class InertialHold : public AttitudeReference {
public:
  /// The rotation from I onto the held axes; normalised. Throws AttitudeReferenceError for a
  /// zero or non-finite quaternion.
  explicit InertialHold(const Eigen::Quaterniond& orientation);
  /// The held axes as C_BI; throws AttitudeReferenceError unless it is a proper rotation
  /// (orthonormal to 1e-9, determinant +1).
  explicit InertialHold(const Eigen::Matrix3d& inertialToBody);

  AttitudeState at(double t) const override;

private:
  AttitudeState state_;
};

/// LVLH axes of the motion (r, v, a = dv/dt, jerk = da/dt) at one instant, with the angular
/// velocity and acceleration these imply (they hold for any motion, not only a Keplerian one).
/// Throws AttitudeReferenceError if r = 0 or r x v = 0.
AttitudeState lvlhAttitude(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                           const Eigen::Vector3d& a, const Eigen::Vector3d& jerk);

/// LVLH hold along a Brouwer-Lyddane orbit: r and v from the propagator, a and its rate from
/// the zonal field of the same gravity model.
class LvlhHold : public AttitudeReference {
public:
  explicit LvlhHold(BrouwerLyddane orbit);

  AttitudeState at(double t) const override;

private:
  BrouwerLyddane orbit_;
};

} // namespace flexdyn::control
