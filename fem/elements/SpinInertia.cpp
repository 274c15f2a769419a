// Spin terms of line-element mass interpolations (quadrature) and of CONM2 (closed form).

#include "fem/elements/SpinInertia.hpp"

#include "fem/elements/PointMass.hpp"
#include "fem/elements/detail/TwoNode.hpp"

#include <array>
#include <vector>

namespace flexdyn::fem {

namespace {

using Shape = Eigen::Matrix<double, 3, 12>; // u(s) = N(s) q, basic

struct Point {
  double s, weight; // on [0, 1], weights summing to 1
};

/// 4-point Gauss (exact to degree 7: N^T N of the cubic Hermite is degree 6) or, for the
/// lumped mass, the trapezoidal rule on the linear interpolation (point masses at the grids).
std::vector<Point> quadrature(LineInterpolation interp) {
  if (interp == LineInterpolation::Lumped) return {{0.0, 0.5}, {1.0, 0.5}};
  const std::array<double, 2> x{0.3399810435848563, 0.8611363115940526};
  const std::array<double, 2> w{0.6521451548625461, 0.3478548451374538};
  std::vector<Point> q;
  for (int i = 0; i < 2; ++i) {
    q.push_back({0.5 * (1.0 - x[i]), 0.5 * w[i]});
    q.push_back({0.5 * (1.0 + x[i]), 0.5 * w[i]});
  }
  return q;
}

/// N(s). Beam (signs of Beam.cpp: tz = dv/dx, ty = -dw/dx): the transverse part of u_a is
/// carried by H1, and the end rotation gives L H2 (th_a x e) = -L H2 e~ th_a; axial is linear.
Shape shape(const Vec3& e, double L, double s, LineInterpolation interp) {
  Shape n = Shape::Zero();
  const Mat3 i3 = Mat3::Identity();
  if (interp != LineInterpolation::Beam) {
    n.block<3, 3>(0, 0) = (1.0 - s) * i3;
    n.block<3, 3>(0, 6) = s * i3;
    return n;
  }
  const Mat3 axial = e * e.transpose(), transverse = i3 - axial, et = skew(e);
  const double h1 = 1 - 3 * s * s + 2 * s * s * s, h2 = s - 2 * s * s + s * s * s;
  const double h3 = 3 * s * s - 2 * s * s * s, h4 = -s * s + s * s * s;
  n.block<3, 3>(0, 0) = (1.0 - s) * axial + h1 * transverse;
  n.block<3, 3>(0, 3) = -L * h2 * et;
  n.block<3, 3>(0, 6) = s * axial + h3 * transverse;
  n.block<3, 3>(0, 9) = -L * h4 * et;
  return n;
}

/// Sum over the quadrature points of weight * mu L * f(N, x(s)).
template <class F>
void integrate(const Vec3& xa, const Vec3& xb, double mu, LineInterpolation interp, F&& f) {
  detail::requireNonNegative(mu, "spin inertia", "mass per length");
  double L = 0;
  const Vec3 e = detail::unitAxis(xa, xb, "spin inertia", L);
  for (const Point& p : quadrature(interp))
    f(p.weight * mu * L, shape(e, L, p.s, interp), ((1.0 - p.s) * xa + p.s * xb).eval());
}

} // namespace

SpinTerms lineSpinTerms(const Vec3& xa, const Vec3& xb, double mu, LineInterpolation interp,
                        const Vec3& omega, const Vec3& point) {
  const Mat3 w = skew(omega), ww = w * w;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(12, 12), kc = Eigen::MatrixXd::Zero(12, 12);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(12);
  integrate(xa, xb, mu, interp, [&](double dm, const Shape& n, const Vec3& x) {
    g += 2.0 * dm * n.transpose() * w * n;
    kc += dm * n.transpose() * ww * n;
    load -= dm * n.transpose() * (ww * (x - point));
  });
  // The coupled beam's torsional inertia rho (I1+I2) adds nothing: its kinetic energy
  // 1/2 j (phi' + e.Omega)^2 (J = j e e^T, th = phi e) has no phi-phi' or phi-phi term.
  return {0.5 * (g - g.transpose()), 0.5 * (kc + kc.transpose()), load};
}

Eigen::MatrixXd lineTranslationalMass(const Vec3& xa, const Vec3& xb, double mu,
                                      LineInterpolation interp) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(12, 12);
  integrate(xa, xb, mu, interp,
            [&](double dm, const Shape& n, const Vec3&) { m += dm * n.transpose() * n; });
  return 0.5 * (m + m.transpose());
}

// Rigid body at a grid: CG at x_g + u + R r, R = exp(th~), inertia R J R^T, angular velocity
// Omega + w_rel with w_rel = th' + 1/2 th x th' + O(th^2). With c = x_g - p + r, W = Omega~,
// D = [I, -r~] (first-order CG displacement D q), F = -m W W c and h = J Omega, the expansion
// of T = 1/2 m |v_cg|^2 + 1/2 w^T R J R^T w to second order gives
//   G   = 2 m D^T W D + diag(0, J W + W J - h~)
//   K_c = m D^T W W D + diag(0, -(F~ r~ + r~ F~)/2 + W J W - (W h~ + h~ W)/2)
//   f_c = [F; r x F - Omega x h].
// The -(F~ r~ + r~ F~)/2 term is the centrifugal force acting through the rotated offset
// (1/2 th x (th x r)); the bilinear th'-th term of that offset is a total time derivative.
// W J W - (W h~ + h~ W)/2 vanishes for J = j I and is positive for spin about a major axis:
// with rotary inertia or an offset K_c need not be negative semi-definite.
SpinTerms rigidBodySpinTerms(double m, const Vec3& xGrid, const Vec3& offset, const Mat3& J,
                             const Vec3& omega, const Vec3& point) {
  pointMassMatrix(m, offset, J); // validates as assemble does
  if (!xGrid.allFinite() || !omega.allFinite() || !point.allFinite())
    throw std::invalid_argument("point mass: position or spin is not finite");
  const Mat3 js = 0.5 * (J + J.transpose());
  const Mat3 w = skew(omega), rt = skew(offset);
  const Vec3 c = xGrid - point + offset;
  const Vec3 f = -m * (w * (w * c)), h = js * omega;
  const Mat3 ft = skew(f), ht = skew(h);
  Eigen::Matrix<double, 3, 6> d;
  d << Mat3::Identity(), -rt;

  Eigen::MatrixXd g = 2.0 * m * d.transpose() * w * d;
  g.bottomRightCorner<3, 3>() += js * w + w * js - ht;
  Eigen::MatrixXd kc = m * d.transpose() * w * w * d;
  kc.bottomRightCorner<3, 3>() += -0.5 * (ft * rt + rt * ft) + w * js * w - 0.5 * (w * ht + ht * w);
  Eigen::VectorXd load(6);
  load << f, offset.cross(f) - omega.cross(h);
  return {0.5 * (g - g.transpose()), 0.5 * (kc + kc.transpose()), load};
}

} // namespace flexdyn::fem
