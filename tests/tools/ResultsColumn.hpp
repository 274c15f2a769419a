#pragma once
// One time history out of a results file, for the end-to-end comparisons.
#include "solve/ResultsReader.hpp"

#include <cstddef>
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

} // namespace flexdyn::test
