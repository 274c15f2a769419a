#pragma once
// Reproducible random draws for Monte Carlo sweeps: the same seed gives the same numbers on
// any machine and library. The engine is std::mt19937_64, whose sequence the C++ standard
// fixes ([rand.predef]: its 10000th output from the default seed is 9981545732273789042); the
// transforms are ours, since std's distributions are implementation-defined:
//   uniform [0, 1): the top 53 bits of one output times 2^-53;
//   normal: Marsaglia's polar method on two uniforms mapped to (-1, 1), u² + v² = s in (0, 1)
//           (else both rejected): u √(−2 ln s / s) and v √(−2 ln s / s) are two independent
//           standard normals (Marsaglia & Bray 1964); the second is kept for the next call.
// Only IEEE arithmetic, std::sqrt (correctly rounded) and std::log are used: the same log
// (glibc's on Debian) gives the same bits.

#include <cstdint>
#include <optional>
#include <random>

namespace flexdyn::solve {

class RandomDraws {
public:
  explicit RandomDraws(std::uint64_t seed) : engine_(seed) {}

  /// In [0, 1).
  double uniform();
  /// In [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  /// Standard normal.
  double normal();
  double normal(double mean, double sd) { return mean + sd * normal(); }

private:
  std::mt19937_64 engine_;
  std::optional<double> spare_;
};

} // namespace flexdyn::solve
