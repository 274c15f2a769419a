#include "fem/elements/AxialForce.hpp"

#include "fem/elements/detail/TwoNode.hpp"

namespace flexdyn::fem {

double axialForce(const Vec3& xa, const Vec3& xb, double EA, const Vec3& ua, const Vec3& ub) {
  detail::requireFinite(EA, "axial force", "EA");
  if (!ua.allFinite() || !ub.allFinite())
    throw std::invalid_argument("axial force: displacements are not finite");
  double L = 0;
  const Vec3 e = detail::unitAxis(xa, xb, "axial force", L);
  return EA / L * (ub - ua).dot(e);
}

} // namespace flexdyn::fem
