#include "control/SunTracking.hpp"

#include "control/SunEphemeris.hpp"
#include "control/detail/TwoBody.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace flexdyn::control {

namespace {

constexpr double kParallel = 1e-9; // |a x b| below this: parallel unit vectors

Eigen::Vector3d unit(const Eigen::Vector3d& v, const char* what) {
  const double n = v.norm();
  if (!std::isfinite(n) || n == 0)
    throw SunTrackingError(std::string(what) + " is zero or not finite");
  return v / n;
}

Eigen::Vector3d rotate(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& x) {
  return Eigen::AngleAxisd(angle, axis) * x;
}

// Angle between two vectors, accurate near 0 and pi.
double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// `x` shifted by whole turns to lie within pi of `near`.
double nearest(double x, double near) {
  return near + detail::wrapToPi(x - near);
}

} // namespace

SunTracker::SunTracker(const HingeAxes& axes) {
  axes_.first = unit(axes.first, "sun tracker: the first hinge axis");
  axes_.second = unit(axes.second, "sun tracker: the second hinge axis");
  axes_.arrayNormal = unit(axes.arrayNormal, "sun tracker: the array normal");
  if (axes_.first.cross(axes_.second).norm() < kParallel)
    throw SunTrackingError("sun tracker: the two hinge axes are parallel (one rotation only)");
  if (axes_.second.cross(axes_.arrayNormal).norm() < kParallel)
    throw SunTrackingError(
        "sun tracker: the array normal lies along the second hinge axis (its rotation would "
        "not move the normal)");
  const Eigen::Vector3d& u1 = axes_.first;
  const Eigen::Vector3d& u2 = axes_.second;
  const Eigen::Vector3d& n0 = axes_.arrayNormal;
  // Rodrigues: R(u2, t) n0 = n0 cos t + (u2 x n0) sin t + u2 (u2 . n0)(1 - cos t).
  A_ = u1.dot(u2) * u2.dot(n0);
  B_ = u1.dot(n0) - A_;
  C_ = u1.dot(u2.cross(n0));
}

Eigen::Vector3d SunTracker::arrayNormal(const Eigen::Vector2d& angles) const {
  return rotate(axes_.first, angles[0], rotate(axes_.second, angles[1], axes_.arrayNormal));
}

TrackingCommand SunTracker::command(const Eigen::Vector3d& sunInStation,
                                    const Eigen::Vector3d& sunRateInStation,
                                    const Eigen::Vector2d& previous) const {
  const Eigen::Vector3d s = unit(sunInStation, "sun tracker: the Sun direction");
  if (!sunRateInStation.allFinite() || !previous.allFinite())
    throw SunTrackingError("sun tracker: the Sun's rate or the previous angles are not finite");
  const Eigen::Vector3d sDot = sunRateInStation - s * s.dot(sunRateInStation);
  const Eigen::Vector3d& u1 = axes_.first;
  const Eigen::Vector3d& u2 = axes_.second;
  TrackingCommand cmd;

  // Second angle: A + B cos t + C sin t = u1 . s.
  const double rho = std::hypot(B_, C_), phi = std::atan2(C_, B_);
  const double c = (u1.dot(s) - A_) / rho;
  const bool reachable = std::abs(c) <= 1;
  const double half = std::acos(std::clamp(c, -1.0, 1.0));
  const double r1 = nearest(phi + half, previous[1]), r2 = nearest(phi - half, previous[1]);
  cmd.angles[1] = std::abs(r1 - previous[1]) <= std::abs(r2 - previous[1]) ? r1 : r2;

  // First angle: turn w about u1 onto s (their parts normal to u1).
  const Eigen::Vector3d w = rotate(u2, cmd.angles[1], axes_.arrayNormal);
  const Eigen::Vector3d sN = s - u1 * u1.dot(s), wN = w - u1 * u1.dot(w);
  const bool lock = sN.norm() < std::sin(kGimbalLockAngle);
  if (lock || wN.norm() < std::sin(kGimbalLockAngle))
    cmd.angles[0] = previous[0];
  else
    cmd.angles[0] = nearest(std::atan2(u1.dot(wN.cross(sN)), wN.dot(sN)), previous[0]);
  cmd.pointingError = angleBetween(arrayNormal(cmd.angles), s);

  if (!reachable) {
    cmd.status = TrackingStatus::OutOfReach;
    // theta2 held at the limit; theta1 follows the azimuth of s about u1.
    const Eigen::Vector3d sDotN = sDot - u1 * u1.dot(sDot);
    if (!lock) cmd.rates[0] = u1.dot(sN.cross(sDotN)) / sN.squaredNorm();
  } else if (lock) {
    cmd.status = TrackingStatus::GimbalLock;
  } else {
    // d n / d theta1 = u1 x n, d n / d theta2 = u2' x n with n = s.
    Eigen::Matrix<double, 3, 2> J;
    J.col(0) = u1.cross(s);
    J.col(1) = rotate(u1, cmd.angles[0], u2).cross(s);
    cmd.rates = (J.transpose() * J).ldlt().solve(J.transpose() * sDot);
  }
  return cmd;
}

TrackingCommand SunTracker::command(const AttitudeState& station,
                                    const Eigen::Vector3d& sunInertial,
                                    const Eigen::Vector3d& sunRateInertial,
                                    const Eigen::Vector2d& previous) const {
  const Eigen::Vector3d sI = unit(sunInertial, "sun tracker: the Sun direction");
  const Eigen::Vector3d sB = station.inertialToBody * sI;
  const Eigen::Vector3d sIDot = sunRateInertial - sI * sI.dot(sunRateInertial);
  const Eigen::Vector3d sBDot = station.inertialToBody * sIDot - station.angularVelocity.cross(sB);
  return command(sB, sBDot, previous);
}

Illumination earthShadow(const Eigen::Vector3d& station, const Eigen::Vector3d& sun,
                         double earthRadius) {
  if (!station.allFinite() || !sun.allFinite() || !std::isfinite(earthRadius) || !(earthRadius > 0))
    throw SunTrackingError("Earth shadow: non-finite positions or a radius that is not > 0");
  const double r = station.norm();
  if (!(r > earthRadius))
    throw SunTrackingError("Earth shadow: the station is not above the Earth's surface");
  const Eigen::Vector3d toSun = sun - station;
  const double d = toSun.norm();
  if (!(d > kSunRadius)) throw SunTrackingError("Earth shadow: the station is inside the Sun");
  const double te = std::asin(earthRadius / r); // apparent radius of the Earth
  const double ts = std::asin(kSunRadius / d);  // of the Sun
  const double theta = angleBetween(-station, toSun);
  Illumination out;
  if (theta >= te + ts) return out;
  if (theta <= te - ts) {
    out.state = ShadowState::Umbra;
    out.sunlitFraction = 0;
    return out;
  }
  out.state = ShadowState::Penumbra;
  if (theta <= ts - te) { // the Earth's disc wholly on the Sun's (annular): far from the Earth
    out.sunlitFraction = 1 - (te * te) / (ts * ts);
    return out;
  }
  // Overlap of discs of radii ts, te at distance theta (lens area).
  const double x = std::clamp((theta * theta + ts * ts - te * te) / (2 * theta * ts), -1.0, 1.0);
  const double y = std::clamp((theta * theta + te * te - ts * ts) / (2 * theta * te), -1.0, 1.0);
  const double k = (-theta + ts + te) * (theta + ts - te) * (theta - ts + te) * (theta + ts + te);
  const double lens =
      ts * ts * std::acos(x) + te * te * std::acos(y) - 0.5 * std::sqrt(std::max(0.0, k));
  out.sunlitFraction = std::clamp(1 - lens / (std::numbers::pi * ts * ts), 0.0, 1.0);
  return out;
}

} // namespace flexdyn::control
