#pragma once
// Acceleration of the zonal gravity field U = mu/r [1 - sum_{n=2..5} J_n (R/r)^n P_n(z/r)]
// and its rate along a motion, for the LVLH reference's angular velocity and acceleration.

#include <Eigen/Dense>

namespace flexdyn::control {
struct EarthZonalModel;
}

namespace flexdyn::control::detail {

/// grad U at r (m, axes of the Earth's equator, z along the polar axis), m/s^2:
/// for each n, mu J_n R^n / r^(n+2) [((n+1) P_n + s P_n') r_hat - P_n' z_hat], s = z/r, with
/// the central term -mu r / r^3.
Eigen::Vector3d zonalAcceleration(const Eigen::Vector3d& r, const EarthZonalModel& earth);

/// Rate of the acceleration along a motion with velocity v, (d a / d r) v, m/s^3: the
/// directional derivative by a central difference over +-1 m along v (truncation ~1e-13 and
/// round-off ~1e-9 relative for a low orbit).
Eigen::Vector3d zonalJerk(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                          const EarthZonalModel& earth);

} // namespace flexdyn::control::detail
