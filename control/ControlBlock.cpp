#include "control/ControlBlock.hpp"

#include <cmath>

namespace flexdyn::control {

int savedMode(double v, int lo, int hi, const char* what) {
  if (!(v >= lo && v <= hi) || v != std::floor(v))
    throw DiscreteStateError(std::string("saved ") + what + " = " + std::to_string(v) +
                             " is not an integer in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
  return static_cast<int>(v);
}

} // namespace flexdyn::control
