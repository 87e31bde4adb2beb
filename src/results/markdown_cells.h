#pragma once
// Cells of the Markdown tables and captions of docs/results.md: a missing or
// non-finite number prints "—" (never "nan"), code is set in backticks.

#include <cmath>
#include <string>

#include "dtmpc/plot/format.h"

namespace dtmpc::results {

/// `v` with `decimals` decimals; "—" when it is not finite.
inline std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "—";
  return plot::format_fixed(v, decimals);
}

/// A share in [0, 1] as a percentage with one decimal.
inline std::string percent(double share) { return fixed(100.0 * share, 1); }

inline std::string md_code(const std::string& s) { return "`" + s + "`"; }

}  // namespace dtmpc::results
