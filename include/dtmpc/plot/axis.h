#pragma once
// Axis ranges and ticks of dtmpc's figures: "nice" automatic ranges (steps of
// 1, 2 or 5 x 10^k), ticks inside fixed ranges, and tick labels. Tick values
// are integer multiples of the step rounded once, so a tick at 0.3 is the
// double nearest 0.3 and 0 is exactly 0.

#include <string>
#include <vector>

namespace dtmpc::plot {

/// One axis: its range [min, max] in data units, tick positions (ascending,
/// all within [min, max]), the tick step and the tick labels.
struct AxisScale {
  double min = 0.0;
  double max = 1.0;
  double step = 0.2;
  std::vector<double> ticks{};
  std::vector<std::string> labels{};  ///< one per tick, see tick_label()
};

/// Automatic axis for data in [data_min, data_max]: the tick step is the
/// smallest of 1, 2, 5 x 10^k that is at least (data_max - data_min) /
/// (target_ticks - 1), and the range is widened outwards to the nearest
/// multiples of the step, which are the first and last ticks (data within
/// 1e-9 of a step beyond a multiple, i.e. rounding noise, does not add a
/// tick). So [0, 9.8] with
/// 6 target ticks gives 0, 2, ..., 10 and [8, 10.4] gives 8, 8.5, ..., 10.5.
/// Tick values are computed as integer multiples of the step and rounded once,
/// so a tick at 0.3 is the double nearest 0.3 and 0 is exactly 0.
/// Arguments in either order are accepted. Degenerate input is widened first:
/// an empty or nearly empty range (width <= 1e-12 of the magnitude) becomes
/// value +- 10 % (+-1 around 0); non-finite bounds give [0, 1].
/// `target_ticks` is clamped to [2, 20]; the result has at most
/// target_ticks + 1 ticks.
AxisScale nice_axis(double data_min, double data_max, int target_ticks = 6);

/// Axis with the exact range [min, max] (swapped if given reversed) and nice
/// ticks inside it: the step is the one nice_axis() would choose or the next
/// smaller 1/2/5 x 10^k step, whichever puts a number of ticks inside the range
/// closer to target_ticks (the larger step on a tie).
/// Throws std::invalid_argument unless both bounds are finite and differ.
AxisScale fixed_axis(double min, double max, int target_ticks = 6);

/// Label for tick `value` on an axis with tick spacing `step`: fixed notation
/// with the number of decimals the step needs (step 0.5 -> "8.0", "8.5"; step
/// 2 -> "4"), or format_number() scientific form when the axis magnitude is
/// below 1e-4 or at least 1e6.
std::string tick_label(double value, double step, double axis_magnitude);

}  // namespace dtmpc::plot
