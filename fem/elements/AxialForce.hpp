#pragma once
// Axial force of a two-node element from its grids' translations.

#include "fem/Model.hpp"

namespace flexdyn::fem {

/// N = EA/L (u_b - u_a) . e, tension positive, e = (xb - xa)/L; all vectors in basic.
/// Throws std::invalid_argument for a zero length or non-finite data.
double axialForce(const Vec3& xa, const Vec3& xb, double EA, const Vec3& ua, const Vec3& ub);

} // namespace flexdyn::fem
