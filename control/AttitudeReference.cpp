#include "control/AttitudeReference.hpp"

#include "control/detail/ZonalGravity.hpp"

#include <cmath>
#include <utility>

namespace flexdyn::control {

InertialHold::InertialHold(const Eigen::Quaterniond& orientation) {
  const double n = orientation.norm();
  if (!std::isfinite(n) || n == 0)
    throw AttitudeReferenceError("inertial hold: the quaternion is zero or not finite");
  state_.orientation = orientation.normalized();
  state_.inertialToBody = state_.orientation.toRotationMatrix().transpose();
}

InertialHold::InertialHold(const Eigen::Matrix3d& C) {
  if (!C.allFinite() || (C * C.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      C.determinant() < 0)
    throw AttitudeReferenceError(
        "inertial hold: the matrix is not a rotation (orthonormal, determinant +1)");
  state_.inertialToBody = C;
  state_.orientation = Eigen::Quaterniond(Eigen::Matrix3d(C.transpose()));
}

AttitudeState InertialHold::at(double) const {
  return state_;
}

AttitudeState lvlhAttitude(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                           const Eigen::Vector3d& a, const Eigen::Vector3d& jerk) {
  const Eigen::Vector3d hv = r.cross(v);
  const double rn = r.norm(), h = hv.norm();
  if (!(rn > 0) || !(h > 1e-12 * rn * v.norm()) || !std::isfinite(h))
    throw AttitudeReferenceError("LVLH: no orbit plane (r = 0 or r parallel to v)");
  // Radial, along-track and normal unit vectors R, S, W (W = h/|h|, S = W x R).
  const Eigen::Vector3d R = r / rn, W = hv / h, S = W.cross(R);
  AttitudeState s;
  s.inertialToBody.row(0) = S.transpose();
  s.inertialToBody.row(1) = -W.transpose();
  s.inertialToBody.row(2) = -R.transpose();
  s.orientation = Eigen::Quaterniond(Eigen::Matrix3d(s.inertialToBody.transpose()));
  // omega = omega_R R + omega_W W with omega_W = h/r^2 (dR/dt = omega_W S) and
  // omega_R = r a_W / h (dW/dt = -(r a_W / h) S, from dh/dt = r x a).
  const double aS = a.dot(S), aW = a.dot(W), rDot = v.dot(R);
  const double omegaW = h / (rn * rn), omegaR = rn * aW / h;
  // Their rates: dh/dt = r a_S, d(a_W)/dt = jerk_W + a . dW/dt = jerk_W - omega_R a_S.
  const double hDot = rn * aS;
  const double omegaWDot = hDot / (rn * rn) - 2 * h * rDot / (rn * rn * rn);
  const double aWDot = jerk.dot(W) - omegaR * aS;
  const double omegaRDot = (rDot * aW + rn * aWDot) / h - rn * aW * hDot / (h * h);
  // In LVLH components (x = S, y = -W, z = -R); dR/dt and dW/dt add no terms to d omega/dt
  // (omega_R omega_W S - omega_W omega_R S = 0).
  s.angularVelocity = Eigen::Vector3d(0, -omegaW, -omegaR);
  s.angularAcceleration = Eigen::Vector3d(0, -omegaWDot, -omegaRDot);
  return s;
}

LvlhHold::LvlhHold(BrouwerLyddane orbit) : orbit_(std::move(orbit)) {}

AttitudeState LvlhHold::at(double t) const {
  const OrbitState x = orbit_.state(t);
  return lvlhAttitude(x.position, x.velocity, detail::zonalAcceleration(x.position, orbit_.earth()),
                      detail::zonalJerk(x.position, x.velocity, orbit_.earth()));
}

} // namespace flexdyn::control
