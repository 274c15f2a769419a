// Brouwer-Lyddane orbit against references written here:
//  - the J2 closed-form secular rates (e.g. Vallado, Fundamentals of Astrodynamics and
//    Applications, 4th ed., ch. 9), measured from the propagator's positions over many orbits;
//  - a numerical integration of the J2-J5 zonal problem (classical RK4, step 5 s, checked by
//    Richardson against 10 s), started from the propagator's osculating state at the epoch
//    (the mean-to-osculating conversion), over one day and over a month;
//  - regularity at e = 0 and i = 0, the velocity as the derivative of the position, and the
//    typed errors for bad input.
#include "control/BrouwerLyddane.hpp"
#include "control/detail/ZonalGravity.hpp" // the LVLH reference's field, checked here too

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

using flexdyn::control::BrouwerLyddane;
using flexdyn::control::CriticalInclinationError;
using flexdyn::control::EarthZonalModel;
using flexdyn::control::OrbitalElements;
using flexdyn::control::OrbitError;
using Vec = Eigen::Vector3d;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;
constexpr double kDay = 86400;

OrbitalElements orbit(double aKm, double e, double iDeg) {
  return OrbitalElements{aKm * 1e3, e, iDeg * kDeg, 0.3, 1.0, 2.0};
}

EarthZonalModel evenZonals() { // J2 and J4 only: no odd-zonal long-period terms in g
  EarthZonalModel m;
  m.j3 = m.j5 = 0;
  return m;
}

EarthZonalModel j2Only() {
  EarthZonalModel m;
  m.j3 = m.j4 = m.j5 = 0;
  return m;
}

// Zonal acceleration J2..J5 in explicit component forms, with u = z/r (independent of the
// library's Legendre recursion; checked against the potential's gradient below).
Vec zonalAcceleration(const Vec& p, const EarthZonalModel& E) {
  const double r = p.norm(), u = p.z() / r, u2 = u * u;
  const Vec rh = p / r;
  Vec a = -E.mu * p / (r * r * r);
  const double g = E.mu / (r * r), q = E.radius / r;
  auto add = [&](double J, int n, double fxy, double fz) {
    const double c = g * J * std::pow(q, n);
    a += c * Vec(fxy * rh.x(), fxy * rh.y(), fz);
  };
  add(E.j2, 2, -1.5 * (1 - 5 * u2), -1.5 * (3 - 5 * u2) * u);
  add(E.j3, 3, -2.5 * (3 * u - 7 * u * u2), -2.5 * (6 * u2 - 7 * u2 * u2 - 0.6));
  add(E.j4, 4, 15.0 / 8 * (1 - 14 * u2 + 21 * u2 * u2),
      15.0 / 8 * (5 - 70.0 / 3 * u2 + 21 * u2 * u2) * u);
  add(E.j5, 5, 3.0 / 8 * (35 * u - 210 * u * u2 + 231 * u * u2 * u2),
      1.0 / 8 * (693 * u2 * u2 * u2 - 945 * u2 * u2 + 315 * u2 - 15));
  return a;
}

struct Sample {
  double t;
  Vec r, v;
};

// Classical RK4 from (r0, v0) over [0, T] with step h, sampling every `every` steps.
std::vector<Sample> integrate(const Vec& r0, const Vec& v0, const EarthZonalModel& E, double T,
                              double h, int every) {
  std::vector<Sample> out;
  Vec r = r0, v = v0;
  const int n = static_cast<int>(std::lround(T / h));
  for (int k = 1; k <= n; ++k) {
    const Vec k1r = v, k1v = zonalAcceleration(r, E);
    const Vec k2r = v + 0.5 * h * k1v, k2v = zonalAcceleration(r + 0.5 * h * k1r, E);
    const Vec k3r = v + 0.5 * h * k2v, k3v = zonalAcceleration(r + 0.5 * h * k2r, E);
    const Vec k4r = v + h * k3v, k4v = zonalAcceleration(r + h * k3r, E);
    r += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (k % every == 0) out.push_back({k * h, r, v});
  }
  return out;
}

// Osculating elements of a state (the two-body relations), here independently.
struct Elements {
  double a, e, i, raan, argp, M;
  Vec eVector;
};

Elements elementsOf(const Vec& r, const Vec& v, double mu) {
  const Vec h = r.cross(v);
  const Vec node = Vec::UnitZ().cross(h);
  const Vec ev = v.cross(h) / mu - r.normalized();
  Elements el;
  el.eVector = ev;
  el.e = ev.norm();
  el.a = 1 / (2 / r.norm() - v.squaredNorm() / mu);
  el.i = std::acos(h.z() / h.norm());
  el.raan = std::atan2(node.y(), node.x());
  const Vec W = h.normalized(), N = node.normalized();
  el.argp = std::atan2(W.dot(N.cross(ev)), N.dot(ev));
  const double E = std::atan2(r.dot(v) / std::sqrt(mu * el.a), 1 - r.norm() / el.a);
  el.M = E - el.e * std::sin(E);
  return el;
}

// Least-squares slope of y(t) after unwrapping y by whole turns.
double unwrappedSlope(const std::vector<double>& t, std::vector<double> y) {
  for (size_t k = 1; k < y.size(); ++k) y[k] = y[k - 1] + std::remainder(y[k] - y[k - 1], 2 * kPi);
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sy += y[k];
    stt += t[k] * t[k];
    sty += t[k] * y[k];
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

struct MeasuredRates {
  double raan, argp, M;
};

// Rates of the osculating node, perigee and mean anomaly of the propagator's output,
// sampled every `dt` over `days`.
MeasuredRates measure(const BrouwerLyddane& bl, double days, double dt) {
  std::vector<double> t, raan, argp, M;
  for (double s = 0; s <= days * kDay; s += dt) {
    const auto x = bl.state(s);
    const Elements el = elementsOf(x.position, x.velocity, bl.earth().mu);
    t.push_back(s);
    raan.push_back(el.raan);
    argp.push_back(el.argp);
    M.push_back(el.M);
  }
  return {unwrappedSlope(t, raan), unwrappedSlope(t, argp), unwrappedSlope(t, M)};
}

// J2 closed forms: n, Omega', omega', M' to first order in J2 (e.g. Vallado, Fundamentals of
// Astrodynamics and Applications, 4th ed., ch. 9).
struct ClosedForm {
  double n, raan, argp, M;
};

ClosedForm j2ClosedForm(const OrbitalElements& m, const EarthZonalModel& E) {
  const double a = m.semiMajorAxis, e = m.eccentricity, c = std::cos(m.inclination);
  const double n = std::sqrt(E.mu / (a * a * a));
  const double p = a * (1 - e * e), k = E.j2 * (E.radius / p) * (E.radius / p);
  return {n, -1.5 * n * k * c, 0.75 * n * k * (5 * c * c - 1),
          n * (1 + 0.75 * k * std::sqrt(1 - e * e) * (3 * c * c - 1))};
}

} // namespace

TEST(BrouwerLyddane, ReferenceFieldIsTheGradientOfThePotential) {
  // U = -mu/r sum_n J_n (R/r)^n P_n(z/r) (the zonal part), differentiated by central
  // differences over 10 m: the reference field above and the library's (detail::) agree.
  const EarthZonalModel E;
  auto U = [&](const Vec& p) {
    const double r = p.norm(), u = p.z() / r, q = E.radius / r;
    const double P2 = (3 * u * u - 1) / 2, P3 = (5 * u * u * u - 3 * u) / 2;
    const double P4 = (35 * std::pow(u, 4) - 30 * u * u + 3) / 8;
    const double P5 = (63 * std::pow(u, 5) - 70 * u * u * u + 15 * u) / 8;
    return -E.mu / r *
           (E.j2 * q * q * P2 + E.j3 * std::pow(q, 3) * P3 + E.j4 * std::pow(q, 4) * P4 +
            E.j5 * std::pow(q, 5) * P5);
  };
  for (const Vec& p : {Vec(6.9e6, 0.4e6, 1.1e6), Vec(-2e6, 3e6, -6e6), Vec(1e5, -2e5, 7.2e6)}) {
    Vec grad;
    for (int k = 0; k < 3; ++k) {
      const Vec h = 10 * Vec::Unit(k);
      grad[k] = (U(p + h) - U(p - h)) / 20;
    }
    const Vec central = -E.mu * p / std::pow(p.norm(), 3);
    EXPECT_LT((zonalAcceleration(p, E) - central - grad).norm(), 1e-11); // J5 part ~1e-6
    EXPECT_LT((flexdyn::control::detail::zonalAcceleration(p, E) - zonalAcceleration(p, E)).norm(),
              1e-14 * central.norm());
  }
}

TEST(BrouwerLyddane, SecularRatesMeasuredFromOutputMatchJ2ClosedForms) {
  // An orbit where the J2^2 and J4 secular terms are below 0.05 % of the J2 ones (a = 16 000
  // km): over 60 days (258 orbits) the fitted osculating node, perigee and mean anomaly of
  // the propagator's positions give the J2 rates. Odd zonals off: their long-period perigee
  // terms (J3/(J2 e) ~ 0.6 % of a partial perigee cycle) would bias a straight-line fit.
  const EarthZonalModel E = evenZonals();
  const OrbitalElements m = orbit(16000, 0.05, 40);
  const BrouwerLyddane bl(m, E);
  const MeasuredRates got = measure(bl, 60, 977);
  const ClosedForm j2 = j2ClosedForm(m, E);
  const double dRaan = got.raan / j2.raan - 1, dArgp = got.argp / j2.argp - 1;
  const double dM = (got.M - j2.n) / (j2.M - j2.n) - 1;
  RecordProperty("raan_rel_error", std::to_string(dRaan));
  RecordProperty("argp_rel_error", std::to_string(dArgp));
  RecordProperty("mean_anomaly_J2_part_rel_error", std::to_string(dM));
  EXPECT_LT(std::abs(dRaan), 1e-3);
  EXPECT_LT(std::abs(dArgp), 1e-3);
  EXPECT_LT(std::abs(dM), 1e-3); // of the J2 part of dM/dt (M' - n), not of M' itself
  // The measurement resolves the propagator's own (second-order) rates far better.
  EXPECT_NEAR(got.raan / bl.secularRates().raan, 1, 2e-5);
  EXPECT_NEAR(got.argp / bl.secularRates().argumentOfPerigee, 1, 1e-4);
  EXPECT_NEAR((got.M - j2.n) / (bl.secularRates().meanAnomaly - j2.n), 1, 2e-4);
}

TEST(BrouwerLyddane, StationOrbitRatesMeasuredFromOutput) {
  // The station's low orbit (400 km, 51.6 deg): there the J2 closed forms miss the J2^2 and J4
  // secular terms that Brouwer's rates carry (0.06 % node, 0.18 % perigee, 0.12 % of the J2
  // part of M'), and the measured rates follow Brouwer's. The perigee and mean-anomaly fits
  // carry a bias from the J2 long-period terms in g and l (amplitude ~ gamma_2'/8 in 2g,
  // 1e-4 rad, over a third of a perigee cycle): 2e-4 of g' and 1.2e-3 of the small J2 part
  // of M' (3 cos^2 i - 1 = 0.16 here).
  const EarthZonalModel E = evenZonals();
  const OrbitalElements m = orbit(6778, 0.02, 51.6);
  const BrouwerLyddane bl(m, E);
  const MeasuredRates got = measure(bl, 30, 311);
  const ClosedForm j2 = j2ClosedForm(m, E);
  EXPECT_NEAR(got.raan / j2.raan, 1, 1e-3);
  EXPECT_NEAR(got.argp / j2.argp, 1, 3e-3);
  EXPECT_NEAR((got.M - j2.n) / (j2.M - j2.n), 1, 4e-3);
  EXPECT_NEAR(got.raan / bl.secularRates().raan, 1, 2e-5);
  EXPECT_NEAR(got.argp / bl.secularRates().argumentOfPerigee, 1, 5e-4);
  EXPECT_NEAR((got.M - j2.n) / (bl.secularRates().meanAnomaly - j2.n), 1, 3e-3);
}

namespace {

// Order of the terms Brouwer's solution leaves out, as a length: the J2^2 short-period terms
// and the first-order short-period terms of J3, J4, J5 (Brouwer keeps only their secular and
// long-period effects), eps = a (gamma_2^2 + sum_n |J_n| (R/a)^n). See docs/theory.md
// "Error bound".
double neglectedScale(const OrbitalElements& m, const EarthZonalModel& E) {
  const double q = E.radius / m.semiMajorAxis, g2 = E.j2 * q * q / 2;
  return m.semiMajorAxis * (g2 * g2 + std::abs(E.j3) * std::pow(q, 3) +
                            std::abs(E.j4) * std::pow(q, 4) + std::abs(E.j5) * std::pow(q, 5));
}

struct DayComparison {
  double endError = 0, halfError = 0; // |dr| at 24 h and 12 h
  double worstOverBound = 0;          // max |dr(t)| / bound(t)
  double alongTrackShare = 0;         // |along-track| / |dr| at 24 h
  double driftPerDay = 0;             // fitted along-track drift, m/day
  double residual = 0;                // max |dr - the fitted drift|
  double integrationError = 0;        // Richardson estimate of the RK4 error at 24 h
};

DayComparison compareOverOneDay(const OrbitalElements& m, const EarthZonalModel& E) {
  const BrouwerLyddane bl(m, E);
  const auto x0 = bl.state(0); // the osculating state of the mean elements at the epoch
  const auto fine = integrate(x0.position, x0.velocity, E, kDay, 5, 24);
  const auto coarse = integrate(x0.position, x0.velocity, E, kDay, 10, 12);
  const double eps = neglectedScale(m, E);
  const double n = std::sqrt(E.mu / std::pow(m.semiMajorAxis, 3));
  DayComparison c;
  c.integrationError = (fine.back().r - coarse.back().r).norm() / 15; // RK4: error ~ h^4
  // The drift is a mean-motion error: dr ~ v (tau0 + tau1 t), a time shift growing linearly
  // (along-track for any e). Least squares for tau0, tau1; the residual is what is left.
  Eigen::Matrix2d N = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  std::vector<Vec> errors;
  for (const auto& s : fine) {
    const Vec d = bl.state(s.t).position - s.r;
    const Vec R = s.r.normalized(), W = s.r.cross(s.v).normalized(), S = W.cross(R);
    const double bound = 10 * eps + 1.5 * n * s.t * eps;
    c.worstOverBound = std::max(c.worstOverBound, d.norm() / bound);
    if (std::abs(s.t - kDay / 2) < 1) c.halfError = d.norm();
    c.endError = d.norm();
    c.alongTrackShare = std::abs(d.dot(S)) / d.norm();
    const double vv = s.v.squaredNorm(), dv = d.dot(s.v);
    N += vv * Eigen::Matrix2d{{1, s.t}, {s.t, s.t * s.t}};
    b += dv * Eigen::Vector2d(1, s.t);
    errors.push_back(d);
  }
  const Eigen::Vector2d tau = N.ldlt().solve(b);
  c.driftPerDay = tau[1] * kDay * fine.back().v.norm();
  for (size_t k = 0; k < fine.size(); ++k)
    c.residual =
        std::max(c.residual, (errors[k] - fine[k].v * (tau[0] + tau[1] * fine[k].t)).norm());
  return c;
}

} // namespace

TEST(BrouwerLyddane, OneDayAgainstNumericalJ2ToJ5Integration) {
  // Error bound (docs/theory.md): |dr(t)| <= 10 eps + (3/2) n t eps: the neglected terms make
  // an O(eps) position error and, through the semi-major axis of the starting state, an
  // O(eps) error in the mean semi-major axis, i.e. an along-track drift (3/2) n t delta a.
  // Measured: the error is that drift (linear, along-track) plus a residual of O(eps).
  const EarthZonalModel E; // EGM96 J2..J5
  const OrbitalElements cases[] = {orbit(6778, 0.001, 51.6), orbit(6778, 0.001, 28.5),
                                   orbit(7000, 0.01, 98), orbit(6778, 0.05, 51.6),
                                   orbit(7500, 0.1, 40)};
  for (const OrbitalElements& m : cases) {
    SCOPED_TRACE("a = " + std::to_string(m.semiMajorAxis) + ", e = " +
                 std::to_string(m.eccentricity) + ", i = " + std::to_string(m.inclination / kDeg));
    const DayComparison c = compareOverOneDay(m, E);
    const double eps = neglectedScale(m, E);
    EXPECT_LT(c.integrationError, 0.05);             // the reference is exact to this scale
    EXPECT_LT(c.worstOverBound, 1.0);                // within the bound at every sample
    EXPECT_LT(c.endError, 2500.0);                   // a LEO day: 1.1 to 2.1 km measured
    EXPECT_GT(c.alongTrackShare, 0.98);              // the error is along-track ...
    EXPECT_NEAR(c.endError / c.halfError, 2.0, 0.4); // ... and grows linearly ...
    EXPECT_LT(c.residual, 5 * eps);                  // ... on top of an O(eps) remainder
  }
}

TEST(BrouwerLyddane, OneDayErrorScalesAsJ2Squared) {
  // With J2 alone the neglected terms are the J2^2 ones: delta a ~ a gamma_2^2, so the
  // along-track drift (3/2) n delta a scales as a^-4.5 at fixed e, i and angles.
  const EarthZonalModel E = j2Only();
  const DayComparison low = compareOverOneDay(orbit(6778, 0.001, 51.6), E);
  const DayComparison high = compareOverOneDay(orbit(10000, 0.001, 51.6), E);
  const double expected = std::pow(10000.0 / 6778.0, 4.5);
  EXPECT_NEAR(low.driftPerDay / high.driftPerDay / expected, 1, 0.15);
  EXPECT_LT(low.endError, 1000.0); // 0.5 km measured
}

TEST(BrouwerLyddane, LongPeriodTermsFollowTheEccentricityVectorOverAMonth) {
  // Over 30 days the perigee turns 112 deg and the long-period terms move the osculating
  // eccentricity vector by ~1.7e-3 (J3's frozen-orbit term -J3 R sin i / (2 J2 a) = 8e-4,
  // J5's 1e-4): the propagator follows the numerical integration's vector to 5e-5 (the
  // neglected short-period terms, eps / a ~ 4e-6 times the 1/e of the e-vector terms).
  const EarthZonalModel E;
  const OrbitalElements m = orbit(6778, 0.001, 51.6);
  const BrouwerLyddane bl(m, E);
  const auto x0 = bl.state(0);
  const auto ref = integrate(x0.position, x0.velocity, E, 30 * kDay, 10, 29);
  double worst = 0, eMin = 1, eMax = 0, iWorst = 0;
  for (const auto& s : ref) {
    const auto x = bl.state(s.t);
    const Elements got = elementsOf(x.position, x.velocity, E.mu);
    const Elements want = elementsOf(s.r, s.v, E.mu);
    worst = std::max(worst, (got.eVector - want.eVector).norm());
    iWorst = std::max(iWorst, std::abs(got.i - want.i));
    eMin = std::min(eMin, want.e);
    eMax = std::max(eMax, want.e);
  }
  EXPECT_GT(eMax - eMin, 1.5e-3); // what the long-period terms have to follow
  EXPECT_LT(worst, 5e-5);
  EXPECT_LT(iWorst, 2e-5);
}

TEST(BrouwerLyddane, SmallEccentricityAndInclinationAreRegular) {
  // Lyddane's variables: e = 0 and i = 0 are ordinary points (no division by e or sin i).
  const EarthZonalModel E;
  for (double iDeg : {0.0, 51.6}) {
    OrbitalElements m0 = orbit(6778, 0, iDeg), m1 = orbit(6778, 1e-9, iDeg);
    const BrouwerLyddane a(m0, E), b(m1, E);
    for (double t : {0.0, 1000.0, 40000.0}) {
      const auto xa = a.state(t), xb = b.state(t);
      EXPECT_TRUE(xa.position.allFinite());
      EXPECT_LT((xa.position - xb.position).norm(), 0.05) << "i = " << iDeg << ", t = " << t;
    }
  }
  OrbitalElements m2 = orbit(7000, 0.01, 0), m3 = orbit(7000, 0.01, 1e-7);
  m3.raan = 1.2; // the node of a nearly equatorial orbit is arbitrary
  m3.argumentOfPerigee = m2.raan + m2.argumentOfPerigee - m3.raan;
  const BrouwerLyddane c(m2, E), d(m3, E);
  for (double t : {0.0, 5000.0, 50000.0})
    EXPECT_LT((c.state(t).position - d.state(t).position).norm(), 0.05) << "t = " << t;
}

TEST(BrouwerLyddane, VelocityIsTheRateOfThePosition) {
  // The velocity is the two-body velocity of the osculating elements: the derivative of the
  // position to the theory's order, eps n (3e-2 m/s at 400 km; 1.1e-2 to 2.6e-2 measured).
  const OrbitalElements m = orbit(6778, 0.001, 51.6);
  const BrouwerLyddane bl(m);
  const double scale =
      neglectedScale(m, bl.earth()) * std::sqrt(bl.earth().mu / std::pow(m.semiMajorAxis, 3));
  for (double t : {100.0, 2000.0, 30000.0}) {
    const double h = 0.5;
    const Vec rate = (bl.state(t + h).position - bl.state(t - h).position) / (2 * h);
    EXPECT_LT((rate - bl.state(t).velocity).norm(), 3 * scale) << "t = " << t;
  }
}

TEST(BrouwerLyddane, BadInputIsATypedError) {
  const EarthZonalModel E;
  auto message = [&](const OrbitalElements& m, const EarthZonalModel& e) -> std::string {
    try {
      BrouwerLyddane bl(m, e);
    } catch (const OrbitError& x) {
      return x.what();
    }
    return "";
  };
  EXPECT_NE(message(orbit(7000, 1.0, 50), E).find("eccentricity"), std::string::npos);
  EXPECT_NE(message(orbit(7000, -0.1, 50), E).find("eccentricity"), std::string::npos);
  EXPECT_NE(message(orbit(7000, 0.1, 50), E).find("perigee"), std::string::npos);
  EXPECT_NE(message(orbit(6000, 0.0, 50), E).find("perigee"), std::string::npos);
  EXPECT_NE(message(orbit(NAN, 0.0, 50), E).find("not finite"), std::string::npos);
  OrbitalElements inf = orbit(7000, 0.0, 50);
  inf.meanAnomaly = INFINITY;
  EXPECT_NE(message(inf, E).find("mean anomaly"), std::string::npos);
  EXPECT_NE(message(orbit(7000, 0.0, -1), E).find("inclination"), std::string::npos);
  EXPECT_NE(message(orbit(7000, 0.0, 179.5), E).find("180"), std::string::npos);
  EarthZonalModel noJ2 = E;
  noJ2.j2 = 0;
  EXPECT_NE(message(orbit(7000, 0.0, 50), noJ2).find("J2"), std::string::npos);
  EarthZonalModel badMu = E;
  badMu.mu = -1;
  EXPECT_NE(message(orbit(7000, 0.0, 50), badMu).find("mu"), std::string::npos);
  // The critical inclination: the typed subclass, naming it.
  const double critical = std::acos(std::sqrt(0.2)) / kDeg; // 63.435 deg
  for (double iDeg : {critical, 180 - critical, critical + 0.2}) {
    try {
      BrouwerLyddane bl(orbit(7000, 0.01, iDeg), E);
      ADD_FAILURE() << "no error at i = " << iDeg;
    } catch (const CriticalInclinationError& x) {
      EXPECT_NE(std::string(x.what()).find("critical"), std::string::npos);
    }
  }
  EXPECT_NO_THROW(BrouwerLyddane(orbit(7000, 0.01, 60), E));
  EXPECT_NO_THROW(BrouwerLyddane(orbit(7000, 0.01, 67), E));
}
