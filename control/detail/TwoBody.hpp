#pragma once
// Two-body relations used by the orbit propagator: Kepler's equation, anomalies, and the
// Cartesian state of a Keplerian ellipse (Vallado, Fundamentals of Astrodynamics, 4th ed.,
// algorithms 2 and 10). SI units, angles in radians.

#include <Eigen/Dense>

namespace flexdyn::control::detail {

/// x reduced to [-pi, pi).
double wrapToPi(double x);

/// x reduced to [0, 2 pi).
double wrapTo2Pi(double x);

/// Eccentric anomaly E solving M = E - e sin E, 0 <= e < 1, by Newton from a start that
/// converges for every e (Danby's E0 = M + 0.85 e sign(sin M)), to round-off.
double eccentricAnomaly(double meanAnomaly, double e);

/// True anomaly f from the mean anomaly, in [-pi, pi).
double trueAnomaly(double meanAnomaly, double e);

/// Position and velocity of the ellipse (a, e, i, raan, argument of perigee, mean anomaly)
/// about a body of gravitational parameter mu, in the axes the node is measured in.
void ellipseState(double a, double e, double i, double raan, double argPerigee, double meanAnomaly,
                  double mu, Eigen::Vector3d& position, Eigen::Vector3d& velocity);

} // namespace flexdyn::control::detail
