// Sun tracking: for random hinges, station attitudes and Sun lines, applying the commanded
// rotations puts the array normal on the Sun line to 1e-12 rad; the command rates equal
// finite differences of the commanded angles; the special geometries (out of reach, gimbal
// lock, degenerate hinges) behave as documented in control/SunTracking.hpp. Shadow: the
// conical umbra/penumbra flags for constructed geometries, against the cylinder and the
// cone's own angles.
#include "control/SunTracking.hpp"

#include "control/SunEphemeris.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using flexdyn::control::AttitudeState;
using flexdyn::control::earthShadow;
using flexdyn::control::HingeAxes;
using flexdyn::control::kAstronomicalUnit;
using flexdyn::control::kSunRadius;
using flexdyn::control::ShadowState;
using flexdyn::control::SunTracker;
using flexdyn::control::SunTrackingError;
using flexdyn::control::TrackingCommand;
using flexdyn::control::TrackingStatus;
using Vec = Eigen::Vector3d;

namespace {

constexpr double kPi = std::numbers::pi;

Vec randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n;
  return Vec(n(g), n(g), n(g)).normalized();
}

double angle(const Vec& a, const Vec& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The station's attitude at t for a constant body rate omega from C0 (for rate tests).
AttitudeState spinning(const Eigen::Matrix3d& C0, const Vec& omega, double t) {
  AttitudeState s;
  // C_BI(t) = R(omega, t)^T C0: body axes turning at omega (body components, constant).
  s.inertialToBody =
      Eigen::AngleAxisd(omega.norm() * t, omega.normalized()).toRotationMatrix().transpose() * C0;
  s.orientation = Eigen::Quaterniond(Eigen::Matrix3d(s.inertialToBody.transpose()));
  s.angularVelocity = omega;
  return s;
}

} // namespace

TEST(SunTracking, CommandedRotationsPutTheNormalOnTheSunLine) {
  std::mt19937 g(12);
  int tracked = 0, outOfReach = 0;
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    HingeAxes h{randomUnit(g), randomUnit(g), randomUnit(g)};
    const SunTracker tracker(h);
    const Eigen::Quaterniond q(
        Eigen::Vector4d(randomUnit(g).x(), randomUnit(g).y(), randomUnit(g).z(), 0.7).normalized());
    AttitudeState station;
    station.orientation = q;
    station.inertialToBody = q.toRotationMatrix().transpose();
    const Vec sunI = randomUnit(g);
    const TrackingCommand c = tracker.command(station, sunI, Vec::Zero());
    // The normal after the rotations, in inertial axes.
    const Vec nI = station.inertialToBody.transpose() * tracker.arrayNormal(c.angles);
    if (c.status == TrackingStatus::OutOfReach) {
      ++outOfReach;
      EXPECT_NEAR(angle(nI, sunI), c.pointingError, 1e-12);
      EXPECT_GT(c.pointingError, 0);
      continue;
    }
    ASSERT_EQ(c.status, TrackingStatus::Tracking);
    ++tracked;
    worst = std::max(worst, angle(nI, sunI));
    EXPECT_LT(c.pointingError, 1e-12);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(tracked, 1000); // random hinges reach most Sun lines
  EXPECT_GT(outOfReach, 10);
}

TEST(SunTracking, OrthogonalHingeMatchesTheClosedForm) {
  // Station y = orbit-adjust axis, x = seasonal-adjust axis (carried), normal z:
  // n = R_y(theta1) R_x(theta2) z = (cos theta2 sin theta1, -sin theta2, cos theta2 cos theta1),
  // so n = s gives theta2 = -asin(s_y) and theta1 = atan2(s_x, s_z).
  const SunTracker tracker(HingeAxes{Vec::UnitY(), Vec::UnitX(), Vec::UnitZ()});
  for (double beta : {-1.2, -0.3, 0.0, 0.4, 1.3}) {
    for (double alpha : {-3.0, -1.0, 0.5, 2.9}) {
      const Vec s(std::cos(beta) * std::sin(alpha), -std::sin(beta),
                  std::cos(beta) * std::cos(alpha));
      const TrackingCommand c = tracker.command(s, Vec::Zero());
      EXPECT_NEAR(c.angles[1], beta, 1e-12);
      EXPECT_NEAR(std::remainder(c.angles[0] - alpha, 2 * kPi), 0, 1e-12);
    }
  }
  // The other root (theta2 -> pi - theta2, theta1 + pi) when the previous angles are there.
  const Vec s = Vec(0.3, -0.2, 0.9).normalized();
  const TrackingCommand near0 = tracker.command(s, Vec::Zero());
  const TrackingCommand nearPi = tracker.command(s, Vec::Zero(), Eigen::Vector2d(0, 3.0));
  EXPECT_NEAR(nearPi.angles[1], kPi - near0.angles[1], 1e-12);
  EXPECT_NEAR(std::remainder(nearPi.angles[0] - near0.angles[0] - kPi, 2 * kPi), 0, 1e-12);
  EXPECT_LT(angle(tracker.arrayNormal(nearPi.angles), s), 1e-12);
}

TEST(SunTracking, RatesEqualFiniteDifferencesOfTheAngles) {
  // A station turning at a constant rate under a moving Sun; the commanded angles, each from
  // the previous one (continuity), differenced against the commanded rates.
  std::mt19937 g(5);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const SunTracker tracker(HingeAxes{randomUnit(g), randomUnit(g), randomUnit(g)});
    const Eigen::Matrix3d C0 =
        Eigen::Quaterniond(
            Eigen::Vector4d(randomUnit(g).x(), 0.3, randomUnit(g).z(), 0.8).normalized())
            .toRotationMatrix();
    const Vec omega = 1e-3 * randomUnit(g); // rad/s, of the order of the orbit rate
    const Vec sun0 = randomUnit(g), sunAxis = randomUnit(g); // Sun turning 1 deg/day
    const double sunRate = 2e-7;
    auto sunAt = [&](double t) { return Eigen::AngleAxisd(sunRate * t, sunAxis) * sun0; };
    const double h = 0.01;
    const TrackingCommand c0 =
        tracker.command(spinning(C0, omega, 0), sunAt(0), sunRate * sunAxis.cross(sun0));
    if (c0.status != TrackingStatus::Tracking) continue;
    const TrackingCommand cp =
        tracker.command(spinning(C0, omega, h), sunAt(h), Vec::Zero(), c0.angles);
    const TrackingCommand cm =
        tracker.command(spinning(C0, omega, -h), sunAt(-h), Vec::Zero(), c0.angles);
    const Eigen::Vector2d fd = (cp.angles - cm.angles) / (2 * h);
    EXPECT_LT((fd - c0.rates).norm(), 1e-6 * std::max(1e-3, c0.rates.norm())) << k;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(SunTracking, FirstAngleStaysContinuousOverManyTurns) {
  // An orbit-adjust joint following the Sun around an LVLH-held station turns once per orbit:
  // the command keeps counting turns instead of jumping at +-pi.
  const SunTracker tracker(HingeAxes{Vec::UnitY(), Vec::UnitX(), Vec::UnitZ()});
  const Vec sunInOrbitFrame = Vec(1, -0.3, 0).normalized();
  Eigen::Vector2d prev = tracker.command(sunInOrbitFrame, Vec::Zero()).angles;
  for (int k = 0; k <= 4000; ++k) {
    const double u = 3 * 2 * kPi * k / 4000; // three orbits
    const Vec s = Eigen::AngleAxisd(-u, Vec::UnitY()) * sunInOrbitFrame;
    const TrackingCommand c = tracker.command(s, Vec::Zero(), prev);
    EXPECT_LT(std::abs(c.angles[0] - prev[0]), 0.01) << k;
    prev = c.angles;
  }
  EXPECT_NEAR(prev[0] - tracker.command(sunInOrbitFrame, Vec::Zero()).angles[0], -6 * kPi, 1e-9);
}

TEST(SunTracking, GimbalLockHoldsTheFirstAngle) {
  const SunTracker tracker(HingeAxes{Vec::UnitY(), Vec::UnitX(), Vec::UnitZ()});
  const TrackingCommand c =
      tracker.command(Vec::UnitY(), Vec(1e-7, 0, 0), Eigen::Vector2d(0.7, -1.0));
  EXPECT_EQ(c.status, TrackingStatus::GimbalLock);
  EXPECT_EQ(c.angles[0], 0.7); // held
  EXPECT_LT(angle(tracker.arrayNormal(c.angles), Vec::UnitY()), 1e-12);
  EXPECT_EQ(c.rates, Eigen::Vector2d::Zero());
  // Near (not at) lock the rate of theta1 grows as 1/sin(angle to the axis).
  const double d = 1e-3;
  const Vec s(std::sin(d), std::cos(d), 0);
  const TrackingCommand n = tracker.command(s, Vec(0, 0, 1e-6), Eigen::Vector2d(0.7, -1.5));
  EXPECT_EQ(n.status, TrackingStatus::Tracking);
  EXPECT_NEAR(std::abs(n.rates[0]), 1e-6 / std::sin(d), 1e-6);
}

TEST(SunTracking, OutOfReachGivesTheNearestNormal) {
  // Second axis 30 deg from the first, normal 20 deg from the second: the normal can only
  // reach 10..50 deg from u1, so a Sun along -u1 is out of reach by 130 deg.
  const double a30 = 30 * kPi / 180, a20 = 20 * kPi / 180;
  const Vec u2(std::sin(a30), 0, std::cos(a30));
  const Vec n0 = Eigen::AngleAxisd(a20, Vec::UnitY()) * u2;
  const SunTracker tracker(HingeAxes{Vec::UnitZ(), u2, n0});
  const TrackingCommand c = tracker.command(-Vec::UnitZ(), Vec::Zero());
  EXPECT_EQ(c.status, TrackingStatus::OutOfReach);
  EXPECT_NEAR(c.pointingError, 130 * kPi / 180, 1e-12);
  // A Sun at 70 deg from u1, moving in azimuth: nearest normal at 50 deg, same azimuth.
  const double a70 = 70 * kPi / 180;
  const Vec s(std::sin(a70), 0, std::cos(a70));
  const Vec sRate = 1e-4 * Vec::UnitZ().cross(s);
  const TrackingCommand d = tracker.command(s, sRate);
  EXPECT_EQ(d.status, TrackingStatus::OutOfReach);
  EXPECT_NEAR(d.pointingError, 20 * kPi / 180, 1e-12);
  EXPECT_NEAR(d.rates[0], 1e-4, 1e-12); // follows the azimuth
  EXPECT_EQ(d.rates[1], 0);             // held at the limit
  // The nearest: no pair of angles on a grid does better.
  double best = kPi;
  for (int i = 0; i < 360; ++i)
    for (int j = 0; j < 360; ++j)
      best = std::min(best, angle(tracker.arrayNormal(Eigen::Vector2d(i, j) * kPi / 180), s));
  EXPECT_LE(d.pointingError, best + 1e-12);
}

TEST(SunTracking, DegenerateHingesAreRefused) {
  EXPECT_THROW(SunTracker(HingeAxes{Vec::UnitX(), -2 * Vec::UnitX(), Vec::UnitZ()}),
               SunTrackingError);
  EXPECT_THROW(SunTracker(HingeAxes{Vec::UnitY(), Vec::UnitX(), Vec::UnitX()}), SunTrackingError);
  EXPECT_THROW(SunTracker(HingeAxes{Vec::Zero(), Vec::UnitX(), Vec::UnitZ()}), SunTrackingError);
  EXPECT_THROW(SunTracker(HingeAxes{Vec::UnitY(), Vec(NAN, 0, 1), Vec::UnitZ()}), SunTrackingError);
  const SunTracker ok(HingeAxes{});
  EXPECT_THROW(ok.command(Vec::Zero(), Vec::Zero()), SunTrackingError);
  EXPECT_THROW(ok.command(Vec::UnitZ(), Vec(INFINITY, 0, 0)), SunTrackingError);
}

TEST(SunTracking, EarthShadowFlagsForConstructedGeometries) {
  const double Re = 6378136.3, r = Re + 400e3;
  const Vec sun = kAstronomicalUnit * Vec::UnitX();
  // Behind the Earth on the Sun line: umbra. In front, and beside: sunlit.
  EXPECT_EQ(earthShadow(-r * Vec::UnitX(), sun, Re).state, ShadowState::Umbra);
  EXPECT_EQ(earthShadow(-r * Vec::UnitX(), sun, Re).sunlitFraction, 0);
  EXPECT_EQ(earthShadow(r * Vec::UnitX(), sun, Re).state, ShadowState::Sunlit);
  EXPECT_EQ(earthShadow(r * Vec::UnitY(), sun, Re).state, ShadowState::Sunlit);
  EXPECT_EQ(earthShadow(r * Vec::UnitY(), sun, Re).sunlitFraction, 1);
  // Around the terminator behind the Earth: place the station at angle theta (seen from it,
  // between the Earth's centre and the Sun) and compare with the cone's angles.
  const double te = std::asin(Re / r);
  auto at = [&](double theta) {
    // The station in the x-y plane at polar angle pi - theta sees the Earth's centre and a
    // Sun along +x (placed 1 au from it: no parallax) theta apart.
    const double phi = kPi - theta;
    const Vec station = r * Vec(std::cos(phi), std::sin(phi), 0);
    return earthShadow(station, station + sun, Re);
  };

  const double ts = std::asin(kSunRadius / kAstronomicalUnit); // 0.267 deg
  EXPECT_EQ(at(te - 1.1 * ts).state, ShadowState::Umbra);
  EXPECT_EQ(at(te - 0.9 * ts).state, ShadowState::Penumbra);
  // Sun's centre on the limb: half the disc, plus the sliver the limb's curvature leaves,
  // ts / (3 pi te) = 4e-4 for flat discs.
  EXPECT_NEAR(at(te).sunlitFraction, 0.5 + ts / (3 * kPi * te), 1e-5);
  EXPECT_LT(at(te - 0.5 * ts).sunlitFraction, 0.5);
  EXPECT_GT(at(te + 0.5 * ts).sunlitFraction, 0.5);
  EXPECT_EQ(at(te + 1.1 * ts).state, ShadowState::Sunlit);
  // The fraction rises monotonically across the penumbra.
  double last = -1;
  for (double k = -1; k <= 1; k += 0.05) {
    const double f = at(te + k * ts).sunlitFraction;
    EXPECT_GE(f, last);
    last = f;
  }
  // The umbra is a cone narrowing behind the Earth: a point inside the Earth's cylinder but
  // outside the umbra cone (far behind, near the cylinder's edge) is in penumbra.
  const Vec farBehind(-1.0e9, 0.995 * Re, 0);
  EXPECT_EQ(earthShadow(farBehind, sun, Re).state, ShadowState::Penumbra);
  EXPECT_THROW(earthShadow(0.5 * Re * Vec::UnitX(), sun, Re), SunTrackingError);
  EXPECT_THROW(earthShadow(Vec(NAN, 0, 0), sun, Re), SunTrackingError);
}
