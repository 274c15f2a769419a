// CBUSH: springs K1..K6 along the element axes at the midpoint C of GA-GB, tied rigidly to both
// grids: u_C = u_g + th_g x (C - x_g), th_C = th_g.

#include "fem/elements/Bush.hpp"

#include "fem/elements/detail/TwoNode.hpp"

#include <stdexcept>

namespace flexdyn::fem {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Rigid transfer from grid g to point C: [u_C; th_C] = [I, -r~; 0, I] [u_g; th_g], r = C - x_g.
Mat6 rigidTransfer(const Vec3& r) {
  Mat6 d = Mat6::Identity();
  d.topRightCorner<3, 3>() = -skew(r);
  return d;
}

} // namespace

ElementMatrices bushMatrices(const Vec3& xa, const std::optional<Vec3>& xb,
                             const std::array<double, 6>& k, const Mat3& axes) {
  for (int i = 0; i < 6; ++i)
    detail::requireFinite(k[i], "bush", "stiffness K1..K6");
  if (!xa.allFinite() || (xb && !xb->allFinite()))
    throw std::invalid_argument("bush: grid coordinates are not finite");
  if (!axes.allFinite() || (axes.transpose() * axes - Mat3::Identity()).norm() > 1e-8)
    throw std::invalid_argument("bush: element axes are not orthonormal");

  // Element-axis springs: d_local = R6^T d_basic, R6 = diag(R, R).
  Mat6 r6 = Mat6::Zero();
  r6.topLeftCorner<3, 3>() = axes;
  r6.bottomRightCorner<3, 3>() = axes;
  const Mat6 kd = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(k.data()).asDiagonal();

  ElementMatrices out;
  if (!xb) { // grounded at GA: K = R6 Kd R6^T
    const Mat6 kb = r6 * kd * r6.transpose();
    out.stiffness = 0.5 * (kb + kb.transpose());
    out.mass = Mat6::Zero();
    out.geometricStiffness = Mat6::Zero();
    return out;
  }

  // d = R6^T (D_B q_B - D_A q_A) = B q, K = B^T Kd B.
  const Vec3 c = 0.5 * (xa + *xb);
  Eigen::Matrix<double, 6, 12> b;
  b.leftCols<6>() = -r6.transpose() * rigidTransfer(c - xa);
  b.rightCols<6>() = r6.transpose() * rigidTransfer(c - *xb);
  const detail::Mat12 kb = b.transpose() * kd * b;
  out.stiffness = 0.5 * (kb + kb.transpose());
  out.mass = detail::Mat12::Zero();
  out.geometricStiffness = detail::Mat12::Zero();
  return out;
}

} // namespace flexdyn::fem
