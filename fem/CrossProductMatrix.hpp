#pragma once
// The cross-product matrix, for rigid links, offsets and lever arms everywhere.

#include <Eigen/Dense>

namespace flexdyn::fem {

/// skew(r) x = r × x.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d s;
  s << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return s;
}

} // namespace flexdyn::fem
