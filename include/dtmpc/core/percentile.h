#pragma once
// The one percentile and the one median of dtmpc's reports (run summaries, benchmarks, campaign
// tables, the compare and sensitivity studies).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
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

/// Median of `values`: the middle of the sorted values, or the mean of the two middle ones for an
/// even count (the same value as percentile(values, 0.5), up to the rounding of the mean). NaN
/// when `values` is empty: no values, no median (a report prints it as "n/a" or "—"; percentile()
/// says 0 instead, for counters that start at zero). The values must not be NaN (sorting NaN is
/// undefined): a caller with missing values drops them first (finite_values()).
inline double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/// The finite entries of `values`, in their order (NaN and ±inf dropped).
inline std::vector<double> finite_values(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
      values.end());
  return values;
}

}  // namespace dtmpc
