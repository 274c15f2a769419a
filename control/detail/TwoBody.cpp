#include "control/detail/TwoBody.hpp"

#include <cmath>
#include <numbers>

namespace flexdyn::control::detail {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
}

double wrapToPi(double x) {
  const double y = x - kTwoPi * std::floor((x + std::numbers::pi) / kTwoPi);
  return y >= std::numbers::pi ? y - kTwoPi : y;
}

double wrapTo2Pi(double x) {
  const double y = x - kTwoPi * std::floor(x / kTwoPi);
  return y >= kTwoPi ? y - kTwoPi : y;
}

double eccentricAnomaly(double meanAnomaly, double e) {
  const double m = wrapToPi(meanAnomaly);
  double E = m + 0.85 * e * (std::sin(m) >= 0 ? 1.0 : -1.0);
  // Newton on E - e sin E - M; quadratic convergence from Danby's start, at most a few
  // dozen steps even for e -> 1.
  for (int k = 0; k < 60; ++k) {
    const double dE = (E - e * std::sin(E) - m) / (1 - e * std::cos(E));
    E -= dE;
    if (std::abs(dE) <= 1e-15 * (1 + std::abs(E))) break;
  }
  return E + (meanAnomaly - m);
}

double trueAnomaly(double meanAnomaly, double e) {
  const double E = eccentricAnomaly(wrapToPi(meanAnomaly), e);
  // tan(f/2) = sqrt((1+e)/(1-e)) tan(E/2), in the form without the tan singularity.
  const double f =
      2 * std::atan2(std::sqrt(1 + e) * std::sin(E / 2), std::sqrt(1 - e) * std::cos(E / 2));
  return wrapToPi(f);
}

void ellipseState(double a, double e, double i, double raan, double argPerigee, double meanAnomaly,
                  double mu, Eigen::Vector3d& position, Eigen::Vector3d& velocity) {
  const double E = eccentricAnomaly(meanAnomaly, e);
  const double eta = std::sqrt(1 - e * e);
  const double cE = std::cos(E), sE = std::sin(E);
  // Perifocal coordinates (P towards perigee, Q 90 deg ahead in the orbit plane).
  const double xp = a * (cE - e), yp = a * eta * sE;
  const double r = a * (1 - e * cE);
  const double k = std::sqrt(mu * a) / r;
  const double vxp = -k * sE, vyp = k * eta * cE;
  const double cO = std::cos(raan), sO = std::sin(raan);
  const double cw = std::cos(argPerigee), sw = std::sin(argPerigee);
  const double ci = std::cos(i), si = std::sin(i);
  const Eigen::Vector3d P(cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si);
  const Eigen::Vector3d Q(-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si);
  position = xp * P + yp * Q;
  velocity = vxp * P + vyp * Q;
}

} // namespace flexdyn::control::detail
