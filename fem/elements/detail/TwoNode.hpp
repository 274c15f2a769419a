#pragma once
// Shared pieces of the two-node elements: 6 DOFs per grid (T1 T2 T3 R1 R2 R3), grid A then B.

#include "fem/CrossProductMatrix.hpp"
#include "fem/Model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexdyn::fem::detail {

using Mat12 = Eigen::Matrix<double, 12, 12>;

/// Local -> basic for a 12-DOF element: T = diag(R, R, R, R), R's columns the element axes in
/// basic, so u_basic = T u_local and K_basic = T K_local T^T.
inline Mat12 blockRotation(const Mat3& R) {
  Mat12 t = Mat12::Zero();
  for (int b = 0; b < 4; ++b)
    t.block<3, 3>(3 * b, 3 * b) = R;
  return t;
}

/// T K_local T^T, symmetrised so that round-off leaves K exactly symmetric.
inline Mat12 toBasic(const Mat12& t, const Mat12& local) {
  const Mat12 b = t * local * t.transpose();
  return 0.5 * (b + b.transpose());
}

/// Adds [S -S; -S S] on the translations (offset 0) or rotations (offset 3) of grids A and B.
inline void addDifference(Mat12& k, int offset, const Mat3& s) {
  k.block<3, 3>(offset, offset) += s;
  k.block<3, 3>(offset + 6, offset + 6) += s;
  k.block<3, 3>(offset, offset + 6) -= s;
  k.block<3, 3>(offset + 6, offset) -= s;
}

/// Adds c * [2 1; 1 2] / 6 (x) I3 on the translations of A and B: linear-interpolation mass.
inline void addLinearMass(Mat12& m, double c) {
  const Mat3 i3 = Mat3::Identity();
  m.block<3, 3>(0, 0) += c / 3.0 * i3;
  m.block<3, 3>(6, 6) += c / 3.0 * i3;
  m.block<3, 3>(0, 6) += c / 6.0 * i3;
  m.block<3, 3>(6, 0) += c / 6.0 * i3;
}

/// Adds c/2 on the three translations of each grid: lumped mass of total c.
inline void addLumpedMass(Mat12& m, double c) {
  for (int i = 0; i < 3; ++i) {
    m(i, i) += c / 2.0;
    m(6 + i, 6 + i) += c / 2.0;
  }
}

/// Unit axis A->B and its length; throws std::invalid_argument if the grids coincide.
inline Vec3 unitAxis(const Vec3& xa, const Vec3& xb, const char* element, double& length) {
  if (!xa.allFinite() || !xb.allFinite())
    throw std::invalid_argument(std::string(element) + ": grid coordinates are not finite");
  const Vec3 d = xb - xa;
  length = d.norm();
  const double scale = std::max(xa.norm(), xb.norm());
  if (length == 0.0 || length <= 1e-12 * scale)
    throw std::invalid_argument(std::string(element) +
                                ": zero length (GA and GB coincide), cannot define the axis");
  return d / length;
}

/// Throws std::invalid_argument "<element>: <name> must be <what> (got <value>)" unless ok.
inline void require(bool ok, const char* element, const char* name, const char* what,
                    double value) {
  if (ok) return;
  std::ostringstream msg;
  msg << element << ": " << name << " must be " << what << " (got " << value << ")";
  throw std::invalid_argument(msg.str());
}

inline void requirePositive(double x, const char* element, const char* name) {
  require(std::isfinite(x) && x > 0.0, element, name, "positive", x);
}

inline void requireNonNegative(double x, const char* element, const char* name) {
  require(std::isfinite(x) && x >= 0.0, element, name, "non-negative", x);
}

inline void requireFinite(double x, const char* element, const char* name) {
  require(std::isfinite(x), element, name, "finite", x);
}

} // namespace flexdyn::fem::detail
