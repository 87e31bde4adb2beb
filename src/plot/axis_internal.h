#pragma once
// Internals of the axes (axis.cc) that the figure layout uses: the magnitude
// and width limits of usable ranges, and ticks inside a range.

#include "dtmpc/plot/axis.h"

namespace dtmpc::plot::internal {

// Largest data magnitude that takes part in automatic ranges [data units].
constexpr double kMaxMagnitude = 1e300;
// Narrowest range width that is not treated as degenerate.
constexpr double kMinSpan = 1e-200;
constexpr double kRelativeMinSpan = 1e-12;

/// A range [lo, hi] wide enough not to be degenerate (width above 1e-12 of
/// the magnitude and above kMinSpan).
bool usable_span(double lo, double hi);

/// Throws std::invalid_argument naming `what` unless [min, max] is a usable
/// finite range within +-kMaxMagnitude.
void check_range(double min, double max, const char* what);

/// Ticks inside [lo, hi] (lo < hi assumed), no widening: of the nice step for
/// `target` ticks and the next smaller one, the one whose tick count inside
/// the range is closest to the target (the larger on a tie).
AxisScale axis_within(double lo, double hi, int target);

}  // namespace dtmpc::plot::internal
