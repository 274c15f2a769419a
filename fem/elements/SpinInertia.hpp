#pragma once
// Spin terms of an element's own mass in a frame spinning steadily at Omega about an axis
// through p (report eq. 16). From T = 1/2 int |u' + Omega x (x - p + u)|^2 dm, Lagrange's
// equations give M q'' + G q' + (K + K_c) q = f_c with, for u = N q,
//   G = 2 int N^T W N dm,  K_c = int N^T W W N dm,  f_c = -int N^T W W (x - p) dm,  W =
//   skew(Omega);
// for a point mass G = 2 m W, K_c = m W W and f_c = m Omega^2 (I - n n^T)(x - p) (eq. 40).

#include "fem/Model.hpp"

#include <Eigen/Dense>

namespace flexdyn::fem {

/// Element spin terms in basic axes, 6 DOFs per grid (T1 T2 T3 R1 R2 R3).
struct SpinTerms {
  Eigen::MatrixXd G;    // gyroscopic, skew-symmetric
  Eigen::MatrixXd Kc;   // centrifugal, symmetric (added to K)
  Eigen::VectorXd load; // centrifugal load f_c
};

/// The translational mass interpolation of a two-node element.
enum class LineInterpolation {
  Lumped, // mu L/2 point masses at the grids (every element's COUPMASS default)
  Linear, // u(s) = (1-s) u_a + s u_b: coupled rods and CSTRING
  Beam,   // linear axial, cubic Hermite transverse with the end rotations: coupled CBAR/CBEAM
};

/// 12x12 / 12 spin terms of mass per length `mu` on xa->xb, by Gauss quadrature exact for the
/// interpolation (Lumped: the trapezoidal rule on Linear). Throws std::invalid_argument for a
/// zero length or a negative or non-finite mu.
SpinTerms lineSpinTerms(const Vec3& xa, const Vec3& xb, double mu, LineInterpolation interp,
                        const Vec3& omega, const Vec3& point);

/// int mu N^T N ds with the same N and quadrature: the element's translational mass (12x12).
Eigen::MatrixXd lineTranslationalMass(const Vec3& xa, const Vec3& xb, double mu,
                                      LineInterpolation interp);

/// CONM2: rigid body of mass m with its CG at xGrid + offset and inertia J about the CG (basic),
/// at a grid with translation u and small rotation th (6x6, 6). From the exact rigid-body T
/// expanded to second order (see SpinInertia.cpp). Throws std::invalid_argument as
/// pointMassMatrix does.
SpinTerms rigidBodySpinTerms(double m, const Vec3& xGrid, const Vec3& offset, const Mat3& J,
                             const Vec3& omega, const Vec3& point);

} // namespace flexdyn::fem
