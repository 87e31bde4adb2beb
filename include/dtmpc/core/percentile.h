#pragma once
// The one percentile of dtmpc's reports (run summaries, benchmarks, campaign tables).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace dtmpc {

/// Linear-interpolation percentile of `values` (p in [0, 1], clamped): the value at position
/// p (n - 1) of the sorted values, interpolated between its neighbours; 0 when empty.
inline double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace dtmpc
