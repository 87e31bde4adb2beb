// Axis ranges, ticks and tick labels (axis.h, axis_internal.h).

#include "dtmpc/plot/axis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "dtmpc/plot/format.h"

#include "axis_internal.h"

namespace dtmpc::plot {
namespace {

// 10^e as a double; exact for 0 <= e <= 22.
double pow10(int e) {
  static constexpr std::array<double, 23> kExact = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                    1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                                    1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (e >= 0 && e <= 22) return kExact[static_cast<std::size_t>(e)];
  return std::pow(10.0, e);
}

// A nice step m * 10^k with m in {1, 2, 5}: the smallest one >= raw.
struct NiceStep {
  int m = 1;
  int k = 0;
  double value() const { return static_cast<double>(m) * pow10(k); }
};

NiceStep nice_step(long double raw) {
  int k = static_cast<int>(std::floor(std::log10(raw)));
  long double f = raw / static_cast<long double>(std::pow(10.0L, k));
  if (f < 1.0L) {  // log10 rounding
    --k;
    f *= 10.0L;
  } else if (f >= 10.0L) {
    ++k;
    f /= 10.0L;
  }
  constexpr long double kSlack = 1e-9L;
  if (f <= 1.0L + kSlack) return {1, k};
  if (f <= 2.0L + kSlack) return {2, k};
  if (f <= 5.0L + kSlack) return {5, k};
  return {1, k + 1};
}

// i * m * 10^k, rounded once to the nearest double for |k| <= 22.
double tick_value(std::int64_t i, const NiceStep& s) {
  const double n = static_cast<double>(i * s.m);
  return s.k >= 0 ? n * pow10(s.k) : n / pow10(-s.k);
}

void fill_labels(AxisScale* axis) {
  const double magnitude = std::max(std::abs(axis->min), std::abs(axis->max));
  axis->labels.clear();
  for (double t : axis->ticks) axis->labels.push_back(tick_label(t, axis->step, magnitude));
}

// Ticks of step `s` inside [lo, hi]; falls back to the two bounds when the
// step cannot resolve the range (absurd magnitudes).
AxisScale axis_with_ticks(double lo, double hi, const NiceStep& s, bool widen) {
  AxisScale axis;
  axis.min = lo;
  axis.max = hi;
  axis.step = s.value();
  constexpr long double kEps = 1e-9L;
  const long double step = static_cast<long double>(s.m) * std::pow(10.0L, s.k);
  const long double first = static_cast<long double>(lo) / step;
  const long double last = static_cast<long double>(hi) / step;
  bool ok = std::isfinite(axis.step) && std::abs(first) < 1e15L && std::abs(last) < 1e15L;
  if (ok) {
    const auto i0 =
        static_cast<std::int64_t>(widen ? std::floor(first + kEps) : std::ceil(first - kEps));
    const auto i1 =
        static_cast<std::int64_t>(widen ? std::ceil(last - kEps) : std::floor(last + kEps));
    for (std::int64_t i = i0; i <= i1 && ok; ++i) {
      const double t = tick_value(i, s);
      ok = std::isfinite(t) && (axis.ticks.empty() || t > axis.ticks.back());
      axis.ticks.push_back(t);
    }
    ok = ok && !axis.ticks.empty();
    if (ok && widen) {
      // The range is exactly [first tick, last tick]; data up to 1e-9 of a
      // step beyond them (rounding noise) does not add a tick.
      axis.min = axis.ticks.front();
      axis.max = axis.ticks.back();
      ok = axis.ticks.size() >= 2;
    }
  }
  if (!ok) {
    axis.min = lo;
    axis.max = hi;
    axis.step = hi - lo;
    axis.ticks = {lo, hi};
  }
  fill_labels(&axis);
  return axis;
}

int clamp_target(int target) { return std::clamp(target, 2, 20); }

// The next smaller nice step.
NiceStep smaller(const NiceStep& s) {
  if (s.m == 1) return {5, s.k - 1};
  return {s.m == 5 ? 2 : 1, s.k};
}

}  // namespace

namespace internal {

AxisScale axis_within(double lo, double hi, int target) {
  target = clamp_target(target);
  const long double raw =
      (static_cast<long double>(hi) - lo) / static_cast<long double>(target - 1);
  const NiceStep big = nice_step(raw);
  const NiceStep small = smaller(big);
  auto count = [&](const NiceStep& st) {
    const long double step = static_cast<long double>(st.m) * std::pow(10.0L, st.k);
    return std::floor(hi / step + 1e-9L) - std::ceil(lo / step - 1e-9L) + 1.0L;
  };
  const long double miss_big = std::abs(count(big) - target);
  const long double miss_small = std::abs(count(small) - target);
  return axis_with_ticks(lo, hi, miss_small < miss_big ? small : big, /*widen=*/false);
}

bool usable_span(double lo, double hi) {
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  return hi - lo > std::max(kRelativeMinSpan * magnitude, kMinSpan);
}

void check_range(double min, double max, const char* what) {
  if (!std::isfinite(min) || !std::isfinite(max) || std::abs(min) > kMaxMagnitude ||
      std::abs(max) > kMaxMagnitude || !(min < max) || !usable_span(min, max)) {
    throw std::invalid_argument(std::string(what) +
                                ": need finite min < max with |min|, |max| <= 1e300 "
                                "and a width above 1e-12 of their magnitude (got " +
                                format_number(min, 17) + ", " + format_number(max, 17) + ")");
  }
}

}  // namespace internal

using internal::axis_within;
using internal::check_range;
using internal::kMaxMagnitude;
using internal::kMinSpan;
using internal::usable_span;

AxisScale nice_axis(double data_min, double data_max, int target_ticks) {
  if (!std::isfinite(data_min) || !std::isfinite(data_max)) {
    data_min = 0.0;
    data_max = 1.0;
  }
  if (data_min > data_max) std::swap(data_min, data_max);
  data_min = std::clamp(data_min, -kMaxMagnitude, kMaxMagnitude);
  data_max = std::clamp(data_max, -kMaxMagnitude, kMaxMagnitude);
  if (!usable_span(data_min, data_max)) {
    const double centre = 0.5 * (data_min + data_max);
    double half = 0.1 * std::abs(centre);
    if (half < kMinSpan) half = 1.0;
    data_min = centre - half;
    data_max = centre + half;
  }
  const long double raw = (static_cast<long double>(data_max) - data_min) /
                          static_cast<long double>(clamp_target(target_ticks) - 1);
  return axis_with_ticks(data_min, data_max, nice_step(raw), /*widen=*/true);
}

AxisScale fixed_axis(double min, double max, int target_ticks) {
  if (min > max) std::swap(min, max);
  check_range(min, max, "fixed_axis");
  return axis_within(min, max, target_ticks);
}

std::string tick_label(double value, double step, double axis_magnitude) {
  if (axis_magnitude >= 1e6 || (axis_magnitude > 0.0 && axis_magnitude < 1e-4)) {
    // Enough significant digits to tell neighbouring ticks apart.
    const double digits = std::floor(std::log10(std::max(std::abs(value), step))) -
                          std::floor(std::log10(step)) + 1.0;
    return format_number(value, static_cast<int>(std::clamp(digits, 1.0, 15.0)));
  }
  const int decimals = step > 0.0 && std::isfinite(step)
                           ? std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)))
                           : 0;
  return format_fixed(value, decimals);
}

}  // namespace dtmpc::plot
