#include "solve/RandomDraws.hpp"

#include <cmath>

namespace flexdyn::solve {

double RandomDraws::uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double RandomDraws::normal() {
  if (spare_) {
    const double z = *spare_;
    spare_.reset();
    return z;
  }
  double u = 0, v = 0, s = 0;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  return u * f;
}

} // namespace flexdyn::solve
