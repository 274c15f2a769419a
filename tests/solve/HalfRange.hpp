#pragma once
// Half the range of a sampled signal over a window: the amplitude of an oscillation (tests).

#include <algorithm>
#include <vector>

namespace flexdyn::test {

/// (max - min) / 2 of v over the samples with t0 <= t <= t1.
inline double halfRange(const std::vector<double>& t, const std::vector<double>& v, double t0,
                        double t1) {
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
  return 0.5 * (hi - lo);
}

} // namespace flexdyn::test
