#include "control/BrouwerLyddane.hpp"

#include "control/detail/TwoBody.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace flexdyn::control {

namespace {

constexpr double kDeg = 180 / std::numbers::pi;
// Lyddane's node variables sin(i/2) cos h, sin(i/2) sin h are singular at i = 180 deg.
constexpr double kMaxInclination = std::numbers::pi - 1 / kDeg;

std::string number(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

void checkFinite(double x, const char* name) {
  if (!std::isfinite(x)) throw OrbitError(std::string(name) + " is not finite (" + number(x) + ")");
}

detail::ZonalRatios zonalRatios(const OrbitalElements& m, const EarthZonalModel& earth) {
  const double q = earth.radius / m.semiMajorAxis;
  const double eta2 = 1 - m.eccentricity * m.eccentricity;
  detail::ZonalRatios z{};
  z.gamma2 = earth.j2 * q * q / 2;
  z.gamma2Prime = z.gamma2 / (eta2 * eta2);
  const double g3p = -earth.j3 * q * q * q / (eta2 * eta2 * eta2);
  const double g4p = -3 * earth.j4 * std::pow(q, 4) / (8 * std::pow(eta2, 4));
  const double g5p = -earth.j5 * std::pow(q, 5) / std::pow(eta2, 5);
  z.G3 = g3p / z.gamma2Prime;
  z.G4 = g4p / z.gamma2Prime;
  z.G5 = g5p / z.gamma2Prime;
  return z;
}

// Brouwer's secular rates (his eq. for l'', g'', h'' to O(gamma_2'^2) and O(gamma_4')).
SecularRates secularRatesOf(const OrbitalElements& m, const EarthZonalModel& earth,
                            const detail::ZonalRatios& z) {
  const double a = m.semiMajorAxis, e2 = m.eccentricity * m.eccentricity;
  const double n0 = std::sqrt(earth.mu / (a * a * a));
  const double eta = std::sqrt(1 - e2), eta2 = eta * eta;
  const double th = std::cos(m.inclination), th2 = th * th, th4 = th2 * th2;
  const double g2 = z.gamma2Prime, g4 = z.G4 * z.gamma2Prime;
  SecularRates r;
  r.meanAnomaly = n0 * (1 + 1.5 * g2 * eta * (3 * th2 - 1) +
                        3.0 / 32 * g2 * g2 * eta *
                            (-15 + 16 * eta + 25 * eta2 + (30 - 96 * eta - 90 * eta2) * th2 +
                             (105 + 144 * eta + 25 * eta2) * th4) +
                        15.0 / 16 * g4 * eta * e2 * (3 - 30 * th2 + 35 * th4));
  r.argumentOfPerigee =
      n0 * (-1.5 * g2 * (1 - 5 * th2) +
            3.0 / 32 * g2 * g2 *
                (-35 + 24 * eta + 25 * eta2 + (90 - 192 * eta - 126 * eta2) * th2 +
                 (385 + 360 * eta + 45 * eta2) * th4) +
            5.0 / 16 * g4 * (21 - 9 * eta2 + (-270 + 126 * eta2) * th2 + (385 - 189 * eta2) * th4));
  r.raan = n0 * (-3 * g2 * th +
                 3.0 / 8 * g2 * g2 *
                     ((-5 + 12 * eta + 9 * eta2) * th + (-35 - 36 * eta - 5 * eta2) * th2 * th) +
                 5.0 / 4 * g4 * (5 - 3 * eta2) * th * (3 - 7 * th2));
  return r;
}

// Largest part of any long-period coefficient that the factors T = 1/(1 - 5 cos^2 i)
// contribute (in the families e, e l, sin i h, l + g + h).
double criticalAmplification(const detail::LongPeriodCoefficients& with,
                             const detail::LongPeriodCoefficients& without) {
  const double a[] = {with.e2, with.e1, with.e3, with.l2, with.l1, with.l3,
                      with.h2, with.h1, with.h3, with.z2, with.z1, with.z3};
  const double b[] = {without.e2, without.e1, without.e3, without.l2, without.l1, without.l3,
                      without.h2, without.h1, without.h3, without.z2, without.z1, without.z3};
  double worst = 0;
  for (int k = 0; k < 12; ++k) {
    const double d = std::abs(a[k] - b[k]);
    if (!(d <= worst)) worst = d; // NaN propagates: exactly critical
  }
  return worst;
}

// Adds periodic corrections to base elements in Lyddane's variables (l + g + h,
// e cos l, e sin l, sin(i/2) cos h, sin(i/2) sin h), so that neither e -> 0 nor i -> 0 divides.
OrbitalElements applyCorrections(const OrbitalElements& b, const detail::PeriodicCorrections& d) {
  OrbitalElements o;
  o.semiMajorAxis = b.semiMajorAxis + d.da;
  const double E = b.eccentricity + d.de;
  const double cl = std::cos(b.meanAnomaly), sl = std::sin(b.meanAnomaly);
  const double x = E * cl - d.eDl * sl, y = E * sl + d.eDl * cl;
  o.eccentricity = std::hypot(x, y);
  o.meanAnomaly = std::atan2(y, x);
  const double sh = std::sin(b.inclination / 2), ch = std::cos(b.inclination / 2);
  const double p = sh + ch * d.di / 2, q = d.sinIDh / (2 * ch); // q = sin(i/2) delta h
  const double ch0 = std::cos(b.raan), sh0 = std::sin(b.raan);
  const double u = p * ch0 - q * sh0, v = p * sh0 + q * ch0;
  o.inclination = 2 * std::asin(std::min(1.0, std::hypot(u, v)));
  o.raan = std::atan2(v, u);
  const double z = b.meanAnomaly + b.argumentOfPerigee + b.raan + d.dz;
  o.argumentOfPerigee = z - o.meanAnomaly - o.raan;
  o.meanAnomaly = detail::wrapTo2Pi(o.meanAnomaly);
  o.raan = detail::wrapTo2Pi(o.raan);
  o.argumentOfPerigee = detail::wrapTo2Pi(o.argumentOfPerigee);
  return o;
}

} // namespace

BrouwerLyddane::BrouwerLyddane(const OrbitalElements& m, const EarthZonalModel& earth)
    : mean_(m), earth_(earth) {
  checkFinite(earth.mu, "gravitational parameter mu");
  checkFinite(earth.radius, "Earth radius");
  checkFinite(earth.j2, "J2");
  checkFinite(earth.j3, "J3");
  checkFinite(earth.j4, "J4");
  checkFinite(earth.j5, "J5");
  if (earth.mu <= 0)
    throw OrbitError("gravitational parameter mu must be > 0, got " + number(earth.mu));
  if (earth.radius <= 0) throw OrbitError("Earth radius must be > 0, got " + number(earth.radius));
  if (earth.j2 <= 0)
    throw OrbitError("J2 must be > 0 (Brouwer's long-period terms divide by it), got " +
                     number(earth.j2));
  checkFinite(m.semiMajorAxis, "semi-major axis");
  checkFinite(m.eccentricity, "eccentricity");
  checkFinite(m.inclination, "inclination");
  checkFinite(m.raan, "right ascension of the ascending node");
  checkFinite(m.argumentOfPerigee, "argument of perigee");
  checkFinite(m.meanAnomaly, "mean anomaly");
  if (m.eccentricity < 0 || m.eccentricity >= 1)
    throw OrbitError("eccentricity must be in [0, 1) (an ellipse), got " + number(m.eccentricity));
  if (!(m.semiMajorAxis * (1 - m.eccentricity) > earth.radius))
    throw OrbitError(
        "perigee radius a (1 - e) = " + number(m.semiMajorAxis * (1 - m.eccentricity)) +
        " m is not above the Earth's radius " + number(earth.radius) + " m");
  if (m.inclination < 0 || m.inclination > kMaxInclination)
    throw OrbitError("inclination " + number(m.inclination * kDeg) +
                     " deg is outside [0, 179] deg (Lyddane's variables are singular at 180 deg)");

  const detail::ZonalRatios z = zonalRatios(m, earth);
  const double th = std::cos(m.inclination);
  const double T = 1 / (1 - 5 * th * th);
  longPeriod_ = detail::longPeriodCoefficients(m.eccentricity, m.inclination, z, T);
  const double amplified = criticalAmplification(
      longPeriod_, detail::longPeriodCoefficients(m.eccentricity, m.inclination, z, 0));
  if (!(amplified <= kCriticalTermLimit)) {
    const double critical = std::acos(std::sqrt(0.2)) * kDeg;
    throw CriticalInclinationError(
        "mean inclination " + number(m.inclination * kDeg) + " deg is too close to the critical " +
        "inclination (" + number(th >= 0 ? critical : 180 - critical) +
        " deg, 1 - 5 cos^2 i = " + number(1 - 5 * th * th) +
        "): the long-period terms' 1/(1 - 5 cos^2 i) parts reach " + number(amplified) +
        " (limit " + number(kCriticalTermLimit) + ") and Brouwer's theory does not hold there");
  }
  rates_ = secularRatesOf(m, earth, z);
}

OrbitalElements BrouwerLyddane::meanElements(double t) const {
  OrbitalElements m = mean_;
  m.meanAnomaly = detail::wrapTo2Pi(mean_.meanAnomaly + rates_.meanAnomaly * t);
  m.argumentOfPerigee = detail::wrapTo2Pi(mean_.argumentOfPerigee + rates_.argumentOfPerigee * t);
  m.raan = detail::wrapTo2Pi(mean_.raan + rates_.raan * t);
  return m;
}

OrbitalElements BrouwerLyddane::osculatingElements(double t) const {
  // Brouwer's order: the long-period terms at the mean elements give the primed elements,
  // at which the short-period terms are evaluated.
  const OrbitalElements m = meanElements(t);
  const OrbitalElements primed =
      applyCorrections(m, detail::longPeriodCorrections(longPeriod_, m.argumentOfPerigee));
  const double q = earth_.radius / mean_.semiMajorAxis;
  return applyCorrections(
      primed, detail::shortPeriodCorrections(mean_.semiMajorAxis, primed.eccentricity,
                                             primed.inclination, primed.meanAnomaly,
                                             primed.argumentOfPerigee, earth_.j2 * q * q / 2));
}

OrbitState BrouwerLyddane::state(double t) const {
  const OrbitalElements o = osculatingElements(t);
  OrbitState s;
  detail::ellipseState(o.semiMajorAxis, o.eccentricity, o.inclination, o.raan, o.argumentOfPerigee,
                       o.meanAnomaly, earth_.mu, s.position, s.velocity);
  return s;
}

} // namespace flexdyn::control
