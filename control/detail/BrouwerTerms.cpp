#include "control/detail/BrouwerTerms.hpp"

#include "control/detail/TwoBody.hpp"

#include <cmath>

namespace flexdyn::control::detail {

LongPeriodCoefficients longPeriodCoefficients(double e, double i, const ZonalRatios& z, double T) {
  const double th = std::cos(i), s = std::sin(i);
  const double th2 = th * th, th4 = th2 * th2, th6 = th4 * th2, s2 = s * s;
  const double e2 = e * e, eta = std::sqrt(1 - e2), eta2 = eta * eta, eta3 = eta2 * eta;
  const double g2 = z.gamma2Prime, G3 = z.G3, G4 = z.G4, G5 = z.G5;
  // Brouwer's inclination functions (the 1/(1 - 5 theta^2) = T parts are the critical ones).
  const double cA = 1 - 11 * th2 - 40 * th4 * T;
  const double cB = 1 - 3 * th2 - 8 * th4 * T;
  const double cC = 1 - 9 * th2 - 24 * th4 * T;
  const double cD = 1 - 5 * th2 - 16 * th4 * T;
  const double cF = 11 + 80 * th2 * T + 200 * th4 * T * T;
  const double cG = 3 + 16 * th2 * T + 40 * th4 * T * T;
  const double cH = 5 + 32 * th2 * T + 80 * th4 * T * T;
  const double t8 = eta + 1 / (1 + eta); // (1 - eta^3)/e^2
  const double q = th / (1 + th);        // theta tan(i/2) / sin i
  const double Q2 = g2 * cA / 8 - 5 * G4 * cB / 12;
  const double K1 = G3 / 4 + 5 * G5 * (4 + 3 * e2) * cC / 64;

  LongPeriodCoefficients c{};
  // Brouwer's delta_1 e (his sec. 7-8): J2^2 and J4 in 2g, J3 and J5 in g, J5 in 3g.
  c.e2 = e * eta2 * Q2;
  c.e1 = eta2 * s * K1;
  c.e3 = -35 * G5 * e2 * eta2 * s * cD / 384;
  // delta_1 i = -e delta_1 e / (eta^2 tan i) (H = G cos i is not changed); cA and cB carry
  // the factor sin^2 i: cA = sin^2 i (1 - 15 theta^2) T, cB = sin^2 i (1 - 7 theta^2) T.
  c.i2 = -e2 * th * s * (g2 * (1 - 15 * th2) / 8 - 5 * G4 * (1 - 7 * th2) / 12) * T;
  c.i1 = -e * th * K1;
  c.i3 = 35 * G5 * e2 * e * th * cD / 384;
  // The generating function of the long-period terms, S* = (L e / eta) integral(delta_1 e) dg,
  // gives delta l = dS*/dL, delta g = dS*/dG, delta h = dS*/dH (L, G, H Delaunay).
  c.l2 = eta * c.e2;
  c.l1 = -eta3 * s * (G3 / 4 + 5 * G5 * (4 + 9 * e2) * cC / 64);
  c.l3 = -eta * c.e3;
  c.h2 = e2 * th * s * (-g2 * cF / 8 + 5 * G4 * cG / 12);
  c.h1 = e * th * (K1 + 15 * G5 * (4 + 3 * e2) * s2 * cG / 32);
  c.h3 = -35 * G5 * e2 * e * th * (cD / 2 + s2 * cH) / 576;
  // Lyddane: delta l + delta g + delta h with the 1/e (l, g) and 1/sin i (g, h) parts cancelled.
  c.z2 =
      -e2 * (t8 * Q2 + g2 * (1 - 33 * th2 - 200 * th4 * T - 400 * th6 * T * T + 2 * th * cF) / 16 -
             5 * G4 * (1 - 9 * th2 - 40 * th4 * T - 80 * th6 * T * T + 2 * th * cG) / 24);
  c.z1 =
      e * s *
      (G3 / 4 * (t8 + q) + G5 * (5 * cC * ((4 + 3 * e2) * (t8 + q) + 6 * e2 - 6 * eta3 + 22) / 64 +
                                 15 * (4 + 3 * e2) * th * (1 - th) * cG / 32));
  c.z3 = -35 * G5 * e2 * e * s * (th * (1 - th) * cH + cD * (3 * t8 + 2 + q) / 2) / 576;
  return c;
}

PeriodicCorrections longPeriodCorrections(const LongPeriodCoefficients& c, double g) {
  const double s1 = std::sin(g), c1 = std::cos(g);
  const double s2 = std::sin(2 * g), c2 = std::cos(2 * g);
  const double s3 = std::sin(3 * g), c3 = std::cos(3 * g);
  PeriodicCorrections d;
  d.de = c.e2 * c2 + c.e1 * s1 + c.e3 * s3;
  d.di = c.i2 * c2 + c.i1 * s1 + c.i3 * s3;
  d.eDl = c.l2 * s2 + c.l1 * c1 + c.l3 * c3;
  d.sinIDh = c.h2 * s2 + c.h1 * c1 + c.h3 * c3;
  d.dz = c.z2 * s2 + c.z1 * c1 + c.z3 * c3;
  return d;
}

PeriodicCorrections shortPeriodCorrections(double a, double e, double i, double l, double g,
                                           double gamma2) {
  const double th = std::cos(i), s = std::sin(i), th2 = th * th;
  const double e2 = e * e, eta2 = 1 - e2, eta = std::sqrt(eta2), eta3 = eta2 * eta;
  const double eta6 = eta3 * eta3;
  const double g2p = gamma2 / (eta2 * eta2);
  const double f = trueAnomaly(l, e);
  const double cf = std::cos(f), sf = std::sin(f);
  const double rho = (1 + e * cf) / eta2; // a / r
  const double c2gf = std::cos(2 * g + f), s2gf = std::sin(2 * g + f);
  const double c2g2f = std::cos(2 * g + 2 * f), s2g2f = std::sin(2 * g + 2 * f);
  const double c2g3f = std::cos(2 * g + 3 * f), s2g3f = std::sin(2 * g + 3 * f);
  const double P2 = 3 * th2 - 1, S2 = 1 - th2;
  // (1 + e cos f)^3 - eta^3 and - eta^2, divided by e (finite at e = 0).
  const double cubic = 3 * cf + 3 * e * cf * cf + e2 * cf * cf * cf;
  const double t8 = eta + 1 / (1 + eta);
  PeriodicCorrections d;
  // delta_2 a = a gamma_2 [(3 theta^2 - 1)((a/r)^3 - eta^-3) + 3 (1 - theta^2)(a/r)^3 cos(2g+2f)]
  d.da = a * gamma2 * (P2 * e * (cubic + e * t8) / eta6 + 3 * S2 * rho * rho * rho * c2g2f);
  // delta_2 e (Brouwer's, with the 1/e of his form cancelled)
  d.de = eta2 / 2 *
         (gamma2 / eta6 * (P2 * (cubic + e * t8) + 3 * S2 * (cubic + e) * c2g2f) -
          g2p * S2 * (3 * c2gf + c2g3f));
  const double W = 3 * s2g2f + 3 * e * s2gf + e * s2g3f;
  d.di = g2p * th * s / 2 * (3 * c2g2f + 3 * e * c2gf + e * c2g3f);
  const double rr = rho * rho * eta2 + rho;
  const double B = 2 * P2 * (rr + 1) * sf + 3 * S2 * ((1 - rr) * s2gf + (rr + 1.0 / 3) * s2g3f);
  d.eDl = -eta3 * g2p * B / 4;
  const double Phi = wrapToPi(f - l) + e * sf; // equation of the centre + e sin f
  d.sinIDh = -g2p * th * s / 2 * (6 * Phi - W);
  // delta l + delta g + delta h: the e^-1 of delta l and delta g combine to e / (1 + eta).
  d.dz = e * eta2 * g2p * B / (4 * (1 + eta)) + 1.5 * g2p * (5 * th2 - 2 * th - 1) * Phi +
         g2p / 4 * (3 + 2 * th - 5 * th2) * W;
  return d;
}

} // namespace flexdyn::control::detail
