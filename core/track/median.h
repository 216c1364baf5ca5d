#pragma once
// Median of a sample, the convention of the tracker's statistics: -1 when
// there is nothing to take it of (stats columns, landmark-check residuals).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace lmsckf::track {

/// Upper median (the element at size/2 of the sorted sample); -1 if empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace lmsckf::track
