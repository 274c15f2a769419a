// Attitude references: LVLH axes (z = -r_hat, y = -h_hat, x = y x z) are orthonormal and
// their angular velocity and acceleration equal central differences of the axes themselves
// (dC/dt = -[omega x] C), for an arbitrary smooth motion with analytic derivatives and along
// a Brouwer-Lyddane orbit; the inertial hold is constant; bad input is a typed error.
#include "control/AttitudeReference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

using flexdyn::control::AttitudeReferenceError;
using flexdyn::control::AttitudeState;
using flexdyn::control::BrouwerLyddane;
using flexdyn::control::InertialHold;
using flexdyn::control::lvlhAttitude;
using flexdyn::control::LvlhHold;
using flexdyn::control::OrbitalElements;
using Mat = Eigen::Matrix3d;
using Vec = Eigen::Vector3d;

namespace {

// A motion that is not a Keplerian orbit: an ellipse plus out-of-plane and radial wobbles,
// r = A cos wt + B sin wt + C cos 2.3wt + D sin 0.7wt, with its exact derivatives.
struct Motion {
  Vec A{7.0e6, 0.3e6, 0.1e6}, B{-0.2e6, 6.0e6, 2.5e6}, C{0.1e6, -0.2e6, 0.4e6},
      D{0.05e6, 0.3e6, -0.2e6};
  double w = 1.1e-3;
  Vec derivative(int k, double t) const { // k-th derivative of r
    auto term = [&](const Vec& amp, double f, double phase, double tt) {
      return Vec(amp * std::pow(f, k) * std::cos(f * tt + phase + k * std::numbers::pi / 2));
    };
    return term(A, w, 0, t) + term(B, w, -std::numbers::pi / 2, t) + term(C, 2.3 * w, 0, t) +
           term(D, 0.7 * w, -std::numbers::pi / 2, t);
  }
  AttitudeState at(double t) const {
    return lvlhAttitude(derivative(0, t), derivative(1, t), derivative(2, t), derivative(3, t));
  }
};

Vec vee(const Mat& S) {
  return Vec(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1)) / 2;
}

// omega from central differences of C: [omega x] = -dC/dt C^T.
Vec differencedRate(const std::function<AttitudeState(double)>& f, double t, double h) {
  const Mat dC = (f(t + h).inertialToBody - f(t - h).inertialToBody) / (2 * h);
  return vee(-dC * f(t).inertialToBody.transpose());
}

void expectRotation(const AttitudeState& s) {
  EXPECT_LT((s.inertialToBody * s.inertialToBody.transpose() - Mat::Identity()).norm(), 1e-14);
  EXPECT_NEAR(s.inertialToBody.determinant(), 1, 1e-14);
  EXPECT_LT((s.orientation.toRotationMatrix() - s.inertialToBody.transpose()).norm(), 1e-14);
}

} // namespace

TEST(AttitudeReference, LvlhAxesFollowTheirDefinition) {
  const Motion m;
  for (double t : {0.0, 700.0, 2500.0, 9000.0}) {
    const AttitudeState s = m.at(t);
    expectRotation(s);
    const Vec r = m.derivative(0, t), v = m.derivative(1, t);
    EXPECT_LT((s.inertialToBody.row(2).transpose() + r.normalized()).norm(), 1e-15);
    EXPECT_LT((s.inertialToBody.row(1).transpose() + r.cross(v).normalized()).norm(), 1e-15);
    EXPECT_GT(s.inertialToBody.row(0).dot(v), 0); // x leads, along the motion
    EXPECT_EQ(s.angularVelocity.x(), 0);          // no roll about the along-track axis
  }
}

TEST(AttitudeReference, LvlhRatesEqualFiniteDifferencesOfTheAxes) {
  const Motion m;
  auto f = [&](double t) { return m.at(t); };
  for (double t : {0.0, 700.0, 2500.0, 9000.0}) {
    const AttitudeState s = m.at(t);
    const double h = 0.05; // s; truncation ~ (h w)^2 = 3e-9 relative
    const Vec omega = differencedRate(f, t, h);
    EXPECT_LT((omega - s.angularVelocity).norm(), 1e-8 * s.angularVelocity.norm()) << t;
    // The out-of-plane part (z) is there: the wobbles turn the plane.
    EXPECT_GT(std::abs(s.angularVelocity.z()), 1e-2 * s.angularVelocity.norm());
    const Vec alpha = (m.at(t + h).angularVelocity - m.at(t - h).angularVelocity) / (2 * h);
    EXPECT_LT((alpha - s.angularAcceleration).norm(), 1e-6 * s.angularAcceleration.norm()) << t;
  }
}

TEST(AttitudeReference, LvlhHoldAlongTheOrbit) {
  // Along the propagator's orbit the rate is the orbit rate about -y plus the node's
  // precession seen in z; finite differences of the propagated axes agree to the theory's
  // order (the velocity is the position's rate to ~3e-2 m/s, i.e. 5e-9 rad/s).
  const OrbitalElements m{6778e3, 0.001, 51.6 * std::numbers::pi / 180, 0.3, 1.0, 2.0};
  const BrouwerLyddane orbit(m);
  const LvlhHold hold(orbit);
  auto f = [&](double t) { return hold.at(t); };
  const double n = std::sqrt(orbit.earth().mu / std::pow(m.semiMajorAxis, 3));
  for (double t : {0.0, 1234.0, 40000.0}) {
    const AttitudeState s = hold.at(t);
    expectRotation(s);
    EXPECT_NEAR(s.angularVelocity.y() / -n, 1, 5e-3) << t; // e and J2 change it slightly
    EXPECT_LT((differencedRate(f, t, 1.0) - s.angularVelocity).norm(), 1e-8) << t;
    const Vec alpha = (hold.at(t + 1).angularVelocity - hold.at(t - 1).angularVelocity) / 2;
    EXPECT_LT((alpha - s.angularAcceleration).norm(), 2e-10) << t;
  }
}

TEST(AttitudeReference, InertialHoldIsConstant) {
  const Eigen::Quaterniond q(2.0, 0.4, -1.0, 0.3); // not unit: normalised
  const InertialHold hold(q);
  for (double t : {0.0, 1e5}) {
    const AttitudeState s = hold.at(t);
    expectRotation(s);
    EXPECT_LT((s.orientation.toRotationMatrix() - q.normalized().toRotationMatrix()).norm(), 1e-15);
    EXPECT_EQ(s.angularVelocity, Vec::Zero());
    EXPECT_EQ(s.angularAcceleration, Vec::Zero());
  }
  const Mat C = q.normalized().toRotationMatrix().transpose();
  const InertialHold fromMatrix(C);
  EXPECT_LT((fromMatrix.at(3).inertialToBody - C).norm(), 1e-15);
  expectRotation(fromMatrix.at(3));
}

TEST(AttitudeReference, BadInputIsATypedError) {
  EXPECT_THROW(InertialHold(Eigen::Quaterniond(0, 0, 0, 0)), AttitudeReferenceError);
  EXPECT_THROW(InertialHold(Eigen::Quaterniond(NAN, 0, 0, 1)), AttitudeReferenceError);
  EXPECT_THROW(InertialHold(Mat(2 * Mat::Identity())), AttitudeReferenceError);
  EXPECT_THROW(InertialHold(Mat(-Mat::Identity())), AttitudeReferenceError); // a reflection
  const Vec z = Vec::Zero(), r(7e6, 0, 0);
  EXPECT_THROW(lvlhAttitude(z, Vec(0, 7e3, 0), z, z), AttitudeReferenceError);
  EXPECT_THROW(lvlhAttitude(r, Vec(7e3, 0, 0), z, z), AttitudeReferenceError); // radial
}
