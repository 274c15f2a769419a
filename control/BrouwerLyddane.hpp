#pragma once
// Analytical orbit of a satellite of an oblate Earth (zonal harmonics J2..J5): Brouwer's
// theory (Astron. J. 64, 378, 1959) in Lyddane's nonsingular form (Astron. J. 68, 555, 1963),
// the method the report (NASA CR-112118, ref. 10) used for the station's orbit.
//
// Units are SI throughout: metres, seconds, radians.
//
// Frame. The elements are referred to the Earth's equator (the axis of the zonal field) and
// to an equinox; position and velocity come out in the Cartesian axes of that equator and
// equinox: x towards the equinox, z along the Earth's polar axis. flexdyn uses the equator
// and equinox of date of the epoch (the axes of control::sunPosition), held fixed over a run
// (precession, 0.014 deg/yr, is neglected).
//
// Mean elements. Input elements are Brouwer's mean ("double-primed") elements at the epoch
// t = 0: the secular part of the motion, without the short-period (mean anomaly) and
// long-period (perigee) terms. The theory is first order in J2 in its periodic terms and
// second order in its secular rates; see docs/theory.md "Orbit, sun and guidance" for the
// terms, the limits of validity and the error bound.

#include "control/detail/BrouwerTerms.hpp"

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

namespace flexdyn::control {

/// Gravity field constants. Defaults: EGM96 (Lemoine et al., NASA/TP-1998-206861), the
/// unnormalised zonal coefficients J_n = -C_n0 with its own reference radius.
struct EarthZonalModel {
  double mu = 3.986004418e14; ///< gravitational parameter GM, m^3/s^2
  double radius = 6378136.3;  ///< reference (equatorial) radius R_e, m
  double j2 = 1.08262668355e-3;
  double j3 = -2.53265648533e-6;
  double j4 = -1.61962159137e-6;
  double j5 = -2.27296082869e-7;
};

/// Keplerian elements, SI: a (m), e, i, raan, argument of perigee, mean anomaly (rad).
struct OrbitalElements {
  double semiMajorAxis = 0;
  double eccentricity = 0;
  double inclination = 0;
  double raan = 0; ///< right ascension of the ascending node
  double argumentOfPerigee = 0;
  double meanAnomaly = 0;
};

/// Position (m) and velocity (m/s) in the frame of the elements.
struct OrbitState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

/// Secular rates of the mean elements (rad/s): Brouwer's, to second order in J2 and first in J4.
struct SecularRates {
  double meanAnomaly = 0; ///< dl''/dt, the mean motion including the J2 and J4 secular terms
  double argumentOfPerigee = 0;
  double raan = 0;
};

/// Bad orbit input: non-finite values, e outside [0, 1), perigee at or below the surface,
/// an inclination outside the nonsingular range, or a gravity model without J2 > 0.
class OrbitError : public std::invalid_argument {
public:
  explicit OrbitError(const std::string& what) : std::invalid_argument(what) {}
};

/// Mean elements too close to the critical inclination (63.43 deg or 116.57 deg, where
/// 1 - 5 cos^2 i = 0): Brouwer's long-period terms carry 1/(1 - 5 cos^2 i) and its square and
/// the theory does not hold there (the perigee librates instead of circulating).
class CriticalInclinationError : public OrbitError {
public:
  explicit CriticalInclinationError(const std::string& what) : OrbitError(what) {}
};

/// Brouwer-Lyddane propagator from mean elements at t = 0.
class BrouwerLyddane {
public:
  /// Largest part of a long-period correction (in eccentricity or radians) that the
  /// 1/(1 - 5 cos^2 i) factors may contribute before the elements are refused as critical.
  static constexpr double kCriticalTermLimit = 1e-3;

  /// Throws OrbitError for bad elements or gravity constants (message names the value) and
  /// CriticalInclinationError near the critical inclination.
  explicit BrouwerLyddane(const OrbitalElements& meanAtEpoch, const EarthZonalModel& earth = {});

  const OrbitalElements& meanElementsAtEpoch() const { return mean_; }
  const EarthZonalModel& earth() const { return earth_; }
  const SecularRates& secularRates() const { return rates_; }

  /// Mean elements at t (s since the epoch): the epoch's advanced by the secular rates.
  OrbitalElements meanElements(double t) const;
  /// Osculating elements at t: mean + long-period + short-period terms (angles in [0, 2 pi)).
  OrbitalElements osculatingElements(double t) const;
  /// Position and velocity at t: the two-body state of the osculating elements.
  OrbitState state(double t) const;

private:
  OrbitalElements mean_;
  EarthZonalModel earth_;
  SecularRates rates_;
  detail::LongPeriodCoefficients longPeriod_{}; // functions of the mean a, e, i only
};

} // namespace flexdyn::control
