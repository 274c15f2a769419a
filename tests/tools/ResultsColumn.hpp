#pragma once
// One time history out of a results file, and its peak and differences, for the end-to-end
// comparisons.
#include "solve/ResultsReader.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace flexdyn::test {

/// Column `col` of a [nt, k] dataset, or element `e`, quantity `col` of a [nt, ne, 12] one.
inline std::vector<double> column(const solve::ResultsReader& r, const std::string& path,
                                  std::size_t col, std::size_t e = 0) {
  const auto s = r.read(path);
  std::size_t stride = 1;
  for (std::size_t d = 1; d < s.dims.size(); ++d) stride *= s.dims[d];
  const std::size_t inner = s.dims.size() == 3 ? e * s.dims[2] + col : col;
  std::vector<double> v(s.dims[0]);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = s.values[k * stride + inner];
  return v;
}

/// max |v_k| over the first n samples (all by default).
inline double peak(const std::vector<double>& v, std::size_t n = SIZE_MAX) {
  double p = 0.0;
  for (std::size_t k = 0; k < std::min(n, v.size()); ++k) p = std::max(p, std::abs(v[k]));
  return p;
}

/// max |a_k - b_k| over the first n samples of a (all by default).
inline double maxDifference(const std::vector<double>& a, const std::vector<double>& b,
                            std::size_t n = SIZE_MAX) {
  double d = 0.0;
  for (std::size_t k = 0; k < std::min(n, a.size()); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

} // namespace flexdyn::test
