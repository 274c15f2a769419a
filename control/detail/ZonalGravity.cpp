#include "control/detail/ZonalGravity.hpp"

#include "control/BrouwerLyddane.hpp"

#include <array>

namespace flexdyn::control::detail {

Eigen::Vector3d zonalAcceleration(const Eigen::Vector3d& r, const EarthZonalModel& earth) {
  const double rn = r.norm();
  const Eigen::Vector3d rHat = r / rn;
  const double s = rHat.z();
  // Legendre polynomials and derivatives by the recurrences
  // n P_n = (2n-1) s P_{n-1} - (n-1) P_{n-2},  P_n' = P_{n-2}' + (2n-1) P_{n-1}.
  std::array<double, 6> P{1, s, 0, 0, 0, 0}, dP{0, 1, 0, 0, 0, 0};
  for (int n = 2; n <= 5; ++n) {
    P[n] = ((2 * n - 1) * s * P[n - 1] - (n - 1) * P[n - 2]) / n;
    dP[n] = dP[n - 2] + (2 * n - 1) * P[n - 1];
  }
  const std::array<double, 6> J{0, 0, earth.j2, earth.j3, earth.j4, earth.j5};
  const double q = earth.radius / rn;
  double radial = -1, polar = 0; // in units of mu / r^2
  double qn = q;
  for (int n = 2; n <= 5; ++n) {
    qn *= q;
    radial += J[n] * qn * ((n + 1) * P[n] + s * dP[n]);
    polar -= J[n] * qn * dP[n];
  }
  const double g = earth.mu / (rn * rn);
  return g * (radial * rHat + polar * Eigen::Vector3d::UnitZ());
}

Eigen::Vector3d zonalJerk(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                          const EarthZonalModel& earth) {
  const double speed = v.norm();
  if (speed == 0) return Eigen::Vector3d::Zero();
  constexpr double step = 1.0; // m
  const Eigen::Vector3d d = step * v / speed;
  return (zonalAcceleration(r + d, earth) - zonalAcceleration(r - d, earth)) * (speed / (2 * step));
}

} // namespace flexdyn::control::detail
