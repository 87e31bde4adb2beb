#include "dtmpc/ocp/plan_distance.h"

#include <algorithm>
#include <cmath>

namespace dtmpc {

double plan_position_distance_m(const Plan& a, const Plan& b) {
  double d = -1.0;
  for (int ma = 0; ma < a.num_branches(); ++ma) {
    for (int mb = 0; mb < b.num_branches(); ++mb) {
      if (a.maneuver_names.at(ma) != b.maneuver_names.at(mb)) continue;
      const BranchTrajectory& ta = a.branches[ma];
      const BranchTrajectory& tb = b.branches[mb];
      if (ta.nx < 2 || tb.nx < 2) continue;
      const int n = std::min(ta.num_steps(), tb.num_steps());
      for (int i = 0; i <= n; ++i) {
        const double* pa = ta.state(i);
        const double* pb = tb.state(i);
        const double h = std::hypot(pa[0] - pb[0], pa[1] - pb[1]);
        if (std::isnan(h)) return h;  // a plan with NaN positions is not comparable
        d = std::max(d, h);
      }
    }
  }
  return d < 0.0 ? std::numeric_limits<double>::quiet_NaN() : d;
}

}  // namespace dtmpc
