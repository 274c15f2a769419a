// The Almanac's low-precision Sun against a higher-precision Sun written here: the VSOP87
// (Bretagnon & Francou 1988) heliocentric Earth series of date, truncated as in Meeus,
// Astronomical Algorithms, 2nd ed. (1998), Appendix III, with his chapter 25 reduction to
// the apparent place (FK5 correction, nutation of chapter 22's low-accuracy terms, aberration,
// true obliquity). The reference is anchored to Meeus's worked Example 25.b (1992 October 13.0
// TD), which it reproduces to 0.4" (its nutation keeps the terms above 0.1"); the library must
// agree with it to 0.02 deg over decades.
#include "control/SunEphemeris.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using flexdyn::control::julianDate;
using flexdyn::control::kAstronomicalUnit;
using flexdyn::control::SunEphemerisError;
using flexdyn::control::sunPosition;
using Vec = Eigen::Vector3d;

namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kArcsec = kDeg / 3600;

struct Term {
  double A, B, C; // A cos(B + C tau), A in 1e-8 rad or 1e-8 au, tau in Julian millennia
};
using Series = std::vector<Term>;

// VSOP87D Earth, Meeus Appendix III (the terms of L0 below 25e-8 rad dropped by Meeus).
const std::vector<Series> kL = {
    {{175347046, 0, 0},
     {3341656, 4.6692568, 6283.0758500},
     {34894, 4.62610, 12566.15170},
     {3497, 2.7441, 5753.3849},
     {3418, 2.8289, 3.5231},
     {3136, 3.6277, 77713.7715},
     {2676, 4.4181, 7860.4194},
     {2343, 6.1352, 3930.2097},
     {1324, 0.7425, 11506.7698},
     {1273, 2.0371, 529.6910},
     {1199, 1.1096, 1577.3435},
     {990, 5.233, 5884.927},
     {902, 2.045, 26.298},
     {857, 3.508, 398.149},
     {780, 1.179, 5223.694},
     {753, 2.533, 5507.553},
     {505, 4.583, 18849.228},
     {492, 4.205, 775.523},
     {357, 2.920, 0.067},
     {317, 5.849, 11790.629},
     {284, 1.899, 796.298},
     {271, 0.315, 10977.079},
     {243, 0.345, 5486.778},
     {206, 4.806, 2544.314},
     {205, 1.869, 5573.143},
     {202, 2.458, 6069.777},
     {156, 0.833, 213.299},
     {132, 3.411, 2942.463},
     {126, 1.083, 20.775},
     {115, 0.645, 0.980},
     {103, 0.636, 4694.003},
     {102, 0.976, 15720.839},
     {102, 4.267, 7.114},
     {99, 6.21, 2146.17},
     {98, 0.68, 155.42},
     {86, 5.98, 161000.69},
     {85, 1.30, 6275.96},
     {85, 3.67, 71430.70},
     {80, 1.81, 17260.15},
     {79, 3.04, 12036.46},
     {75, 1.76, 5088.63},
     {74, 3.50, 3154.69},
     {74, 4.68, 801.82},
     {70, 0.83, 9437.76},
     {62, 3.98, 8827.39},
     {61, 1.82, 7084.90},
     {57, 2.78, 6286.60},
     {56, 4.39, 14143.50},
     {56, 3.47, 6279.55},
     {52, 0.19, 12139.55},
     {52, 1.33, 1748.02},
     {51, 0.28, 5856.48},
     {49, 0.49, 1194.45},
     {41, 5.37, 8429.24},
     {41, 2.40, 19651.05},
     {39, 6.17, 10447.39},
     {37, 6.04, 10213.29},
     {37, 2.57, 1059.38},
     {36, 1.71, 2352.87},
     {36, 1.78, 6812.77},
     {33, 0.59, 17789.85},
     {30, 0.44, 83996.85},
     {30, 2.74, 1349.87},
     {25, 3.16, 4690.48}},
    {{628331966747, 0, 0},       {206059, 2.678235, 6283.075850},
     {4303, 2.6351, 12566.1517}, {425, 1.590, 3.523},
     {119, 5.796, 26.298},       {109, 2.966, 1577.344},
     {93, 2.59, 18849.23},       {72, 1.14, 529.69},
     {68, 1.87, 398.15},         {67, 4.41, 5507.55},
     {59, 2.89, 5223.69},        {56, 2.17, 155.42},
     {45, 0.40, 796.30},         {36, 0.47, 775.52},
     {29, 2.65, 7.11},           {21, 5.34, 0.98},
     {19, 1.85, 5486.78},        {19, 4.97, 213.30},
     {17, 2.99, 6275.96},        {16, 0.03, 2544.31},
     {16, 1.43, 2146.17},        {15, 1.21, 10977.08},
     {12, 2.83, 1748.02},        {12, 3.26, 5088.63},
     {12, 5.27, 1194.45},        {12, 2.08, 4694.00},
     {11, 0.77, 553.57},         {10, 1.30, 6286.60},
     {10, 4.24, 1349.87},        {9, 2.70, 242.73},
     {9, 5.64, 951.72},          {8, 5.30, 2352.87},
     {6, 2.65, 9437.76},         {6, 4.67, 4690.48}},
    {{52919, 0, 0},     {8720, 1.0721, 6283.0758}, {309, 0.867, 12566.152}, {27, 0.05, 3.52},
     {16, 5.19, 26.30}, {16, 3.68, 155.42},        {10, 0.76, 18849.23},    {9, 2.06, 77713.77},
     {7, 0.83, 775.52}, {5, 4.66, 1577.34},        {4, 1.03, 7.11},         {4, 3.44, 5573.14},
     {3, 5.14, 796.30}, {3, 6.05, 5507.55},        {3, 1.19, 242.73},       {3, 6.12, 529.69},
     {3, 0.31, 398.15}, {3, 2.28, 553.57},         {2, 4.38, 5223.69},      {2, 3.75, 0.98}},
    {{289, 5.844, 6283.076},
     {35, 0, 0},
     {17, 5.49, 12566.15},
     {3, 5.20, 155.42},
     {1, 4.72, 3.52},
     {1, 5.30, 18849.23},
     {1, 5.97, 242.73}},
    {{114, 3.142, 0}, {8, 4.13, 6283.08}, {1, 3.84, 12566.15}},
    {{1, 3.14, 0}}};
const std::vector<Series> kB = {{{280, 3.199, 84334.662},
                                 {102, 5.422, 5507.553},
                                 {80, 3.88, 5223.69},
                                 {44, 3.70, 2352.87},
                                 {32, 4.00, 1577.34}},
                                {{9, 3.90, 5507.55}, {6, 1.73, 5223.69}}};
const std::vector<Series> kR = {{{100013989, 0, 0},
                                 {1670700, 3.0984635, 6283.0758500},
                                 {13956, 3.05525, 12566.15170},
                                 {3084, 5.1985, 77713.7715},
                                 {1628, 1.1739, 5753.3849},
                                 {1576, 2.8469, 7860.4194},
                                 {925, 5.453, 11506.770},
                                 {542, 4.564, 3930.210},
                                 {472, 3.661, 5884.927},
                                 {346, 0.964, 5507.553},
                                 {329, 5.900, 5223.694},
                                 {307, 0.299, 5573.143},
                                 {243, 4.273, 11790.629},
                                 {212, 5.847, 1577.344},
                                 {186, 5.022, 10977.079},
                                 {175, 3.012, 18849.228},
                                 {110, 5.055, 5486.778},
                                 {98, 0.89, 6069.78},
                                 {86, 5.69, 15720.84},
                                 {86, 1.27, 161000.69},
                                 {65, 0.27, 17260.15},
                                 {63, 0.92, 529.69},
                                 {57, 2.01, 83996.85},
                                 {56, 5.24, 71430.70},
                                 {49, 3.25, 2544.31},
                                 {47, 2.58, 775.52},
                                 {45, 5.54, 9437.76},
                                 {43, 6.01, 6275.96},
                                 {39, 5.36, 4694.00},
                                 {38, 2.39, 8827.39},
                                 {37, 0.83, 19651.05},
                                 {37, 4.90, 12139.55},
                                 {36, 1.67, 12036.46},
                                 {35, 1.84, 2942.46},
                                 {33, 0.24, 7084.90},
                                 {32, 0.18, 5088.63},
                                 {32, 1.78, 398.15},
                                 {28, 1.21, 6286.60},
                                 {28, 1.90, 6279.55},
                                 {26, 4.59, 10447.39}},
                                {{103019, 1.107490, 6283.075850},
                                 {1721, 1.0644, 12566.1517},
                                 {702, 3.142, 0},
                                 {32, 1.02, 18849.23},
                                 {31, 2.84, 5507.55},
                                 {25, 1.32, 5223.69},
                                 {18, 1.42, 1577.34},
                                 {10, 5.91, 10977.08},
                                 {9, 1.42, 6275.96},
                                 {9, 0.27, 5486.78}},
                                {{4359, 5.7846, 6283.0758},
                                 {124, 5.579, 12566.152},
                                 {12, 3.14, 0},
                                 {9, 3.63, 77713.77},
                                 {6, 1.87, 5573.14},
                                 {3, 5.47, 18849.23}},
                                {{145, 4.273, 6283.076}, {7, 3.92, 12566.15}},
                                {{4, 2.56, 6283.08}}};

double evaluate(const std::vector<Series>& powers, double tau) {
  double sum = 0, tk = 1;
  for (const Series& s : powers) {
    double part = 0;
    for (const Term& t : s) part += t.A * std::cos(t.B + t.C * tau);
    sum += part * tk;
    tk *= tau;
  }
  return sum * 1e-8;
}

struct Apparent {
  double longitude, latitude, distanceAu, obliquity;
  Vec direction; // true equator and equinox of date
};

// Meeus ch. 25 "higher accuracy": geometric Sun from VSOP87, to FK5, + nutation, + aberration.
Apparent vsopSun(double jde) {
  const double tau = (jde - 2451545.0) / 365250, T = 10 * tau;
  const double L = evaluate(kL, tau), B = evaluate(kB, tau), R = evaluate(kR, tau);
  double lambda = L + std::numbers::pi, beta = -B;
  const double lp = lambda - (1.397 * T + 0.00031 * T * T) * kDeg;
  lambda -= 0.09033 * kArcsec;
  beta += 0.03916 * kArcsec * (std::cos(lp) - std::sin(lp));
  // Nutation, Meeus ch. 22 (0.5" in longitude, 0.1" in obliquity).
  const double Om = (125.04452 - 1934.136261 * T) * kDeg;
  const double Ls = (280.4665 + 36000.7698 * T) * kDeg, Lm = (218.3165 + 481267.8813 * T) * kDeg;
  const double dpsi = (-17.20 * std::sin(Om) - 1.32 * std::sin(2 * Ls) - 0.23 * std::sin(2 * Lm) +
                       0.21 * std::sin(2 * Om)) *
                      kArcsec;
  const double deps = (9.20 * std::cos(Om) + 0.57 * std::cos(2 * Ls) + 0.10 * std::cos(2 * Lm) -
                       0.09 * std::cos(2 * Om)) *
                      kArcsec;
  const double eps0 = (23 + 26.0 / 60 + 21.448 / 3600) * kDeg +
                      (-46.8150 * T - 0.00059 * T * T + 0.001813 * T * T * T) * kArcsec;
  Apparent a;
  a.obliquity = eps0 + deps;
  a.longitude = lambda + dpsi - 20.4898 * kArcsec / R;
  a.latitude = beta;
  a.distanceAu = R;
  const double cb = std::cos(beta), sb = std::sin(beta), cl = std::cos(a.longitude),
               sl = std::sin(a.longitude), ce = std::cos(a.obliquity), se = std::sin(a.obliquity);
  a.direction = Vec(cb * cl, cb * sl * ce - sb * se, cb * sl * se + sb * ce);
  return a;
}

double angleDeg(const Vec& a, const Vec& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
}

} // namespace

TEST(SunEphemeris, ReferenceReproducesMeeusExample25b) {
  // Meeus Example 25.b, 1992 Oct 13.0 TD: apparent lambda = 199 deg 54' 21.818",
  // beta = +0.72", R = 0.99760775 au, alpha = 13h 13m 30.749s, delta = -7 deg 47' 01.74".
  const Apparent a = vsopSun(julianDate(1992, 10, 13));
  EXPECT_NEAR(a.longitude / kDeg - 360 * std::floor(a.longitude / kDeg / 360),
              199 + 54.0 / 60 + 21.818 / 3600, 0.5 / 3600);
  EXPECT_NEAR(a.latitude / kArcsec, 0.72, 0.15);
  EXPECT_NEAR(a.distanceAu, 0.99760775, 2e-8);
  const double alpha = std::atan2(a.direction.y(), a.direction.x()) / kDeg + 360;
  EXPECT_NEAR(alpha, 15 * (13 + 13.0 / 60 + 30.749 / 3600), 0.5 / 3600);
  EXPECT_NEAR(std::asin(a.direction.z()) / kDeg, -(7 + 47.0 / 60 + 1.74 / 3600), 0.5 / 3600);
}

TEST(SunEphemeris, AgreesWithVsop87Within002DegOverNinetyYears) {
  // Every 13.37 days (it samples all seasons and anomalies) from 1955 to 2045.
  double worst = 0, worstDistance = 0;
  for (double jd = julianDate(1955, 1, 1); jd < julianDate(2045, 1, 1); jd += 13.37) {
    const auto s = sunPosition(jd);
    const Apparent ref = vsopSun(jd);
    worst = std::max(worst, angleDeg(s.direction, ref.direction));
    worstDistance =
        std::max(worstDistance, std::abs(s.distance / kAstronomicalUnit - ref.distanceAu));
    EXPECT_NEAR(s.direction.norm(), 1, 1e-15);
  }
  RecordProperty("max_direction_error_deg", std::to_string(worst));
  RecordProperty("max_distance_error_au", std::to_string(worstDistance));
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(worstDistance, 2e-4);
}

TEST(SunEphemeris, AnglesAndRateAreConsistent) {
  const double jd = julianDate(2024, 3, 1, 6.5);
  const auto s = sunPosition(jd);
  EXPECT_NEAR(std::cos(s.declination) * std::cos(s.rightAscension), s.direction.x(), 1e-15);
  EXPECT_NEAR(std::cos(s.declination) * std::sin(s.rightAscension), s.direction.y(), 1e-15);
  EXPECT_NEAR(std::sin(s.declination), s.direction.z(), 1e-15);
  // The direction's rate against a central difference over +-1 h.
  const double h = 1.0 / 24;
  const Vec fd = (sunPosition(jd + h).direction - sunPosition(jd - h).direction) / (2 * h * 86400);
  EXPECT_LT((fd - s.directionRate).norm(), 1e-6 * s.directionRate.norm());
  EXPECT_NEAR(s.directionRate.norm(), 0.9856 * kDeg / 86400, 0.04 * kDeg / 86400);
}

TEST(SunEphemeris, JulianDates) {
  // Meeus Examples 7.a (1957 Oct 4.81 = 2436116.31) and J2000.0 (2000 Jan 1.5 = 2451545.0).
  EXPECT_NEAR(julianDate(1957, 10, 4, 0.81 * 24), 2436116.31, 1e-9);
  EXPECT_DOUBLE_EQ(julianDate(2000, 1, 1, 12), 2451545.0);
  EXPECT_DOUBLE_EQ(julianDate(1900, 1, 1), 2415020.5);
  EXPECT_DOUBLE_EQ(julianDate(2100, 1, 1), 2488069.5);
  EXPECT_THROW(julianDate(2000, 13, 1), SunEphemerisError);
  EXPECT_THROW(julianDate(2000, 1, 0), SunEphemerisError);
  EXPECT_THROW(julianDate(2000, 1, 1, NAN), SunEphemerisError);
}

TEST(SunEphemeris, DatesOutsideTheRangeAreTypedErrors) {
  EXPECT_THROW(sunPosition(NAN), SunEphemerisError);
  EXPECT_THROW(sunPosition(INFINITY), SunEphemerisError);
  EXPECT_THROW(sunPosition(julianDate(1899, 12, 31)), SunEphemerisError);
  EXPECT_THROW(sunPosition(julianDate(2100, 1, 2)), SunEphemerisError);
  try {
    sunPosition(0);
  } catch (const SunEphemerisError& e) {
    EXPECT_NE(std::string(e.what()).find("1900-2100"), std::string::npos);
  }
  EXPECT_NO_THROW(sunPosition(julianDate(1900, 1, 1)));
}
