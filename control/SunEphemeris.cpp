#include "control/SunEphemeris.hpp"

#include "control/detail/TwoBody.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace flexdyn::control {

namespace {
constexpr double kRad = std::numbers::pi / 180;
constexpr double kJ2000 = 2451545.0;
constexpr double kFirst = 2415020.5; // 1900 Jan 1.0
constexpr double kLast = 2488069.5;  // 2100 Jan 1.0
} // namespace

SunPosition sunPosition(double jd) {
  if (!std::isfinite(jd) || jd < kFirst || jd > kLast) {
    std::ostringstream s;
    s.precision(12);
    s << "Julian date " << jd << " is outside the Sun formulas' range 1900-2100 (" << kFirst
      << " to " << kLast << ")";
    throw SunEphemerisError(s.str());
  }
  const double n = jd - kJ2000; // days from J2000.0
  // Almanac: mean longitude (corrected for aberration) L, mean anomaly g, ecliptic longitude
  // lambda = L + 1.915 sin g + 0.020 sin 2g (deg), latitude 0, obliquity epsilon, distance R.
  const double L = (280.460 + 0.9856474 * n) * kRad;
  const double g = (357.528 + 0.9856003 * n) * kRad;
  const double lambda = L + (1.915 * std::sin(g) + 0.020 * std::sin(2 * g)) * kRad;
  const double eps = (23.439 - 0.0000004 * n) * kRad;
  const double R = 1.00014 - 0.01671 * std::cos(g) - 0.00014 * std::cos(2 * g); // au
  // d lambda / dt: the mean longitude's rate plus the equation of the centre's, in deg/day
  // (dg/dt in rad/day inside the derivative of the sines), to rad/s.
  const double lambdaDot =
      (0.9856474 + (1.915 * std::cos(g) + 0.040 * std::cos(2 * g)) * 0.9856003 * kRad) * kRad /
      86400;

  SunPosition s;
  const double cl = std::cos(lambda), sl = std::sin(lambda);
  const double ce = std::cos(eps), se = std::sin(eps);
  s.direction = Eigen::Vector3d(cl, ce * sl, se * sl);
  s.directionRate = lambdaDot * Eigen::Vector3d(-sl, ce * cl, se * cl);
  s.distance = R * kAstronomicalUnit;
  s.eclipticLongitude = detail::wrapTo2Pi(lambda);
  s.obliquity = eps;
  s.rightAscension = detail::wrapTo2Pi(std::atan2(ce * sl, cl));
  s.declination = std::asin(se * sl);
  return s;
}

double julianDate(int year, int month, int day, double hours) {
  if (month < 1 || month > 12 || day < 1 || day > 31 || !std::isfinite(hours))
    throw SunEphemerisError("calendar date " + std::to_string(year) + "-" + std::to_string(month) +
                            "-" + std::to_string(day) + " is not a valid date and time");
  // Meeus eq. 7.1 with the Gregorian correction B = 2 - A + A/4.
  if (month <= 2) {
    year -= 1;
    month += 12;
  }
  const int A = year / 100;
  const int B = 2 - A + A / 4;
  return std::floor(365.25 * (year + 4716)) + std::floor(30.6001 * (month + 1)) + day + B - 1524.5 +
         hours / 24;
}

} // namespace flexdyn::control
