#pragma once
// Sun-tracking guidance of a two-axis solar-array drive (the report's orbit-adjust and
// seasonal-adjust axes) and the Earth's shadow.
//
// Hinge. Two rotation axes u1, u2 and the array normal n0 (the side of the cells), all in
// station axes with both angles zero. u1 is fixed in the station; u2 is carried by the first
// rotation. After angles theta1 about u1 and theta2 about u2 the normal is
//   n(theta1, theta2) = R(u1, theta1) R(u2, theta2) n0                     (station axes)
// with R(u, theta) the right-handed rotation. Which of the report's axes is first is the
// user's order (a station-mounted orbit-adjust joint carrying a seasonal-adjust one: u1 =
// orbit-adjust).
//
// Solution of n = s (s: unit Sun direction in station axes). A rotation about u1 keeps the
// component along u1, so theta2 alone must give u1 . R(u2, theta2) n0 = u1 . s:
//   A + B cos theta2 + C sin theta2 = u1 . s,   A = (u1 . u2)(u2 . n0), B = u1 . n0 - A,
//   C = u1 . (u2 x n0),  i.e. theta2 = phi +- acos c,  phi = atan2(C, B), c = (u1 . s - A)/rho,
//   rho = hypot(B, C);
// theta1 then turns w = R(u2, theta2) n0 about u1 onto s (the angle between their parts
// normal to u1). The two roots of theta2 (with theta1 differing by about pi) both point the
// array; the command takes the one nearer the previous angles, and keeps theta1 continuous
// (no wrap to +-pi), so an orbit-adjust joint turning once per orbit is commanded smoothly.
//
// Special geometry (TrackingCommand::status):
//   OutOfReach  |c| > 1: no angles point n0 at the Sun (the Sun is outside the cone the
//               hinge can sweep). The command is the nearest attainable normal (c clamped to
//               +-1, theta1 aligned), pointingError is the angle left; theta2's rate is 0
//               (held at the limit) and theta1's rate follows the Sun's azimuth about u1.
//   GimbalLock  the Sun within kGimbalLockAngle of +-u1: theta1 does not change n (any
//               theta1 points it), so theta1 keeps the previous value and both rates are 0.
//               Near lock the rates are finite but grow as 1/sin(angle between s and u1):
//               the physical cost of passing near the first axis.
//   Tracking    otherwise; the rates solve [u1 x s, u2' x s] (theta1', theta2')^T = ds/dt,
//               u2' = R(u1, theta1) u2, in least squares (exact: ds/dt is normal to s).
// Degenerate hinges are refused when built: u1 parallel to u2, or n0 parallel to u2 (the
// second rotation would not move the normal), or zero vectors.
//
// Shadow. A spherical Earth of radius R_e and the Sun's disc: conical umbra and penumbra,
// by the apparent radii theta_e = asin(R_e / |r|), theta_s = asin(R_sun / |r_sun - r|) and
// their separation theta seen from the station. Sunlit if theta >= theta_e + theta_s, umbra if
// theta <= theta_e - theta_s, penumbra between, with the visible fraction of the solar disc
// from the overlap of two flat discs (an error below 1e-3 of the disc for a low orbit).

#include "control/AttitudeReference.hpp"

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

namespace flexdyn::control {

/// Bad tracking or shadow input: a degenerate hinge, zero or non-finite vectors, a station
/// inside the Earth.
class SunTrackingError : public std::invalid_argument {
public:
  explicit SunTrackingError(const std::string& what) : std::invalid_argument(what) {}
};

/// The hinge, in station axes with both angles zero.
struct HingeAxes {
  Eigen::Vector3d first = Eigen::Vector3d::UnitY();       ///< u1, fixed in the station
  Eigen::Vector3d second = Eigen::Vector3d::UnitX();      ///< u2, turned by the first rotation
  Eigen::Vector3d arrayNormal = Eigen::Vector3d::UnitZ(); ///< n0, the cell side's normal
};

enum class TrackingStatus { Tracking, GimbalLock, OutOfReach };

/// Commanded angles and rates about (u1, u2).
struct TrackingCommand {
  Eigen::Vector2d angles = Eigen::Vector2d::Zero(); ///< theta1, theta2, rad
  Eigen::Vector2d rates = Eigen::Vector2d::Zero();  ///< rad/s
  double pointingError = 0; ///< angle between the commanded normal and the Sun, rad
  TrackingStatus status = TrackingStatus::Tracking;
};

class SunTracker {
public:
  /// Sun closer than this to +-u1 (rad) is gimbal lock.
  static constexpr double kGimbalLockAngle = 1e-6;

  /// Normalises the vectors; throws SunTrackingError for a degenerate hinge (see above).
  explicit SunTracker(const HingeAxes& axes);

  const HingeAxes& axes() const { return axes_; }

  /// Command for the Sun direction s (station axes; normalised here) and the rate of that
  /// unit vector (station axes, 1/s), nearest to `previous` angles.
  TrackingCommand command(const Eigen::Vector3d& sunInStation,
                          const Eigen::Vector3d& sunRateInStation,
                          const Eigen::Vector2d& previous = Eigen::Vector2d::Zero()) const;

  /// The same from the station's attitude and the Sun's inertial direction and rate
  /// (control::sunPosition): s_B = C_BI s_I, ds_B/dt = C_BI ds_I/dt - omega x s_B.
  TrackingCommand command(const AttitudeState& station, const Eigen::Vector3d& sunInertial,
                          const Eigen::Vector3d& sunRateInertial,
                          const Eigen::Vector2d& previous = Eigen::Vector2d::Zero()) const;

  /// The array normal n(theta1, theta2), station axes.
  Eigen::Vector3d arrayNormal(const Eigen::Vector2d& angles) const;

private:
  HingeAxes axes_;
  double A_ = 0, B_ = 0, C_ = 0; // u1 . R(u2, theta2) n0 = A + B cos theta2 + C sin theta2
};

enum class ShadowState { Sunlit, Penumbra, Umbra };

struct Illumination {
  ShadowState state = ShadowState::Sunlit;
  double sunlitFraction = 1; ///< visible fraction of the solar disc, 0..1
};

/// The Earth's shadow at the station (positions geocentric, inertial, m; earthRadius m).
/// Throws SunTrackingError for non-finite positions or a station at or below the surface.
Illumination earthShadow(const Eigen::Vector3d& station, const Eigen::Vector3d& sun,
                         double earthRadius);

} // namespace flexdyn::control
