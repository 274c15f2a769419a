#pragma once
// Low-precision geocentric position of the Sun: the Astronomical Almanac's formulas
// ("Low precision formulas for the Sun", section C), precision 0.01 deg in direction between
// 1950 and 2050 (measured against VSOP87 in tests/control/SunEphemerisTest.cpp).
//
// Time: a Julian date. The formulas are in Terrestrial Time; UTC may be passed for TT: the
// difference (TT - UTC = 32.184 s + leap seconds, about 69 s in 2020) moves the Sun by
// 0.0008 deg, a tenth of the formulas' precision.
//
// Frame: geocentric, equator and equinox of date (x towards the equinox, z towards the
// celestial pole). The Almanac's coordinates are apparent ones (aberration in the mean
// longitude, nutation in neither longitude nor obliquity: the true and mean equators of date
// differ by nutation, at most 0.005 deg, below the precision). This is the frame of
// control::BrouwerLyddane when its elements are referred to the equator and equinox of date
// of the epoch.

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

namespace flexdyn::control {

/// Bad time input: a non-finite Julian date or one outside the formulas' range.
class SunEphemerisError : public std::invalid_argument {
public:
  explicit SunEphemerisError(const std::string& what) : std::invalid_argument(what) {}
};

/// Geocentric Sun at a date.
struct SunPosition {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();    ///< unit vector, Earth to Sun
  Eigen::Vector3d directionRate = Eigen::Vector3d::Zero(); ///< d(direction)/dt, 1/s
  double distance = 0;                                     ///< m
  double eclipticLongitude = 0;                            ///< lambda, rad, in [0, 2 pi)
  double obliquity = 0;                                    ///< epsilon, rad
  double rightAscension = 0;                               ///< alpha, rad, in [0, 2 pi)
  double declination = 0;                                  ///< delta, rad
};

/// The astronomical unit, m (IAU 2012 resolution B2).
inline constexpr double kAstronomicalUnit = 1.495978707e11;
/// The Sun's nominal radius, m (IAU 2015 resolution B3).
inline constexpr double kSunRadius = 6.957e8;

/// The Sun at Julian date `julianDate` (TT, or UTC, see above). Throws SunEphemerisError
/// for a non-finite date or one outside the years 1900-2100 (JD 2415020.5-2488069.5).
SunPosition sunPosition(double julianDate);

/// Julian date of a Gregorian calendar date and time of day (Meeus, Astronomical Algorithms,
/// 2nd ed., eq. 7.1). Throws SunEphemerisError for a month outside 1-12, a day outside 1-31
/// or a non-finite hour.
double julianDate(int year, int month, int day, double hours = 0);

} // namespace flexdyn::control
