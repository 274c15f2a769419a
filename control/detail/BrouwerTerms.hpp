#pragma once
// The periodic terms of Brouwer's theory (Astron. J. 64, 378, 1959) in the combinations of
// Lyddane (Astron. J. 68, 555, 1963) that stay finite at e = 0 and i = 0:
// delta e, delta i, e delta l, sin i delta h and delta (l + g + h). Notation (Brouwer's):
// l mean anomaly, g argument of perigee, h node, theta = cos i, eta = sqrt(1 - e^2),
// gamma_2 = J2 R^2 / (2 a^2), gamma_2' = gamma_2 / eta^4, and for the other zonals the ratios
// G3 = gamma_3'/gamma_2', G4 = gamma_4'/gamma_2', G5 = gamma_5'/gamma_2' with
// gamma_3' = -J3 R^3/(a^3 eta^6), gamma_4' = -3 J4 R^4/(8 a^4 eta^8), gamma_5' = -J5 R^5/(a^5
// eta^10).

namespace flexdyn::control::detail {

/// Coefficients of the long-period terms (arguments g, 2g, 3g), functions of the mean
/// a, e, i only.
struct LongPeriodCoefficients {
  double e2, e1, e3; // delta e       = e2 cos 2g + e1 sin g + e3 sin 3g
  double i2, i1, i3; // delta i       = i2 cos 2g + i1 sin g + i3 sin 3g
  double l2, l1, l3; // e delta l     = l2 sin 2g + l1 cos g + l3 cos 3g
  double h2, h1, h3; // sin i delta h = h2 sin 2g + h1 cos g + h3 cos 3g
  double z2, z1, z3; // delta(l+g+h)  = z2 sin 2g + z1 cos g + z3 cos 3g
};

/// Zonal ratios of mean elements (see above).
struct ZonalRatios {
  double gamma2;      // gamma_2
  double gamma2Prime; // gamma_2'
  double G3, G4, G5;
};

/// Periodic corrections to (a, e, i, l, g, h) in Lyddane's variables.
struct PeriodicCorrections {
  double da = 0;     // delta a (short-period only)
  double de = 0;     // delta e
  double di = 0;     // delta i
  double eDl = 0;    // e delta l
  double sinIDh = 0; // sin i delta h
  double dz = 0;     // delta (l + g + h)
};

/// Long-period coefficients for mean eccentricity e and inclination i. `T` stands for
/// 1/(1 - 5 cos^2 i), the critical-inclination factor: passing 0 gives the coefficients
/// without the parts it amplifies (to measure them).
LongPeriodCoefficients longPeriodCoefficients(double e, double i, const ZonalRatios& z, double T);

/// The long-period corrections at argument of perigee g.
PeriodicCorrections longPeriodCorrections(const LongPeriodCoefficients& c, double g);

/// The short-period corrections of J2 at the long-period-corrected elements e, i, l, g
/// (Brouwer's primed elements) for mean semi-major axis a.
PeriodicCorrections shortPeriodCorrections(double a, double e, double i, double l, double g,
                                           double gamma2);

} // namespace flexdyn::control::detail
